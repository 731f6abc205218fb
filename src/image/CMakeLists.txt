# asekit_image: decoding textures (stb_image formats and DDS), PNG encoding and
# the golden-image metric, and text drawn into images (stb_easy_font). Uses Debian's libstb shared library (linked by its
# full path, so the installed CMake package needs nothing extra), so no stb
# implementation is compiled into asekit.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ASEKIT_STB REQUIRED stb)
asekit_module(asekit_image
  SOURCES image.cpp dds.cpp label.cpp
  DEPS asekit_core
  PRIVATE_DEPS ${ASEKIT_STB_LINK_LIBRARIES})
target_include_directories(asekit_image PRIVATE ${ASEKIT_STB_INCLUDE_DIRS})
