#!/usr/bin/env bash
# Runs a libFuzzer target for N seconds, seeded from the shared corpus's files,
# the project's own fixtures and the hostile reproducers
# (tests/fixtures/hostile/make_hostile.py), with a keyword dictionary for ASE and
# X (fuzz/make_dicts.sh) and inputs up to 1 MiB (real files are that big).
# Crashes are written to build-fuzz/crashes/ and fail the run; turn each into a
# named fixture (a generator in tests/fixtures/hostile/ when it is big).
#   fuzz/run.sh build-fuzz/fuzz/fuzz_ase 60
#   fuzz/run.sh build-fuzz/fuzz/fuzz_x 60 x     (seeds from .x files instead)
#   fuzz/run.sh build-fuzz/fuzz/fuzz_gltf 60 gltf   (.gltf with their files packed / .glb)
#   fuzz/run.sh build-fuzz/fuzz/fuzz_gltf_import 60 gltf
#   fuzz/run.sh build-fuzz/fuzz/fuzz_image 60 dds   (.dds files)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$1
seconds=${2:-60}
ext=${3:-ase}  # seed files: ase (default), x, gltf or dds
shared=${ASEKIT_SHARED:-../shared}
max_len=1048576
seeds=build-fuzz/seeds-$(basename "$bin")
work=build-fuzz/work-$(basename "$bin")
crashes=build-fuzz/crashes
mkdir -p "$seeds" "$work" "$crashes"
fuzz/make_dicts.sh build-fuzz >/dev/null
hostile=build-fuzz/hostile
python3 tests/fixtures/hostile/make_hostile.py "$hostile" >/dev/null
dict=()
case "$ext" in
  ase) dict=(-dict=build-fuzz/ase.dict) ;;
  x) dict=(-dict=build-fuzz/x.dict) ;;
esac
find_seeds() {
  if [[ "$ext" == dds ]]; then
    find "$shared/corpus" tests/fixtures "$shared/fixtures" -type f -iname '*.dds' -print0 2>/dev/null
  elif [[ "$ext" == x ]]; then
    # X seeds: .x / .X files and assimp's extension-less X files.
    find "$shared/corpus" tests/fixtures "$shared/fixtures" "$hostile" -type f \
      \( -iname '*.x' -o -path '*/X/TestFormatDetection' -o -name OV_GetNextToken \) -print0 2>/dev/null
  else
    find "$shared/corpus" tests/fixtures "$shared/fixtures" "$hostile" -type f \
      \( -iname '*.ase' -o -name TestFormatDetection \) -print0 2>/dev/null
  fi
}
if [[ "$ext" == gltf ]]; then
  # .gltf seeds carry their buffers and images (fuzz/fuzz_gltf_files.h unpacks them).
  find "$shared/corpus" tests/fixtures "$shared/fixtures" -type f \( -iname '*.gltf' -o -iname '*.glb' \) \
    -print0 2>/dev/null | xargs -0 python3 fuzz/pack_gltf_seeds.py "$seeds" "$max_len" >/dev/null
else
  # Real files whole up to 1 MiB, bigger ones cut.
  while IFS= read -r -d '' f; do
    head -c "$max_len" "$f" > "$seeds/$(echo "$f" | md5sum | cut -c1-16)"
  done < <(find_seeds)
fi
"$bin" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 "${dict[@]}" \
       -artifact_prefix="$crashes/" -print_final_stats=1 "$work" "$seeds"
