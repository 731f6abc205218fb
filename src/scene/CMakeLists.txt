asekit_module(asekit_scene
  SOURCES scene.cpp import_ase.cpp resolve.cpp import_animation.cpp import_x.cpp load.cpp
  DEPS asekit_core asekit_ase asekit_x)
