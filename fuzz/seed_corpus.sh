#!/usr/bin/env bash
# Builds a libFuzzer seed folder from the shared corpus's ASE files (including
# assimp's extension-less ASE/TestFormatDetection) and the project's fixtures.
# and the hostile reproducers (tests/fixtures/hostile/make_hostile.py). Files over
# 1 MiB are cut (fuzz/run.sh runs with -max_len 1 MiB).
#   fuzz/seed_corpus.sh OUT_DIR        then: build-fuzz/fuzz/fuzz_ase OUT_DIR
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: fuzz/seed_corpus.sh OUT_DIR}
shared=${ASEKIT_SHARED:-../shared}
mkdir -p "$out"
python3 tests/fixtures/hostile/make_hostile.py build-fuzz/hostile >/dev/null
while IFS= read -r -d '' f; do
  head -c 1048576 "$f" > "$out/$(echo "$f" | md5sum | cut -c1-16)"
done < <(find "$shared/corpus" "$shared/fixtures" tests/fixtures/ase build-fuzz/hostile -type f \
           \( -iname '*.ase' -o -path '*/ASE/TestFormatDetection' \) -print0 2>/dev/null)
echo "seeded $(ls "$out" | wc -l) files into $out"
