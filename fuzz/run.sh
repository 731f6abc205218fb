#!/usr/bin/env bash
# Runs a libFuzzer target for N seconds, seeded from the shared corpus's ASE
# files and the project's own fixtures. Crashes are written to build-fuzz/crashes/
# and fail the run; turn each into a named fixture under tests/fixtures/ase/.
#   fuzz/run.sh build-fuzz/fuzz/fuzz_ase 60
#   fuzz/run.sh build-fuzz/fuzz/fuzz_x 60 x     (seeds from .x files instead)
#   fuzz/run.sh build-fuzz/fuzz/fuzz_gltf 60 gltf   (.gltf / .glb fixtures)
#   fuzz/run.sh build-fuzz/fuzz/fuzz_image 60 dds   (.dds files)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$1
seconds=${2:-60}
ext=${3:-ase}  # seed files: ase (default), x, gltf or dds
shared=${ASEKIT_SHARED:-../shared}
seeds=build-fuzz/seeds-$(basename "$bin")
work=build-fuzz/work-$(basename "$bin")
crashes=build-fuzz/crashes
mkdir -p "$seeds" "$work" "$crashes"
# Seeds: small real files whole, big ones cut (libFuzzer likes inputs < 64 KB).
while IFS= read -r -d '' f; do
  head -c 65536 "$f" > "$seeds/$(echo "$f" | md5sum | cut -c1-16)"
done < <(if [[ "$ext" == dds ]]; then
           find "$shared/corpus" tests/fixtures "$shared/fixtures" -type f -iname '*.dds' -print0 2>/dev/null
         elif [[ "$ext" == gltf ]]; then
           find "$shared/corpus" tests/fixtures "$shared/fixtures" -type f \
             \( -iname '*.gltf' -o -iname '*.glb' \) -print0 2>/dev/null
         elif [[ "$ext" == x ]]; then
           # X seeds: .x / .X files and assimp's extension-less X files.
           find "$shared/corpus" tests/fixtures "$shared/fixtures" -type f \
             \( -iname '*.x' -o -path '*/X/TestFormatDetection' -o -name OV_GetNextToken \) -print0 2>/dev/null
         else
           find "$shared/corpus" tests/fixtures "$shared/fixtures" -type f \
             \( -iname '*.ase' -o -name TestFormatDetection \) -print0 2>/dev/null
         fi)
"$bin" -max_total_time="$seconds" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
       -artifact_prefix="$crashes/" -print_final_stats=1 "$work" "$seeds"
