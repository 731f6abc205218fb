#!/usr/bin/env python3
"""`asekit view` under Xvfb (docs/viewer.md, "Testing the viewer").

usage: test_view.py ASEKIT SOURCE_DIR OUT_DIR

Runs the viewer in a virtual X server with --screenshot/--exit-after-frames and
checks the PNG (exists, the window's size, not one flat colour), the exit codes
for bad and missing files, and keyboard input through --script (the same
handler GLFW's key callback calls) via the --state-json report.
Exits 77 (CTest: skipped) only when xvfb-run is not installed, 1 then under CI=true.
"""
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from needs import have, require  # noqa: E402
from pngutil import read_png, distinct_colours, differing_pixels, crop, write_png, far_pixels  # noqa: E402

asekit, source, out = sys.argv[1], sys.argv[2], sys.argv[3]
sample = os.path.join(source, "samples", "desk_lamp.ase")
os.makedirs(out, exist_ok=True)
failures = []

require(tools=["xvfb-run"], hint="apt-get install xvfb xauth, or scripts/install-deps.sh")
xvfb = shutil.which("xvfb-run")


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def view(name, args, size=(640, 480), frames=5, cwd=None):
    png = os.path.join(out, name + ".png")
    state = os.path.join(out, name + ".json")
    for p in (png, state):
        if os.path.exists(p):
            os.remove(p)
    # The viewer's own exit status, through a file: xvfb-run's can be its own (5 when
    # removing its temporary folder fails, which a loaded machine sometimes makes it).
    rc_file = os.path.join(out, name + ".rc")
    if os.path.exists(rc_file):
        os.remove(rc_file)
    cmd = [xvfb, "-a", "-s", "-screen 0 1600x1200x24", "sh", "-c", '"$@"; echo $? > "$0"', rc_file,
           asekit, "view", *args, "--size", "%dx%d" % size, "--screenshot", png, "--exit-after-frames", str(frames),
           "--state-json", state]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=cwd)
    except subprocess.TimeoutExpired:
        check(False, name + ": finished within 120 s")
        return None, None, None
    if os.path.exists(rc_file):
        with open(rc_file) as f:
            r.returncode = int(f.read().strip() or r.returncode)
    if r.returncode not in (0, 1):
        print(r.stdout + r.stderr)
    st = None
    if os.path.exists(state):
        with open(state) as f:
            st = json.load(f)
    return r, (read_png(png) if os.path.exists(png) else None), st


# 1. The sample: starts, renders, screenshot of the window's size, not flat.
r, png, st = view("sample", [sample])
check(r is not None and r.returncode == 0, "sample: exit 0 (%s)" % (r.stderr.strip()[-300:] if r else ""))
check(png is not None, "sample: screenshot written")
if png:
    check((png[0], png[1]) == (640, 480), "sample: screenshot is the window's size (got %dx%d)" % (png[0], png[1]))
    check(distinct_colours(png) > 20, "sample: screenshot is not a flat colour")
check(st is not None and st["loaded"] and st["triangles"] > 0, "sample: model loaded and drawn")

# 1b. A crowd (--crowd, the Crowd field): 9 instances drawn instanced, so 9x the
# triangles with far fewer than 9x the draw calls (opaque submeshes once for all;
# the sample's one transparent submesh per instance), and a different picture.
rc, pngc, stc = view("crowd", [sample, "--crowd", "9"])
check(rc is not None and rc.returncode == 0, "crowd: exit 0")
if st and stc:
    check(stc["crowd"] == 9 and stc["triangles"] == 9 * st["triangles"],
          "crowd: 9 instances drawn (%s triangles, one model %s)" % (stc["triangles"], st["triangles"]))
    check(stc["draw_calls"] < 9 * st["draw_calls"] / 2,
          "crowd: instanced, under half the draw calls of 9 models (%s, one model %s)"
          % (stc["draw_calls"], st["draw_calls"]))
else:
    check(False, "crowd: state written")
if png and pngc:
    check(differing_pixels(png, pngc) > 100, "crowd: the picture shows more than the one model")
rcb, _, _ = view("badcrowd", [sample, "--crowd", "401"])
check(rcb is not None and rcb.returncode == 2, "crowd: --crowd 401 is a usage error (exit 2)")

