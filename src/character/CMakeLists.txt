# asekit_character: the character file (docs/character.md) — document, validation,
# save, and binding to models and clips (asekit/character/loaded.h).
asekit_module(asekit_character
  SOURCES document.cpp json_positions.cpp validate.cpp write.cpp load.cpp edit.cpp
  DEPS asekit_core asekit_scene asekit_anim
  # load_character reads model files; no public header names the import layer,
  # so its users (the glTF exporter) cannot include a parser.
  PRIVATE_DEPS asekit_import $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
