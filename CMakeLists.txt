cmake_minimum_required(VERSION 3.25)
project(asekit VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASEKIT_BUILD_TESTS "Build the unit and corpus tests" ON)
option(ASEKIT_BUILD_BENCH "Build the Google Benchmark target" OFF)
option(ASEKIT_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(ASEKIT_WERROR "Treat warnings as errors" OFF)
option(ASEKIT_BUILD_RENDER "Build the OpenGL renderer and `asekit render` (needs EGL, epoxy, stb)" ON)
set(ASEKIT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
set(ASEKIT_CORPUS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/corpus" CACHE PATH "The shared corpus of real files")

include(GNUInstallDirs)
include(cmake/AsekitWarnings.cmake)
include(cmake/AsekitLinkRules.cmake)

if(ASEKIT_SANITIZE)
  add_compile_options(-fsanitize=${ASEKIT_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${ASEKIT_SANITIZE})
endif()
if(ASEKIT_BUILD_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(src/core)
add_subdirectory(src/text)
add_subdirectory(src/ase)
add_subdirectory(src/x)
add_subdirectory(src/scene)
add_subdirectory(src/import)
add_subdirectory(src/anim)
add_subdirectory(src/character)
add_subdirectory(src/image)
add_subdirectory(src/gltf)
add_subdirectory(src/obj)
if(ASEKIT_BUILD_RENDER)
  add_subdirectory(src/render)
endif()
add_subdirectory(apps/asekit)
asekit_check_links()

# asekit::asekit — the whole library for users of the installed package.
add_library(asekit INTERFACE)
add_library(asekit::asekit ALIAS asekit)
target_link_libraries(asekit INTERFACE asekit_core asekit_text asekit_ase asekit_x asekit_scene asekit_gltf_doc asekit_import asekit_anim asekit_character asekit_image
                      asekit_gltf asekit_gltf_character asekit_obj)
if(TARGET asekit_render)
  target_link_libraries(asekit INTERFACE asekit_render)
endif()

if(ASEKIT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ASEKIT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ASEKIT_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Install: bin/asekit, headers, and a CMake package (find_package(asekit)).
install(TARGETS asekit asekit_core asekit_text asekit_ase asekit_x asekit_scene asekit_gltf_doc asekit_import asekit_anim asekit_character asekit_image asekit_gltf asekit_gltf_character asekit_obj
        EXPORT asekitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(module core text ase x scene import anim character image gltf obj)
  install(DIRECTORY src/${module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
if(ASEKIT_BUILD_RENDER)
  install(TARGETS asekit_render EXPORT asekitTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY src/render/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(EXPORT asekitTargets NAMESPACE asekit:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asekit)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/asekitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/asekitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asekit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/asekitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/asekitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/asekitConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/asekit)
