# asekit_x: DirectX .X files (txt, bin, tzip, bzip) → x::Document.
find_package(ZLIB REQUIRED)
asekit_module(asekit_x
  SOURCES lexer.cpp parser.cpp
  DEPS asekit_core
  PRIVATE_DEPS ZLIB::ZLIB fmt::fmt)
