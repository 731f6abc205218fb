asekit_test(test_anim
  SOURCES test_sampling.cpp test_pose.cpp test_import.cpp test_corpus.cpp test_stretch.cpp
  DEPS asekit_anim asekit_scene asekit_ase)
