#!/usr/bin/env bash
# `asekit render` end to end: single frame, --frames sequence, contact sheet,
# exit codes (docs/cli.md). Usage: test_render_cli.sh ASEKIT SOURCE_DIR
set -euo pipefail
asekit=$1
src=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
png() { [[ -s "$1" ]] && [[ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" == 89504e470d0a1a0a ]]; }

"$asekit" render "$src/samples/desk_lamp.ase" -o "$out/one.png" --frame 12 --size 96x64 >/dev/null
png "$out/one.png" || fail "single frame"
"$asekit" render "$src/samples/desk_lamp.ase" -o "$out/seq_{frame}.png" --frames 0:6:3 --size 48x32 >"$out/list"
for f in 0000 0003 0006; do png "$out/seq_$f.png" || fail "sequence frame $f"; done
[[ $(wc -l <"$out/list") == 3 ]] || fail "sequence prints one path per file"
"$asekit" render "$src/samples/desk_lamp.ase" -o "$out/sheet.png" --contact-sheet 4 --size 48x32 \
  --wireframe --skeleton --no-grid --background 102030 >/dev/null
png "$out/sheet.png" || fail "contact sheet"
[[ $(ls "$out" | grep -c '\.tmp') == 0 ]] || fail "temporary files left behind"

"$asekit" render "$src/samples/desk_lamp.ase" -o "$out/crowd1.png" --crowd 1 --time 0.4 --size 96x64 >/dev/null
"$asekit" render "$src/samples/desk_lamp.ase" -o "$out/crowd9.png" --crowd 9 --time 0.4 --size 96x64 >/dev/null
png "$out/crowd9.png" || fail "--crowd 9"
! cmp -s "$out/crowd1.png" "$out/crowd9.png" || fail "--crowd 9 draws more than one instance"
rc=0; "$asekit" render "$src/samples/desk_lamp.ase" -o "$out/x.png" --crowd 0 2>/dev/null || rc=$?
[[ $rc == 2 ]] || fail "--crowd 0 must be usage error 2 (got $rc)"
# Both drawing paths (their images are compared in test_render's Instanced tests).
"$asekit" render "$src/samples/desk_lamp.ase" -o "$out/crowd9s.png" --crowd 9 --crowd-draw separate --time 0.4 \
  --size 96x64 >/dev/null
png "$out/crowd9s.png" || fail "--crowd-draw separate"
# Through a file: `grep -q` quits at the first match and, under pipefail, the
# help writer's SIGPIPE failed the pipe now and then.
"$asekit" render --help >"$out/help"
grep -q -- '--crowd-draw' "$out/help" || fail "--help names --crowd-draw"
rc=0; "$asekit" render "$src/samples/desk_lamp.ase" -o "$out/x.png" --crowd 4 --crowd-draw both 2>/dev/null || rc=$?
[[ $rc == 2 ]] || fail "--crowd-draw both must be usage error 2 (got $rc)"
rc=0; "$asekit" render "$src/samples/desk_lamp.ase" -o "$out/x.png" --crowd-draw separate 2>/dev/null || rc=$?
[[ $rc == 2 ]] || fail "--crowd-draw without --crowd must be usage error 2 (got $rc)"
rc=0; "$asekit" render "$src/samples/desk_lamp.ase" -o "$out/x.png" --frames 0:4 2>/dev/null || rc=$?
[[ $rc == 2 ]] || fail "--frames without {frame} must be usage error 2 (got $rc)"
rc=0; "$asekit" render "$src/samples/desk_lamp.ase" -o "$out/x.png" --size 0x0 2>/dev/null || rc=$?
[[ $rc == 2 ]] || fail "bad --size must be 2 (got $rc)"
rc=0; "$asekit" render "$out/missing.ase" -o "$out/x.png" 2>/dev/null || rc=$?
[[ $rc == 1 ]] || fail "unreadable input must be 1 (got $rc)"
rc=0; "$asekit" render "$src/samples/desk_lamp.ase" -o "$out/no/such/dir/x.png" 2>/dev/null || rc=$?
[[ $rc == 1 ]] || fail "unwritable output must be 1 (got $rc)"
[[ ! -e "$out/x.png" ]] || fail "no output on failure"
echo "render CLI: ok"
