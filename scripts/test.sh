#!/usr/bin/env bash
# The test command (README): installs what is missing, builds, and runs every
# test: the Release build with warnings as errors, the same suite under
# AddressSanitizer + UndefinedBehaviorSanitizer, the libFuzzer targets (ASE, X
# and glTF for 60 s each, the DDS decoder for 30 s), and an install +
# find_package(asekit) check.
# ASEKIT_FUZZ_SECONDS (default 60) and ASEKIT_SKIP_SANITIZE=1 shorten a local run.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh

jobs=$(nproc)
step() { printf '\n=== %s ===\n' "$*"; }

step "Release build (-Werror) and tests"
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DASEKIT_WERROR=ON >/dev/null
cmake --build build -j "$jobs"
# The Khronos glTF validator for tests/gltf (once; it runs on the machine's Node.js).
if command -v npm >/dev/null && [[ ! -d build/node/node_modules/gltf-validator ]]; then
  npm install --silent --prefix build/node gltf-validator@2.0.0-dev.3.10 >/dev/null || echo "warning: gltf-validator not installed"
fi
ctest --test-dir build --output-on-failure -j "$jobs"

if [[ "${ASEKIT_SKIP_SANITIZE:-0}" != 1 ]]; then
  step "ASan + UBSan build and tests"
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DASEKIT_WERROR=ON \
        -DASEKIT_SANITIZE=address,undefined >/dev/null
  cmake --build build-asan -j "$jobs"
  # The same validator for the glTF tests of this build.
  if [[ -d build/node ]]; then ln -sfn "$PWD/build/node" build-asan/node; fi
  # llvmpipe draws on the calling thread here (LP_NUM_THREADS=0): LeakSanitizer's
  # end-of-process scan crashed ("Tracer caught signal 11") when it met llvmpipe's
  # rasterizer threads under load, failing GL tests that had passed.
  LP_NUM_THREADS=0 ASEKIT_SANITIZED=1 ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir build-asan --output-on-failure -j "$jobs"
fi

# fuzz/run.sh seeds each target with the corpus, the fixtures and the hostile
# reproducers (tests/fixtures/hostile/), with keyword dictionaries for ASE and X
# and inputs up to 1 MiB; the glTF targets' seeds carry their buffers and images
# (fuzz_gltf: the document reader; fuzz_gltf_import: the whole import).
step "Fuzzing fuzz_ase for ${ASEKIT_FUZZ_SECONDS:-60} s"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DASEKIT_BUILD_FUZZ=ON -DASEKIT_BUILD_TESTS=OFF >/dev/null
cmake --build build-fuzz -j "$jobs" --target fuzz_ase
fuzz/run.sh build-fuzz/fuzz/fuzz_ase "${ASEKIT_FUZZ_SECONDS:-60}"

step "Fuzzing fuzz_x for ${ASEKIT_FUZZ_SECONDS:-60} s"
cmake --build build-fuzz -j "$jobs" --target fuzz_x
fuzz/run.sh build-fuzz/fuzz/fuzz_x "${ASEKIT_FUZZ_SECONDS:-60}" x

step "Fuzzing fuzz_gltf for ${ASEKIT_FUZZ_SECONDS:-60} s"
cmake --build build-fuzz -j "$jobs" --target fuzz_gltf
fuzz/run.sh build-fuzz/fuzz/fuzz_gltf "${ASEKIT_FUZZ_SECONDS:-60}" gltf

step "Fuzzing fuzz_gltf_import for ${ASEKIT_FUZZ_SECONDS:-60} s"
cmake --build build-fuzz -j "$jobs" --target fuzz_gltf_import
fuzz/run.sh build-fuzz/fuzz/fuzz_gltf_import "${ASEKIT_FUZZ_SECONDS:-60}" gltf

step "Fuzzing fuzz_image (DDS) for $(( ${ASEKIT_FUZZ_SECONDS:-60} / 2 )) s"
cmake --build build-fuzz -j "$jobs" --target fuzz_image
fuzz/run.sh build-fuzz/fuzz/fuzz_image "$(( ${ASEKIT_FUZZ_SECONDS:-60} / 2 ))" dds

step "Install and find_package(asekit)"
prefix=$(mktemp -d)
cmake --install build --prefix "$prefix" >/dev/null
test -x "$prefix/bin/asekit"
cmake -S tests/install_consumer -B build/install_consumer -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build build/install_consumer
./build/install_consumer/consumer samples/desk_lamp.ase
rm -rf "$prefix"

step "All tests passed"
