# End-to-end tests of the `asekit` command line against docs/cli.md.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR})
set_tests_properties(cli PROPERTIES TIMEOUT 300)
add_test(NAME cli_encoding COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_encoding_cli.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR})
set_tests_properties(cli_encoding PROPERTIES TIMEOUT 300)
