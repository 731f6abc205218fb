asekit_test(test_anim
  SOURCES test_sampling.cpp test_pose.cpp test_import.cpp test_corpus.cpp test_clip_set.cpp test_blend.cpp test_animator.cpp test_skinning_simd.cpp test_stretch.cpp
          test_loop_match.cpp test_reorient.cpp
  DEPS asekit_anim asekit_import asekit_ase)
asekit_test(test_anim_alloc
  SOURCES test_anim_alloc.cpp
  DEPS asekit_anim asekit_import)
