# Skinned exports drawn by another glTF reader (f3d under Xvfb): see test_f3d.py.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME f3d_skinned COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_f3d.py
         $<TARGET_FILE:asekit_cli> ${ASEKIT_CORPUS_DIR})
set_tests_properties(f3d_skinned PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
