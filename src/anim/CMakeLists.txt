asekit_module(asekit_anim
  SOURCES sampling.cpp pose.cpp time.cpp model.cpp clip_set.cpp vertex_anim.cpp skinning.cpp
  DEPS asekit_core asekit_scene)
