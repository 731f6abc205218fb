# asekit_gltf: Scene → glTF 2.0 bytes (docs/gltf.md). Images are converted with
# Debian's libstb (shared library, linked by full path like asekit_render's libs).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ASEKIT_GLTF_STB REQUIRED stb)
asekit_module(asekit_gltf
  SOURCES export.cpp image.cpp
  DEPS asekit_core asekit_scene asekit_anim
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> ${ASEKIT_GLTF_STB_LINK_LIBRARIES})
target_include_directories(asekit_gltf PRIVATE ${ASEKIT_GLTF_STB_INCLUDE_DIRS})
