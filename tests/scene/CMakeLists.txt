# Scene import tests: hand-built documents (unit), texture resolution, corpus invariants,
# and the glTF importer (whose animation checks evaluate poses with asekit_anim).
asekit_test(test_scene
  SOURCES test_import_unit.cpp test_resolve.cpp test_corpus.cpp test_import_gltf.cpp test_encoding.cpp
  DEPS asekit_import asekit_anim nlohmann_json::nlohmann_json)
