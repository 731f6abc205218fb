asekit_test(test_character
  SOURCES test_document.cpp
  DEPS asekit_character)
