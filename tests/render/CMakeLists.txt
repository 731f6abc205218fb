# Render tests: golden images (tests/golden, docs/rendering.md) and checks that
# need no goldens. Headless EGL; Mesa llvmpipe where there is no GPU.
add_executable(test_render test_render.cpp test_skinning_gpu.cpp test_gltf_render.cpp test_instanced.cpp)
target_link_libraries(test_render PRIVATE asekit_render asekit_import asekit_anim asekit_gltf GTest::gtest GTest::gtest_main)
target_compile_definitions(test_render PRIVATE
  ASEKIT_CORPUS_DIR="${ASEKIT_CORPUS_DIR}"
  ASEKIT_FIXTURES_DIR="${CMAKE_SOURCE_DIR}/tests/fixtures"
  ASEKIT_SHARED_FIXTURES_DIR="${ASEKIT_CORPUS_DIR}/../fixtures"
  ASEKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ASEKIT_GOLDEN_DIR="${CMAKE_SOURCE_DIR}/tests/golden"
  ASEKIT_RENDER_OUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/render-out")
# asekit/render/testing.h: the renderer's test seams (not installed).
target_include_directories(test_render PRIVATE ${CMAKE_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/src/render/testing)
asekit_warnings(test_render)
# Mesa's driver (LLVM, the EGL loader) keeps allocations until exit, which
# LeakSanitizer would report as ours; lsan.supp names only those libraries.
gtest_discover_tests(test_render DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

if(TARGET asekit_cli)
  add_test(NAME render_cli
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_render_cli.sh $<TARGET_FILE:asekit_cli> ${CMAKE_SOURCE_DIR})
  set_tests_properties(render_cli PROPERTIES TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
endif()

# Camera math and the framing rule over the corpus (no GL context needed).
add_executable(test_camera test_camera.cpp)
target_link_libraries(test_camera PRIVATE asekit_render asekit_import asekit_anim GTest::gtest GTest::gtest_main)
target_compile_definitions(test_camera PRIVATE
  ASEKIT_CORPUS_DIR="${ASEKIT_CORPUS_DIR}"
  ASEKIT_FIXTURES_DIR="${CMAKE_SOURCE_DIR}/tests/fixtures"
  ASEKIT_SHARED_FIXTURES_DIR="${ASEKIT_CORPUS_DIR}/../fixtures"
  ASEKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(test_camera PRIVATE ${CMAKE_SOURCE_DIR}/tests)
asekit_warnings(test_camera)
gtest_discover_tests(test_camera DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
