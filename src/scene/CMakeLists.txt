# asekit_scene: the Scene types (scene.h, animation.h) and what works on a Scene alone
# (reorient.h). Depends on core only, so a parser include from anim, render or an
# exporter fails to build.
asekit_module(asekit_scene
  SOURCES scene.cpp reorient.cpp
  DEPS asekit_core)
