# The viewer under Xvfb (docs/viewer.md "Testing"): screenshots, bad and
# missing files, keyboard input through --script.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME view COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_view.py
         $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/view-out)
# 77: xvfb-run is not installed (scripts/install-deps.sh installs it).
set_tests_properties(view PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/tests/render/lsan.supp:print_suppressions=0;ASEKIT_CORPUS_DIR=${ASEKIT_CORPUS_DIR}")
