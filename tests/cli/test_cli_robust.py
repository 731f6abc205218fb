#!/usr/bin/env python3
"""The asekit CLI on hostile inputs (issue 11): no crash, no hang, no unbounded growth,
no file read from outside the allowed folders, one exit code for one bad value.

usage: test_cli_robust.py ASEKIT_BINARY SOURCE_DIR
The reproducers come from tests/fixtures/hostile/make_hostile.py. Prints one line per
check, exits non-zero if any failed.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

from cliutil import check, finish

BIN, SRC = sys.argv[1], sys.argv[2]
SAMPLE = os.path.join(SRC, 'samples', 'desk_lamp.ase')
sys.path.insert(0, os.path.join(SRC, 'tests', 'fixtures', 'hostile'))
import make_hostile  # noqa: E402


def run(*args, timeout=60):
    """(exit code, stdout, stderr); a hang counts as exit code 'timeout'."""
    try:
        p = subprocess.run([BIN, *args], capture_output=True, text=True, errors='replace', timeout=timeout)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return 'timeout', '', ''


def has_render():
    return run('render', '--help')[0] == 0


tmp = tempfile.mkdtemp(prefix='asekit_robust_')
try:
    hostile = os.path.join(tmp, 'hostile')
    make_hostile.write_all(hostile)
    H = lambda name: os.path.join(hostile, name)  # noqa: E731

    # SUBMATERIAL -1 / 2147483647 with MTLID faces: SIGFPE (% 0) in every command before.
    for name in ('sub_negative.ase', 'sub_int_max.ase'):
        rc, out, err = run('info', H(name), '--json')
        check(name + ': info exits 0', rc == 0, (rc, err))
        if rc == 0:
            codes = [d['code'] for d in json.loads(out)['diagnostics']]
            check(name + ': the empty slot is reported', 'scene.empty-submaterial' in codes, codes)
        rc, out, err = run('mesh', H(name), '--json')
        check(name + ': mesh exits 0', rc == 0 and json.loads(out)['meshes'], (rc, err))
        rc, _, err = run('convert', H(name), '-o', os.path.join(tmp, name + '.glb'))
        check(name + ': convert exits 0', rc == 0, (rc, err))
        if has_render():
            rc, _, err = run('render', H(name), '-o', os.path.join(tmp, name + '.png'), '--size', '32x32')
            check(name + ': render exits 0', rc == 0, (rc, err))
    folder = os.path.join(tmp, 'batch')
    os.makedirs(folder)
    shutil.copy(H('sub_negative.ase'), folder)
    shutil.copy(SAMPLE, folder)
    rc, _, err = run('convert', folder, '-o', os.path.join(tmp, 'batch_out'))
    check('folder conversion survives SUBMATERIAL -1', rc == 0 and 'asekit convert: 2 converted' in err, (rc, err))

    rc, out, err = run('info', H('first_frame_huge.ase'), '--json')
    check('SCENE_FIRSTFRAME 2000000000 loads', rc == 0 and json.loads(out)['time']['first_frame'] == 2000000000,
          (rc, err))

    # MSZIP chunks inflating past the declared total: an error, and bounded memory.
    # A sanitizer build (scripts/test.sh sets ASEKIT_SANITIZED) carries shadow memory and a
    # quarantine: the bound is doubled there; the Release run checks the real one.
    limit = 400 if os.environ.get('ASEKIT_SANITIZED') else 200
    for name, limit_mb in (('mszip_bomb.x', limit), ('mszip_bomb_big.x', limit)):
        # Peak resident memory of the child (works under ASan, unlike an address-space limit).
        code = ('import resource, subprocess, sys; subprocess.run(sys.argv[1:], capture_output=True); '
                'print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)')
        p = subprocess.run([sys.executable, '-c', code, BIN, 'info', H(name)], capture_output=True, text=True,
                           timeout=120)
        peak_mb = int(p.stdout.strip() or 0) / 1024
        check(name + ': info peaks below %d MiB (was 268 MiB for the big one)' % limit_mb, 0 < peak_mb < limit_mb,
              peak_mb)
        rc, out, err = run('info', H(name), '--json')
        codes = [(d['code'], d['severity']) for d in json.loads(out)['diagnostics']] if rc == 0 else []
        check(name + ': x.inflate-size is an error', ('x.inflate-size', 'error') in codes, (rc, codes, err))

    # Non-regular files on the single-file path: refused, never waited on or read without bound.
    fifo = os.path.join(tmp, 'x.ase')
    os.mkfifo(fifo)
    rc, _, err = run('info', fifo, timeout=20)
    check('a FIFO named x.ase is refused (exit 1, no hang)', rc == 1 and 'not a regular file' in err, (rc, err))
    zero = os.path.join(tmp, 'zero.x')
    os.symlink('/dev/zero', zero)
    rc, _, err = run('info', zero, timeout=20)
    check('/dev/zero as .x is refused (exit 1, no growth)', rc == 1 and 'not a regular file' in err, (rc, err))

    # One exit code (2, bad usage) for a non-finite time, in every command.
    for args in (('sample', SAMPLE, '--frame', 'nan'), ('sample', SAMPLE, '--tick', 'inf'),
                 ('mesh', SAMPLE, '--time', 'nan'), ('mesh', SAMPLE, '--frame', '-inf'),
                 ('convert', SAMPLE, '-o', os.path.join(tmp, 'nan.obj'), '--frame', 'nan')) + \
            ((('render', SAMPLE, '-o', os.path.join(tmp, 'nan.png'), '--frame', 'nan'),) if has_render() else ()):
        rc, _, err = run(*args)
        check(' '.join(args[:1] + args[-2:]) + ' is a usage error (2)', rc == 2, (rc, err))

    # Files a model names, reached through symlinks that leave the allowed folders: refused.
    outside = os.path.join(tmp, 'outside')
    os.makedirs(os.path.join(outside, 'textures'))
    secret = b'\x89PNG\r\n\x1a\n' + b'SECRET-OUTSIDE-BYTES' * 8
    for p in (os.path.join(outside, 'secret.png'), os.path.join(outside, 'textures', 'lamp_panel.png')):
        with open(p, 'wb') as f:
            f.write(secret)
    model = os.path.join(tmp, 'model')
    os.makedirs(model)
    with open(SAMPLE) as f:
        lamp = f.read()
    # desk_lamp names C:\lamp_project\textures\lamp_panel.png: a folder symlink "textures" leads out.
    with open(os.path.join(model, 'lamp.ase'), 'w') as f:
        f.write(lamp)
    os.symlink(os.path.join(outside, 'textures'), os.path.join(model, 'textures'))
    # A file symlink leads out too.
    with open(os.path.join(model, 'lamp2.ase'), 'w') as f:
        f.write(lamp.replace('lamp_panel.png', 'panel2.png'))
    os.symlink(os.path.join(outside, 'secret.png'), os.path.join(model, 'panel2.png'))
    for name in ('lamp.ase', 'lamp2.ase'):
        rc, out, err = run('info', os.path.join(model, name), '--json')
        j = json.loads(out) if rc == 0 else {}
        resolved = [m.get('resolved') for mat in j.get('materials', []) for m in mat.get('maps', [])]
        codes = [d['code'] for d in j.get('diagnostics', [])]
        check(name + ': a texture through a symlink leading out is not resolved',
              rc == 0 and resolved and all(r is None for r in resolved) and 'scene.texture-outside' in codes,
              (rc, resolved, codes, err))
        glb = os.path.join(tmp, name + '.glb')
        rc, _, err = run('convert', os.path.join(model, name), '-o', glb)
        with open(glb, 'rb') as f:
            check(name + ': the GLB does not embed the outside file', rc == 0 and b'SECRET-OUTSIDE' not in f.read(),
                  (rc, err))
        gltf_dir = os.path.join(tmp, name + '_gltf')
        os.makedirs(gltf_dir)
        rc, _, err = run('convert', os.path.join(model, name), '-o', os.path.join(gltf_dir, 'out.gltf'))
        copied = [f for f in os.listdir(gltf_dir) if f not in ('out.gltf', 'out.bin')]
        check(name + ': .gltf output copies no outside file', rc == 0 and copied == [], (rc, copied, err))
    # --texture-dir admits its own folder, not a symlink inside it that leads out.
    texdir = os.path.join(tmp, 'texdir')
    os.makedirs(texdir)
    os.symlink(os.path.join(outside, 'secret.png'), os.path.join(texdir, 'panel2.png'))
    rc, out, err = run('info', os.path.join(model, 'lamp2.ase'), '--json', '--texture-dir', texdir)
    j = json.loads(out) if rc == 0 else {}
    resolved = [m.get('resolved') for mat in j.get('materials', []) for m in mat.get('maps', [])]
    check('--texture-dir: a symlink inside it leading out is refused', rc == 0 and all(r is None for r in resolved),
          (rc, resolved))
    # A glTF whose image is a symlink leading out, and whose buffer is.
    gl = os.path.join(tmp, 'gl')
    os.makedirs(gl)
    rc, _, err = run('convert', SAMPLE, '-o', os.path.join(gl, 'lamp.gltf'))
    check('convert writes a .gltf with an image', rc == 0, err)
    images = [f for f in os.listdir(gl) if f.startswith('lamp_0.')]
    if images:
        os.remove(os.path.join(gl, images[0]))
        os.symlink(os.path.join(outside, 'secret.png'), os.path.join(gl, images[0]))
        glb = os.path.join(tmp, 'gl_image.glb')
        rc, out, err = run('convert', os.path.join(gl, 'lamp.gltf'), '-o', glb)
        with open(glb, 'rb') as f:
            check('glTF image through a symlink leading out is not embedded',
                  rc == 0 and b'SECRET-OUTSIDE' not in f.read() and 'leads outside' in err, (rc, err))
    shutil.move(os.path.join(gl, 'lamp.bin'), os.path.join(outside, 'lamp.bin'))
    os.symlink(os.path.join(outside, 'lamp.bin'), os.path.join(gl, 'lamp.bin'))
    rc, out, err = run('info', os.path.join(gl, 'lamp.gltf'))
    check('glTF buffer through a symlink leading out is refused', "URI 'lamp.bin' leads outside" in err, (rc, err))
finally:
    shutil.rmtree(tmp, ignore_errors=True)

finish()
