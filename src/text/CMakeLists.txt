# asekit_text: legacy code pages → UTF-8 (uchardet guesses, glibc iconv
# converts). The only target that sees uchardet or iconv.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ASEKIT_UCHARDET REQUIRED uchardet)

# Linked by full path, as asekit_render does, so the installed package needs
# nothing extra.
asekit_module(asekit_text
  SOURCES encoding.cpp
  DEPS asekit_core
  PRIVATE_DEPS ${ASEKIT_UCHARDET_LINK_LIBRARIES})
target_include_directories(asekit_text PRIVATE ${ASEKIT_UCHARDET_INCLUDE_DIRS})
