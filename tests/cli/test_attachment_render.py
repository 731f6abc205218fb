#!/usr/bin/env python3
"""pistol.x in tiny.x's right hand, rendered by `asekit render` (docs/character.md).

Two checks at two times of a clip:
- a golden PNG per time (tests/golden, the metric of docs/rendering.md);
- one that does not trust the renderer's picture: the pistol's vertices are posed
  here (the hand's world from `asekit sample`, the offset from the character file
  by explicit rotations, the pistol's posed vertices from `asekit mesh`) and
  projected with the render's camera (`--camera-json`); every pixel that differs
  from the render without the attachment must lie inside that projected box.

usage: test_attachment_render.py ASEKIT_BINARY SOURCE_DIR CORPUS_DIR
ASEKIT_UPDATE_GOLDENS=1 writes missing or failing goldens (review them: docs/rendering.md).
"""
import json
import math
import os
import shutil
import sys
import tempfile

from cliutil import check, finish, runner

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import pngutil  # noqa: E402

BIN, SRC, CORPUS = sys.argv[1], sys.argv[2], sys.argv[3]
GOLDEN = os.path.join(SRC, 'tests', 'golden')
TINY_DIR = os.path.join(CORPUS, 'directx-sdk', 'Media', 'Tiny')
ANIM_DIR = os.path.join(CORPUS, 'directx-sdk', 'Direct3D', 'MultiAnimation')
PISTOL_DIR = os.path.join(CORPUS, 'blitz3d', 'zenith', 'scare', 'models', 'pistol')
SIZE = (256, 192)
MARGIN_PX = 2  # antialiasing (MSAA) may touch the pixels next to the projected box
run = runner(BIN)


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def transpose(m):
    return [list(r) for r in zip(*m)]


def apply(m, p):
    """Column-vector m · (p, 1)."""
    v = [p[0], p[1], p[2], 1.0]
    return [sum(m[i][k] * v[k] for k in range(4)) for i in range(4)]


def offset(t, deg, s):
    """T · Rz · Ry · Rx · S (column vectors), a positive X angle turning Y toward Z."""
    cx, sx = math.cos(math.radians(deg[0])), math.sin(math.radians(deg[0]))
    cy, sy = math.cos(math.radians(deg[1])), math.sin(math.radians(deg[1]))
    cz, sz = math.cos(math.radians(deg[2])), math.sin(math.radians(deg[2]))
    rx = [[1, 0, 0, 0], [0, cx, -sx, 0], [0, sx, cx, 0], [0, 0, 0, 1]]
    ry = [[cy, 0, sy, 0], [0, 1, 0, 0], [-sy, 0, cy, 0], [0, 0, 0, 1]]
    rz = [[cz, -sz, 0, 0], [sz, cz, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    tr = [[1, 0, 0, t[0]], [0, 1, 0, t[1]], [0, 0, 1, t[2]], [0, 0, 0, 1]]
    sc = [[s, 0, 0, 0], [0, s, 0, 0], [0, 0, s, 0], [0, 0, 0, 1]]
    return matmul(tr, matmul(rz, matmul(ry, matmul(rx, sc))))


# tiny.x is Direct3D (left-handed, Y up); render loads it as GL (right-handed, Y
# up): (x, y, z) → (x, y, −z). The offset is written in the file's own axes.
FLIP_Z = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]]
T, R, S = [2.0, -1.0, 3.0], [90.0, 0.0, 30.0], 40.0

