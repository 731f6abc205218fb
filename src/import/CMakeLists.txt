# asekit_import: file bytes → document (ase, x, glTF reader) → Scene. The only
# target that links the parsers; everything downstream (anim, render,
# exporters) links asekit_scene alone.
asekit_module(asekit_import
  SOURCES import_ase.cpp resolve.cpp import_animation.cpp import_x.cpp import_gltf.cpp import_gltf_nodes.cpp
          import_gltf_mesh.cpp import_gltf_materials.cpp import_gltf_animation.cpp load.cpp
          text_import.cpp
  DEPS asekit_core asekit_scene asekit_ase asekit_x asekit_text asekit_gltf_doc
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
