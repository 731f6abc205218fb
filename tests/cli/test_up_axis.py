#!/usr/bin/env python3
"""--up (docs/cli.md): tiny_4anim.x is stored Z-up and lies on its back.

usage: test_up_axis.py ASEKIT SOURCE_DIR CORPUS_DIR NODE_MODULES OUT_DIR

- convert --up z: the glTF re-imports standing: `asekit sample` of the .glb
  puts Bip01_Head's world position above Bip01_L_Foot's along +Y by most of the
  body's length (without --up: about level), and the Khronos validator reports
  no errors (skipped without node / the validator, a failure under CI=true);
- render --up z: the silhouette is taller than wide and matches the render of
  that standing .glb (same framing rule), while the plain render lies flat;
- a character file on tiny_4anim.x: converted with --up z its model and clips
  stand, as for the model file, without it they lie, and no warning says --up
  was ignored;
- --up x is a usage error (exit 2).
"""
import json
import os
import shutil
import subprocess
import sys

asekit, source, corpus, node_modules, out = sys.argv[1:6]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from needs import have, require  # noqa: E402
from pngutil import read_png  # noqa: E402

os.makedirs(out, exist_ok=True)
tiny = os.path.join(corpus, "directx-sdk", "Direct3D", "MultiAnimation", "tiny_4anim.x")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(*args):
    return subprocess.run([asekit, *args], capture_output=True, text=True, timeout=300)


require(paths=[tiny])


def head_and_foot_y(model, *extra):
    r = run("sample", model, "--axes", "gl", "--time", "0", "--json", *extra)
    check(r.returncode == 0, "sample %s: exit 0 (%s)" % (os.path.basename(model), r.stderr.strip()[-200:]))
    nodes = {n["name"]: n for n in json.loads(r.stdout)["nodes"]} if r.returncode == 0 else {}
    head, foot = nodes.get("Bip01_Head"), nodes.get("Bip01_L_Foot")
    if not head or not foot:
        check(False, "sample names Bip01_Head and Bip01_L_Foot")
        return 0.0, 0.0, 1.0
    h, f = head["world"][3][:3], foot["world"][3][:3]
    return h[1], f[1], sum((a - b) ** 2 for a, b in zip(h, f)) ** 0.5


# 1. convert --up z re-imports standing.
glb = os.path.join(out, "tiny_4anim_up.glb")
plain_glb = os.path.join(out, "tiny_4anim_plain.glb")
r = run("convert", tiny, "--up", "z", "-o", glb)
check(r.returncode == 0 and os.path.exists(glb), "convert --up z: exit 0 (%s)" % r.stderr.strip()[-200:])
r = run("convert", tiny, "-o", plain_glb)
check(r.returncode == 0, "convert without --up: exit 0")
hy, fy, length = head_and_foot_y(glb)
check(hy - fy > 0.8 * length, "convert --up z: head %.1f above foot %.1f (length %.1f) along +Y" % (hy, fy, length))
hy0, fy0, length0 = head_and_foot_y(plain_glb)
check(abs(hy0 - fy0) < 0.3 * length0, "without --up the glTF lies flat (head %.1f, foot %.1f)" % (hy0, fy0))

if have(check, paths=[os.path.join(node_modules, "gltf-validator")], tools=["node"],
        hint="npm install --prefix build/node gltf-validator"):
    node = shutil.which("node")
    v = subprocess.run([node, os.path.join(source, "tests", "gltf", "validate.mjs"), glb], capture_output=True,
                       text=True, timeout=300, env={**os.environ, "NODE_PATH": node_modules})
    rep = json.loads(v.stdout)[0] if v.returncode == 0 and v.stdout.strip() else {}
    check(rep.get("numErrors") == 0, "validator: no errors in the --up z glTF (%s)" % rep.get("messages", v.stderr)[:3])


# 2. render --up z stands, like the standing glTF.
def silhouette(path):
    w, h, ch, rows = read_png(path)
    bg = rows[0][0:3]
    mask = set()
    for y in range(h):
        row = rows[y]
        for x in range(w):
            p = row[x * ch:x * ch + 3]
            if max(abs(p[k] - bg[k]) for k in range(3)) > 24:
                mask.add((x, y))
    return mask


def extent(mask):
    xs, ys = [p[0] for p in mask], [p[1] for p in mask]
    return (max(xs) - min(xs) + 1, max(ys) - min(ys) + 1) if mask else (0, 0)


shots = {}
for name, args in (("up", [tiny, "--up", "z"]), ("plain", [tiny]), ("glb", [glb])):
    png = os.path.join(out, "tiny_4anim_%s.png" % name)
    r = run("render", *args, "--no-grid", "--size", "240x320", "-o", png)
    check(r.returncode == 0 and os.path.exists(png), "render %s: exit 0 (%s)" % (name, r.stderr.strip()[-200:]))
    shots[name] = silhouette(png) if os.path.exists(png) else set()
(wu, hu), (wp, hp) = extent(shots["up"]), extent(shots["plain"])
check(hu > 1.5 * wu, "render --up z: the silhouette stands (%dx%d)" % (wu, hu))
check(hp < wp, "render without --up: the silhouette lies (%dx%d)" % (wp, hp))
a, b = shots["up"], shots["glb"]
iou = len(a & b) / max(1, len(a | b))
check(iou > 0.9, "render --up z matches the standing glTF's render (IoU %.3f)" % iou)

# 3. A character file: --up turns its model and its clips.
char = os.path.join(out, "tiny_up.character.json")
with open(char, "w") as f:
    json.dump({"asekit_character": 1, "model": "tiny_4anim.x",
               "clips": [{"name": "walk", "source": "Walk", "start_frame": 0, "end_frame": 20}]}, f)
where = ["--texture-dir", os.path.dirname(tiny)]
for up, name in ((["--up", "z"], "up"), ([], "plain")):
    char_glb = os.path.join(out, "tiny_%s.character.glb" % name)
    r = run("convert", char, *up, "-o", char_glb, *where)
    check(r.returncode == 0 and os.path.exists(char_glb),
          "convert character %s: exit 0 (%s)" % (" ".join(up), r.stderr.strip()[-200:]))
    check("cli.up" not in r.stderr, "convert character %s: no warning that --up is ignored" % " ".join(up))
    hy, fy, length = head_and_foot_y(char_glb)
    if up:
        check(hy - fy > 0.8 * length, "character --up z: head %.1f above foot %.1f (length %.1f)" % (hy, fy, length))
    else:
        check(abs(hy - fy) < 0.3 * length, "character without --up lies flat (head %.1f, foot %.1f)" % (hy, fy))

# 4. Bad value.
r = run("render", tiny, "--up", "x", "-o", os.path.join(out, "bad.png"))
check(r.returncode == 2, "--up x: usage error (exit 2)")

if failures:
    print("%d check(s) failed" % len(failures))
    sys.exit(1)
print("all --up checks passed")