tmp = tempfile.mkdtemp(prefix='asekit_attach_render_')
try:
    tiny = {'asekit_character': 1, 'model': 'tiny.x',
            'animation_sources': [{'file': 'tiny_4anim.x', 'prefix': '4anim/'}],
            'clips': [{'name': 'walk', 'source': '4anim/Walk'}],
            'attachments': [{'name': 'pistol', 'model': 'pistol.x', 'bone': 'Bip01_R_Hand',
                             'translation': T, 'rotation_deg': R, 'scale': S}]}
    with_file = os.path.join(tmp, 'tiny.character.json')
    without_file = os.path.join(tmp, 'tiny_bare.character.json')
    with open(with_file, 'w') as f:
        json.dump(tiny, f)
    with open(without_file, 'w') as f:
        json.dump(dict(tiny, attachments=[]), f)
    dirs = ['--texture-dir', TINY_DIR, '--texture-dir', ANIM_DIR, '--texture-dir', PISTOL_DIR]
    rc, out, err = run('info', os.path.join(PISTOL_DIR, 'pistol.x'), '--json')
    check('info pistol.x', rc == 0, err)
    pistol_clip_s = json.loads(out)['clips'][0]['end_s'] if rc == 0 else 1.0
    for t in (0.3, 0.8):
        name = 'character_tiny_pistol_walk_%.2f' % t
        imgs, cams = {}, {}
        for key, path in (('with', with_file), ('without', without_file)):
            png, cam = os.path.join(tmp, key + '.png'), os.path.join(tmp, key + '.json')
            rc, _, err = run('render', path, *dirs, '--clip', 'walk', '--time', repr(t), '--size', '%dx%d' % SIZE,
                             '--no-grid', '-o', png, '--camera-json', cam)
            check('render %s %s' % (name, key), rc == 0, err)
            if rc != 0:
                continue
            imgs[key] = pngutil.read_png(png)
            with open(cam) as f:
                cams[key] = json.load(f)
            if key == 'with':
                shutil.copy(png, os.path.join(tmp, name + '.png'))
        if len(imgs) != 2:
            continue
        # The golden.
        golden = os.path.join(GOLDEN, name + '.png')
        frac = pngutil.golden_fraction(imgs['with'], pngutil.read_png(golden)) if os.path.exists(golden) else 1.0
        if frac >= pngutil.MAX_FRACTION and os.environ.get('ASEKIT_UPDATE_GOLDENS') == '1':
            shutil.copy(os.path.join(tmp, name + '.png'), golden)
            print('wrote golden ' + golden)
            frac = 0.0
        check('golden %s (%.4f of the pixels differ)' % (name, frac), frac < pngutil.MAX_FRACTION, golden)

        # The independent check: the same camera with and without the attachment.
        check('%s: the attachment does not move the camera' % name, cams['with'] == cams['without'])
        rc, out, err = run('sample', with_file, *dirs, '--clip', 'walk', '--time', repr(t), '--axes', 'gl',
                           '--node', 'Bip01_R_Hand', '--json')
        nodes = json.loads(out)['nodes'] if rc == 0 else []
        check('%s: sample --node prints the one node' % name, len(nodes) == 1, err)
        rc, out, err = run('mesh', os.path.join(PISTOL_DIR, 'pistol.x'), '--axes', 'gl', '--time',
                           repr(math.fmod(t, pistol_clip_s)), '--json')
        meshes = json.loads(out)['meshes'] if rc == 0 else []
        check('%s: the pistol has posed meshes' % name, len(meshes) == 3, err)
        if not nodes or not meshes:
            continue
        hand = transpose(nodes[0]['world'])  # JSON rows are the images of the axes
        world = matmul(hand, matmul(FLIP_Z, matmul(offset(T, R, S), FLIP_Z)))
        view, proj = transpose(cams['with']['view']), transpose(cams['with']['projection'])
        vp = matmul(proj, view)
        xs, ys = [], []
        for m in meshes:
            for p in m['positions']:
                c = apply(vp, apply(world, p)[:3])
                xs.append((c[0] / c[3] + 1) * 0.5 * SIZE[0])
                ys.append((1 - c[1] / c[3]) * 0.5 * SIZE[1])
        box = (min(xs) - MARGIN_PX, min(ys) - MARGIN_PX, max(xs) + MARGIN_PX, max(ys) + MARGIN_PX)
        diff = pngutil.differing(imgs['with'], imgs['without'])
        outside = [(x, y) for x, y in diff if not (box[0] <= x + 0.5 <= box[2] and box[1] <= y + 0.5 <= box[3])]
        check('%s: the attachment changes pixels (%d)' % (name, len(diff)), len(diff) >= 20, box)
        check('%s: every changed pixel lies in the pistol\'s projected box %s' % (name, tuple(round(v) for v in box)),
              not outside, '%d outside, e.g. %s' % (len(outside), outside[:10]))
        area = (box[2] - box[0]) * (box[3] - box[1])
        check('%s: the projected box is small (%d px²), so the check is tight' % (name, area),
              0 < area < 0.25 * SIZE[0] * SIZE[1])
finally:
    shutil.rmtree(tmp, ignore_errors=True)

finish()
