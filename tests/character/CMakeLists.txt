asekit_test(test_character
  SOURCES test_document.cpp test_load.cpp test_edit.cpp
  DEPS asekit_character asekit_import asekit_anim nlohmann_json::nlohmann_json)