# 2. Keyboard: W (wireframe), G (grid off), B (skeleton), space (pause), H (help).
r2, png2, st2 = view("keys", [sample, "--frame", "0", "--script", "W,G,B,H,right,right,right"])
check(r2 is not None and r2.returncode == 0, "keys: exit 0")
if st2:
    o = st2["overlays"]
    check(o["wireframe"] and not o["grid"] and o["skeleton"], "keys: W, G, B toggled wireframe, grid, skeleton")
    check(st2["help"], "keys: H opened the help overlay")
    check(not st2["playing"] and abs(st2["frame"] - 3.0) < 1e-6, "keys: --frame 0 paused, 3x right = frame 3 (got %s)"
          % st2.get("frame"))
else:
    check(False, "keys: state written")
r3, _, st3 = view("play", [sample, "--script", "space,l,l,rbracket"])
if st3:
    check(not st3["playing"] and st3["mode"] == "ping-pong" and st3["speed"] == 2.0,
          "keys: space paused, L twice = ping-pong, ] doubled the speed")
if png and png2:
    check(differing_pixels(png, png2) > 100, "keys: the toggles changed the picture")
r4, _, _ = view("badscript", [sample, "--script", "W,nosuchkey"])
check(r4 is not None and r4.returncode == 2, "keys: an unknown --script key is a usage error (exit 2)")

# 3. A bad file: the viewer still runs, shows the error and exits 0.
bad = os.path.join(out, "bad.ase")
with open(bad, "wb") as f:
    f.write(b"this is not a model\x00\xff\n")
r5, png5, st5 = view("bad", [bad])
check(r5 is not None and r5.returncode == 0, "bad file: exit 0")
check(png5 is not None and distinct_colours(png5) > 5, "bad file: screenshot written, not flat")
check(st5 is not None and not st5["loaded"] and st5["errors"] >= 1, "bad file: not loaded, error reported")
truncated = os.path.join(out, "truncated.ase")
with open(sample, "rb") as f:
    data = f.read()
