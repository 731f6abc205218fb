#!/usr/bin/env python3
"""Skinned exports drawn by another glTF reader: f3d (VTK's glTF importer) under
Xvfb. For each skinned corpus model, `asekit convert` writes the GLB and an OBJ
of the same static pose (asekit skins it on the CPU); f3d draws both with one
camera fitted to the OBJ's bounds, and the figure's silhouettes must agree
(intersection over union of the alpha masks >= 0.9). VTK bounds and clips a
skinned mesh by its un-skinned positions, so an export whose un-skinned mesh
lies away from the drawn pose loses whole limbs (tiny.x: head, arm, leg).

Usage: test_f3d.py ASEKIT CORPUS_DIR. Without f3d or xvfb-run it skips
(exit 77) unless CI=true, where it fails."""
import os, subprocess, sys, tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from needs import have, require  # noqa: E402
from pngutil import alpha_mask, read_png  # noqa: E402

MODELS = ["directx-sdk/Media/Tiny/tiny.x", "directx-sdk/Direct3D/MultiAnimation/tiny_4anim.x",
          "assimp/models/X/test.x", "blitz3d/zenith/scare/models/pistol/pistol.x"]
SIZE = 160
MIN_IOU = 0.9


def obj_bounds(path):
    lo, hi = [1e30] * 3, [-1e30] * 3
    for line in open(path):
        if line.startswith("v "):
            v = [float(t) for t in line.split()[1:4]]
            lo = [min(a, b) for a, b in zip(lo, v)]
            hi = [max(a, b) for a, b in zip(hi, v)]
    return lo, hi


def render(f3d_args, model, out):
    cmd = ["xvfb-run", "-a", "f3d", "--no-background", "--resolution=%d,%d" % (SIZE, SIZE), "--output=" + out]
    subprocess.run(cmd + f3d_args + [model], check=True, timeout=120, capture_output=True)
    return alpha_mask(read_png(out))


def main():
    asekit, corpus = sys.argv[1], sys.argv[2]
    require(tools=["f3d", "xvfb-run"])
    failures, checked = [], 0
    with tempfile.TemporaryDirectory(prefix="asekit_f3d_") as tmp:
        for rel in MODELS:
            src = os.path.join(corpus, rel)
            if not have(lambda ok, why: failures.append(why), paths=[src]):
                continue
            stem = os.path.join(tmp, os.path.basename(rel).replace(".", "_"))
            for ext in (".glb", ".obj"):
                subprocess.run([asekit, "convert", src, "-o", stem + ext], check=True, capture_output=True)
            lo, hi = obj_bounds(stem + ".obj")
            c = [(a + b) / 2 for a, b in zip(lo, hi)]
            r = max(1e-6, max(b - a for a, b in zip(lo, hi)))
            camera = ["--camera-focal-point=%g,%g,%g" % tuple(c), "--camera-view-up=0,1,0",
                      "--camera-position=%g,%g,%g" % (c[0], c[1], c[2] + 3 * r), "--camera-view-angle=30"]
            glb = render(camera, stem + ".glb", stem + "_glb.png")
            ref = render(camera, stem + ".obj", stem + "_obj.png")
            both = sum(a and b for ra, rb in zip(glb, ref) for a, b in zip(ra, rb))
            either = sum(a or b for ra, rb in zip(glb, ref) for a, b in zip(ra, rb))
            iou = both / either if either else 0.0
            checked += 1
            print("%-50s f3d silhouette IoU %.3f (%d / %d px)" % (rel, iou, both, either))
            if iou < MIN_IOU:
                failures.append("%s: IoU %.3f < %.2f" % (rel, iou, MIN_IOU))
    for f in failures:
        print("FAIL:", f)
    if checked == 0:
        print("no model checked")
        return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
