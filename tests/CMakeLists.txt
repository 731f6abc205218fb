find_package(GTest REQUIRED)
include(GoogleTest)

# asekit_test(NAME SOURCES... DEPS...): a gtest executable registered with CTest.
# Tests find the shared corpus and the project's fixtures through the
# ASEKIT_CORPUS_DIR / ASEKIT_FIXTURES_DIR / ASEKIT_SOURCE_DIR definitions.
function(asekit_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    ASEKIT_CORPUS_DIR="${ASEKIT_CORPUS_DIR}"
    ASEKIT_FIXTURES_DIR="${CMAKE_SOURCE_DIR}/tests/fixtures"
    ASEKIT_SHARED_FIXTURES_DIR="${ASEKIT_CORPUS_DIR}/../fixtures"
    ASEKIT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  asekit_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(core)
add_subdirectory(text)
add_subdirectory(ase)
add_subdirectory(scene)
add_subdirectory(anim)
add_subdirectory(character)
add_subdirectory(image)
if(TARGET asekit_render)
  add_subdirectory(render)
endif()
add_subdirectory(x)
add_subdirectory(link)
add_subdirectory(obj)
add_subdirectory(cli)
get_property(ASEKIT_HAVE_VIEWER GLOBAL PROPERTY ASEKIT_HAVE_VIEWER)
if(ASEKIT_HAVE_VIEWER)
  add_subdirectory(view)
endif()
if(TARGET asekit_gltf)
  add_subdirectory(gltf)
  add_subdirectory(other_readers)
endif()
