# Tests for the ASE parser (module asekit_ase): lexer, grammar, diagnostics, corpus.
asekit_test(test_ase
  SOURCES test_lexer.cpp test_number.cpp test_parser.cpp test_diagnostics_ase.cpp test_corpus_ase.cpp
  DEPS asekit_ase)
# The lexer is private to the module; its unit tests include it directly.
target_include_directories(test_ase PRIVATE ${CMAKE_SOURCE_DIR}/src/ase)
