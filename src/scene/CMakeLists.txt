asekit_module(asekit_scene
  SOURCES scene.cpp import_ase.cpp resolve.cpp import_animation.cpp import_x.cpp import_gltf.cpp load.cpp
          reorient.cpp
          text_import.cpp
  DEPS asekit_core asekit_ase asekit_x asekit_text
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
