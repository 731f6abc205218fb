# X parser, X import and skinning: unit tests, fixtures, corpus invariants, robustness.
find_package(ZLIB REQUIRED)
asekit_test(test_x
  SOURCES test_x_parser.cpp test_x_robustness.cpp test_x_corpus.cpp test_skinning.cpp test_x_fast_path.cpp test_x_time_alpha.cpp
  DEPS asekit_x asekit_import asekit_anim ZLIB::ZLIB)
# inflate_mszip is asekit_x's own (src/x/mszip.h), not part of its public headers.
target_include_directories(test_x PRIVATE ${CMAKE_SOURCE_DIR}/src/x)
