# asekit_obj: Scene → Wavefront OBJ + MTL bytes (docs/gltf.md "OBJ").
asekit_module(asekit_obj
  SOURCES export.cpp
  DEPS asekit_core asekit_scene asekit_anim)
