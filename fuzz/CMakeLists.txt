# libFuzzer targets (clang, -DASEKIT_BUILD_FUZZ=ON; the root adds fuzzer-no-link
# and the sanitizers to every target). Run with fuzz/run.sh.
add_executable(fuzz_ase fuzz_ase.cpp)
target_link_libraries(fuzz_ase PRIVATE asekit_ase asekit_import)
target_link_options(fuzz_ase PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_ase)

find_package(ZLIB REQUIRED)
add_executable(fuzz_x fuzz_x.cpp)
target_link_libraries(fuzz_x PRIVATE asekit_x asekit_import asekit_anim ZLIB::ZLIB)
target_link_options(fuzz_x PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_x)

# fuzz_gltf: the document reader alone; fuzz_gltf_import: the whole import.
add_executable(fuzz_gltf fuzz_gltf.cpp)
target_link_libraries(fuzz_gltf PRIVATE asekit_gltf_doc)
target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_gltf)

add_executable(fuzz_gltf_import fuzz_gltf_import.cpp)
target_link_libraries(fuzz_gltf_import PRIVATE asekit_import asekit_anim)
target_link_options(fuzz_gltf_import PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_gltf_import)

add_executable(fuzz_image fuzz_image.cpp)
target_link_libraries(fuzz_image PRIVATE asekit_image)
target_link_options(fuzz_image PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_image)
