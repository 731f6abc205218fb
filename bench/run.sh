#!/usr/bin/env bash
# Builds the benchmarks in Release and runs them side by side with Assimp:
#   ASEKIT_WITH_ASSIMP=1 scripts/install-deps.sh && bench/run.sh
# Generated inputs go to build-bench/bench-data (made once by gen_ase.py).
set -euo pipefail
cd "$(dirname "$0")/.."
shared=${ASEKIT_SHARED:-../shared}
cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release -DASEKIT_BUILD_BENCH=ON -DASEKIT_BUILD_TESTS=OFF >/dev/null
cmake --build build-bench
data=build-bench/bench-data
mkdir -p "$data"
for mb in 10 50; do
  [[ -f $data/synth_${mb}mb.ase ]] || python3 "$shared/tools/gen_ase.py" --size-mb $mb --seed 1 -o "$data/synth_${mb}mb.ase"
done
export ASEKIT_BENCH_DATA=$data
./build-bench/bench/bench_load --benchmark_min_time=2 "$@"
for who in asekit assimp; do
  ./build-bench/bench/bench_load --peak-rss $who "$data/synth_50mb.ase" || true
done
for b in bench_anim bench_x bench_convert; do
  if [[ -x build-bench/bench/$b ]]; then ./build-bench/bench/$b; fi
done
