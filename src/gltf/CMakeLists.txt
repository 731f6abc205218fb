# asekit_gltf: Scene → glTF 2.0 bytes (docs/gltf.md). Texture images are
# decoded / re-encoded by asekit_image.
asekit_module(asekit_gltf
  SOURCES export.cpp export_character.cpp gltf_image.cpp
  DEPS asekit_core asekit_scene asekit_anim asekit_character
  PRIVATE_DEPS asekit_image $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
