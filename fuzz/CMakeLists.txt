# libFuzzer targets (clang, -DASEKIT_BUILD_FUZZ=ON; the root adds fuzzer-no-link
# and the sanitizers to every target). Run with fuzz/run.sh.
add_executable(fuzz_ase fuzz_ase.cpp)
target_link_libraries(fuzz_ase PRIVATE asekit_ase asekit_scene)
target_link_options(fuzz_ase PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_ase)

add_executable(fuzz_x fuzz_x.cpp)
target_link_libraries(fuzz_x PRIVATE asekit_x asekit_scene asekit_anim)
target_link_options(fuzz_x PRIVATE -fsanitize=fuzzer)
asekit_warnings(fuzz_x)
