# asekit_gltf_doc: glTF 2.0 bytes → gltf::Document (reader.h) and the binary
# writer side (writer.h): the format module shared by the importer
# (asekit_import) and the exporter. Depends on core alone.
asekit_module(asekit_gltf_doc
  SOURCES reader.cpp writer.cpp
  DEPS asekit_core $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# asekit_gltf: Scene → glTF 2.0 bytes (docs/gltf.md). Texture images are
# decoded / re-encoded by asekit_image. Links no parser.
asekit_module(asekit_gltf
  SOURCES export.cpp export_materials.cpp export_meshes.cpp export_nodes.cpp export_skins.cpp export_animation.cpp
          gltf_image.cpp
  DEPS asekit_core asekit_scene asekit_anim asekit_gltf_doc
  PRIVATE_DEPS asekit_image $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# asekit_gltf_character: a loaded character → glTF (export_character.h). Its
# own target because asekit_character loads models (asekit_import, the
# parsers); asekit_gltf stays a Scene → glTF exporter.
asekit_module(asekit_gltf_character
  SOURCES export_character.cpp
  DEPS asekit_gltf asekit_character
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
