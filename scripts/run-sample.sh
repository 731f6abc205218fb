#!/usr/bin/env bash
# The main job (README): installs what is missing, builds asekit, and shows the
# bundled sample, samples/desk_lamp.ase:
#   - with a display (DISPLAY or WAYLAND_DISPLAY set, and a window opens): the
#     interactive viewer, `asekit view` (close the window to finish);
#   - otherwise (CI, ssh without X forwarding): renders the animation headlessly
#     to PNG files and a contact sheet under build/sample-out/ and says where.
# ASEKIT_HEADLESS=1 forces the headless path; CI (set by most CI services)
# implies it, so the script never waits on a window nobody will close.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target asekit_cli
asekit=./build/apps/asekit/asekit
sample=samples/desk_lamp.ase
"$asekit" info "$sample"

want_window=0
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" && -z "${CI:-}" && "${ASEKIT_HEADLESS:-0}" != 1 ]] &&
   "$asekit" view --help >/dev/null 2>&1; then
  want_window=1
fi
if ((want_window)); then
  echo "run-sample: opening the viewer (H in the window lists the keys)"
  # Exit 1 before any frame means no window could be opened: fall back below.
  if "$asekit" view "$sample"; then
    exit 0
  fi
  echo "run-sample: the viewer could not open a window; rendering headlessly instead"
fi

out=build/sample-out
mkdir -p "$out"
rm -f "$out"/frame_*.png
"$asekit" render "$sample" -o "$out/frame_{frame}.png" --frames 0:60:5 --size 640x480 >/dev/null
"$asekit" render "$sample" -o "$out/contact_sheet.png" --contact-sheet 12 --size 320x240 >/dev/null
count=$(find "$out" -name 'frame_*.png' | wc -l)
echo "run-sample: no display; rendered the animation headlessly:"
echo "  $count frames: $out/frame_0000.png .. $out/frame_0060.png"
echo "  contact sheet: $out/contact_sheet.png"
