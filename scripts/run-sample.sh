#!/usr/bin/env bash
# The main job (README): installs what is missing, builds asekit, and runs it on
# the bundled sample, samples/desk_lamp.ase.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target asekit_cli
./build/apps/asekit/asekit info samples/desk_lamp.ase
