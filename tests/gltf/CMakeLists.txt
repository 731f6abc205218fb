asekit_test(test_gltf SOURCES test_gltf.cpp
  DEPS asekit_gltf asekit_image asekit_obj asekit_ase asekit_x asekit_import asekit_anim nlohmann_json::nlohmann_json)
# The Khronos validator, installed by scripts/test.sh (npm) into <build>/node.
target_compile_definitions(test_gltf PRIVATE ASEKIT_NODE_MODULES="${CMAKE_BINARY_DIR}/node/node_modules")
# The exporter's coded diagnostics, from small Scenes (asekit/gltf/export.h "Errors").
asekit_test(test_gltf_diagnostics SOURCES test_gltf_diagnostics.cpp DEPS asekit_gltf asekit_image)
# Scene → glTF → Scene over the corpus (the exporter and asekit_import's importer together).
asekit_test(test_gltf_budget SOURCES test_gltf_budget.cpp DEPS asekit_gltf asekit_import asekit_ase)
asekit_test(test_gltf_roundtrip SOURCES test_gltf_roundtrip.cpp test_gltf_encoding.cpp
  DEPS asekit_gltf asekit_import asekit_anim nlohmann_json::nlohmann_json)
# Character → glTF → Scene, with the validator (docs/gltf.md "Characters").
asekit_test(test_gltf_character SOURCES test_gltf_character.cpp
  DEPS asekit_gltf_character asekit_character asekit_import asekit_anim nlohmann_json::nlohmann_json)
target_compile_definitions(test_gltf_character PRIVATE ASEKIT_NODE_MODULES="${CMAKE_BINARY_DIR}/node/node_modules")
# The document reader and buffer writer alone (asekit_gltf_doc).
asekit_test(test_gltf_reader SOURCES test_gltf_reader.cpp DEPS asekit_gltf_doc)
