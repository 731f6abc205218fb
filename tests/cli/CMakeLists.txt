# End-to-end tests of the `asekit` command line against docs/cli.md.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME cli COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR})
set_tests_properties(cli PROPERTIES TIMEOUT 300)
# Hostile inputs (tests/fixtures/hostile/make_hostile.py): no crash, hang or escape.
add_test(NAME cli_robust COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_robust.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli_robust PROPERTIES TIMEOUT 300)
add_test(NAME cli_character COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_character_cli.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR})
set_tests_properties(cli_character PROPERTIES TIMEOUT 600)
add_test(NAME cli_encoding COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_encoding_cli.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR})
set_tests_properties(cli_encoding PROPERTIES TIMEOUT 300)
# pistol.x in tiny.x's hand: render goldens and a projection check that does not trust the picture.
add_test(NAME cli_attachment_render COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_attachment_render.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR})
set_tests_properties(cli_attachment_render PROPERTIES TIMEOUT 600)
# Help, error prefixes, sample --node, folder convert (progress, collapsed diagnostics, characters), contact sheets.
add_test(NAME cli_ux COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_ux.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR} ${CMAKE_BINARY_DIR}/node/node_modules)
set_tests_properties(cli_ux PROPERTIES TIMEOUT 600)
# --up: a Z-up .X file rendered and converted standing (docs/cli.md).
add_test(NAME cli_up COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_up_axis.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR} ${CMAKE_BINARY_DIR}/node/node_modules
         ${CMAKE_CURRENT_BINARY_DIR}/up-out)
set_tests_properties(cli_up PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77)
