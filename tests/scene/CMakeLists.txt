# Scene import tests: hand-built documents (unit), texture resolution, corpus invariants.
asekit_test(test_scene
  SOURCES test_import_unit.cpp test_resolve.cpp test_corpus.cpp
  DEPS asekit_scene)