with open(truncated, "wb") as f:
    f.write(data[:len(data) // 2])
r6, png6, _ = view("truncated", [truncated])
check(r6 is not None and r6.returncode == 0 and png6 is not None, "truncated file: exit 0 with a screenshot")

# 4. A missing file: the window shows the error, the screenshot is written, exit 1.
r7, png7, st7 = view("missing", [os.path.join(out, "no-such-file.ase")])
check(r7 is not None and r7.returncode == 1, "missing file: exit 1 in automated mode")
check(png7 is not None and st7 is not None and not st7["loaded"], "missing file: screenshot of the error written")

# 5. No file at all: an empty viewer.
r8, png8, _ = view("empty", [])
check(r8 is not None and r8.returncode == 0 and png8 is not None, "no file: empty viewer, exit 0")

# 6. Automatic reload: the file turns bad while the viewer runs; it must notice
# (mtime poll) and show the error instead of the model, without exiting.
import threading
live = os.path.join(out, "live.ase")
shutil.copyfile(sample, live)


def spoil():
    import time
    time.sleep(2.5)
    with open(live, "wb") as f:
        f.write(b"garbage\n")


t = threading.Thread(target=spoil)
t.start()
r10, _, st10 = view("reload", [live], frames=600)
t.join()
check(r10 is not None and r10.returncode == 0 and st10 is not None and not st10["loaded"] and st10["errors"] >= 1,
      "reload: a change on disk was picked up (now showing the error)")

# 6b. A corpus file (tiny.x, skinned): starts and renders; K with a selected
# joint colours the skin by that joint's weights, so the picture changes.
corpus = os.environ.get("ASEKIT_CORPUS_DIR", os.path.join(source, "..", "shared", "corpus"))
tiny = os.path.join(corpus, "directx-sdk", "Media", "Tiny", "tiny.x")
if have(check, paths=[tiny]):
    ra, pa, sa = view("tiny", [tiny, "--frame", "10", "--select", "Bip01_Spine"])
    rb, pb, sb = view("tiny_weights", [tiny, "--frame", "10", "--select", "Bip01_Spine", "--script", "K"])
    check(ra is not None and ra.returncode == 0 and sa is not None and sa["loaded"] and sa["triangles"] > 0,
          "tiny.x: loaded and drawn")
    check(pa is not None and pb is not None and differing_pixels(pa, pb) > 500,
          "tiny.x: K shows the selected joint's bone weights")

# 6c. glTF: the sample's own .glb export opens and draws like the sample.
glb = os.path.join(out, "sample_export.glb")
rc = subprocess.run([asekit, "convert", sample, "-o", glb], capture_output=True, text=True, timeout=120)
check(rc.returncode == 0, "glb: the sample converts (%s)" % rc.stderr.strip()[-300:])
if rc.returncode == 0:
    rg, pg, sg = view("sample_glb", [glb, "--frame", "0"])
    rs, ps, ss = view("sample_f0", [sample, "--frame", "0"])
    check(rg is not None and rg.returncode == 0 and sg is not None and sg["loaded"] and sg["triangles"] > 0,
          "glb: loaded and drawn")
    check(sg is not None and ss is not None and sg["triangles"] == ss["triangles"], "glb: same triangle count")
    # The 3D view right of the scene panel (whose text names the file and format).
    view_box = (340, 60, 640, 380)
    check(pg is not None and ps is not None and differing_pixels(pg, ps, view_box) < 0.005 * 300 * 320 / 9,
          "glb: the 3D view looks like the sample's (%s sampled pixels differ)"
          % (differing_pixels(pg, ps, view_box) if pg and ps else "?"))

# 6d. Hangul names (tests/fixtures/encoding, CP949) in the node tree: drawn with
# the CJK font (docs/encodings.md). The tree's region is compared with a golden
# crop, and checked independently: it must differ clearly from the same view
# drawn with the default font only (ASEKIT_CJK_FONT pointing nowhere: '?'
# placeholders), and the names' row must hold glyph ink.
NODE_BOX = (8, 222, 200, 258)  # the two rows "받침대 [mesh]" / "전등갓 [mesh]" at 640x480 (below the filter box)


# Run in the fixture's folder with a relative path, so that the panel's path
# line (and the tree below it) does not depend on where the tree is checked out.
hdir = os.path.join(os.path.abspath(source), "tests", "fixtures", "encoding")
out = os.path.abspath(out)
asekit = os.path.abspath(asekit) if os.path.exists(asekit) else asekit
hangul, htex = "hangul_cp949.ase", "textures"
rh, ph, sh = view("hangul", [hangul, "--frame", "0", "--texture-dir", htex], cwd=hdir)
saved = os.environ.pop("ASEKIT_CJK_FONT", None)
os.environ["ASEKIT_CJK_FONT"] = os.path.join(out, "no-such-font.ttf")
rn, pn, _ = view("hangul_default_font", [hangul, "--frame", "0", "--texture-dir", htex], cwd=hdir)
del os.environ["ASEKIT_CJK_FONT"]
if saved is not None:
    os.environ["ASEKIT_CJK_FONT"] = saved
check(rh is not None and rh.returncode == 0 and sh is not None and sh["loaded"], "hangul: loaded")
check(rn is not None and "no CJK font" in rn.stderr and rn.stderr.count("no CJK font") == 1,
      "hangul: a missing font gives one warning and the default font")
if ph and pn:
    got, plain = crop(ph, NODE_BOX), crop(pn, NODE_BOX)
    write_png(os.path.join(out, "hangul_nodes.png"), got)
    area = (NODE_BOX[2] - NODE_BOX[0]) * (NODE_BOX[3] - NODE_BOX[1])
    ink = sum(1 for r in got[3] for i in range(0, len(r), 3) if r[i] > 150 and r[i + 1] > 150 and r[i + 2] > 150)
    check(ink > 150, "hangul: the node rows hold glyph ink (%d bright pixels)" % ink)
    check(far_pixels(got, plain) > 0.04 * area,
          "hangul: the names differ clearly from the default font's placeholders (%d of %d pixels)"
          % (far_pixels(got, plain), area))
    golden = os.path.join(source, "tests", "golden", "view_hangul_nodes.png")
    if os.environ.get("ASEKIT_UPDATE_GOLDEN") == "1":
        write_png(golden, got)
    want = read_png(golden) if os.path.exists(golden) else None
    check(want is not None and (want[0], want[1]) == (got[0], got[1]) and far_pixels(got, want) < 0.02 * area,
          "hangul: the node tree matches tests/golden/view_hangul_nodes.png (%s of %d pixels differ by > 48)"
          % (far_pixels(got, want) if want and (want[0], want[1]) == (got[0], got[1]) else "?", area))
else:
    check(False, "hangul: both screenshots written")

# 7. Without a display the viewer fails fast with exit 1 (run-sample.sh relies on it).
env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
try:
    r9 = subprocess.run([asekit, "view", sample, "--exit-after-frames", "1"], env=env, capture_output=True,
                        text=True, timeout=60)
    check(r9.returncode == 1 and "cannot open a window" in r9.stderr, "no display: exit 1 with a message")
except subprocess.TimeoutExpired:
    check(False, "no display: does not hang")

if failures:
    print("%d check(s) failed; images in %s" % (len(failures), out))
    sys.exit(1)
print("all viewer checks passed")
