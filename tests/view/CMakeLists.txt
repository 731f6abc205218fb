# The viewer under Xvfb (docs/viewer.md "Testing"): screenshots, bad and
# missing files, keyboard input through --script.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME view COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_view.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-out)
# 77: xvfb-run is not installed (scripts/install-deps.sh installs it).
# Under ASan, leak checking is off for this test only: Mesa's GLX driver, which
# GLFW loads with dlopen, keeps two 56-byte blocks and is unloaded before exit,
# so LeakSanitizer sees them from an "<unknown module>" no suppression can name.
# Memory errors are still checked; the renderer's own leaks are checked by
# test_render, which runs headless.
set_tests_properties(view PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/render/lsan.supp:print_suppressions=0;ASAN_OPTIONS=detect_leaks=0;ASEKIT_CORPUS_DIR=${ASEKIT_CORPUS_DIR}")
# The character tool driven by real input (xdotool) in Xvfb, its saved file and
# a golden of its panel (docs/viewer.md "Characters").
add_test(NAME view_character COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_view_character.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-character-out)
set_tests_properties(view_character PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# The character tool's layer preview, blended curves, mask ticks in the node tree,
# hit-volume drag and Save as into another folder, by xdotool, against the CLI.
add_test(NAME view_character_preview COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_view_character_preview.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-character-preview-out)
set_tests_properties(view_character_preview PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# The inspection tools (docs/viewer.md "Inspection"): framing, picking with
# xdotool, node filter, camera presets, up axis, loop match, curves goldens.
add_test(NAME view_inspect COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_inspect.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${ASEKIT_CORPUS_DIR} ${CMAKE_CURRENT_BINARY_DIR}/inspect-out)
set_tests_properties(view_inspect PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
