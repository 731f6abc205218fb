# asekit_character: the character file (docs/character.md) — document, validation,
# save, and binding to models and clips (asekit/character/loaded.h).
asekit_module(asekit_character
  SOURCES document.cpp json_positions.cpp validate.cpp write.cpp load.cpp edit.cpp
  DEPS asekit_core asekit_scene asekit_anim
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
