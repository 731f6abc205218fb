# oneTBB (Debian libtbb-dev) runs crowd updates in parallel (crowd.cpp).
find_package(TBB REQUIRED)
asekit_module(asekit_anim
  SOURCES sampling.cpp pose.cpp time.cpp model.cpp clip_set.cpp blend.cpp animator.cpp crowd.cpp vertex_anim.cpp
          loop_match.cpp
          skinning.cpp
  DEPS asekit_core asekit_scene
  PRIVATE_DEPS TBB::tbb)
