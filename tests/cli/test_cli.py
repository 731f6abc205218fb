#!/usr/bin/env python3
"""End-to-end checks of the asekit CLI against ../shared/docs/cli.md.

usage: test_cli.py ASEKIT_BINARY SOURCE_DIR CORPUS_DIR
Runs each check, prints one line per check, exits non-zero if any failed.
"""
import json
import os
import re
import sys

from cliutil import check, finish, have, runner

BIN, SRC, CORPUS = sys.argv[1], sys.argv[2], sys.argv[3]
SAMPLE = os.path.join(SRC, 'samples', 'desk_lamp.ase')
PYRAMID = os.path.join(CORPUS, '..', 'fixtures', 'lecture_pyramid.ase')
run = runner(BIN, timeout=120)


# --version / --help / usage errors
rc, out, _ = run('--version')
check('--version prints a version', rc == 0 and re.match(r'asekit \d+\.\d+\.\d+', out) is not None, out)
rc, out, _ = run('--help')
check('--help lists the commands', rc == 0 and all(c in out for c in ('info', 'mesh', 'sample')), out)
for cmd in ('info', 'mesh', 'sample'):
    rc, out, _ = run(cmd, '--help')
    check(cmd + ' --help', rc == 0 and 'FILE' in out, out)
rc, _, _ = run('info')
check('missing FILE is a usage error (2)', rc == 2)
rc, _, _ = run('frobnicate')
check('unknown command is a usage error (2)', rc == 2)
rc, _, _ = run('mesh', SAMPLE, '--axes', 'opengl')
check('bad --axes is a usage error (2)', rc == 2)

# info on the bundled sample
rc, out, err = run('info', SAMPLE, '--json')
check('info --json on the sample exits 0', rc == 0, err)
info = json.loads(out)
check('info: format and time', info['format'] == 'ase' and info['time'] == {
    'first_frame': 0, 'last_frame': 60, 'frames_per_second': 30, 'ticks_per_frame': 160}, str(info.get('time')))
names = [n['name'] for n in info['nodes']]
check('info: nodes in file order', names == ['Base', 'Arm', 'Forearm', 'Shade', 'BaseMirror', 'LampTarget'], str(names))
by = {n['name']: n for n in info['nodes']}
check('info: parents by name', by['Arm']['parent'] == 'Base' and by['Base']['parent'] is None and
      by['Shade']['parent'] == 'Forearm', str(by))
check('info: kinds', by['Base']['kind'] == 'mesh' and by['LampTarget']['kind'] == 'helper')
check('info: source counts', by['Base']['source_vertices'] == 8 and by['Base']['source_faces'] == 12 and
      by['Shade']['source_vertices'] == 5 and by['Shade']['source_faces'] == 4, str(by['Base']))
check('info: animated flags', by['Arm']['animated'] and by['Shade']['animated'] and not by['Base']['animated'])
check('info: mirrored node', by['BaseMirror'].get('mirrored') is True)
mats = info['materials']
check('info: two materials, first multi/sub with 2 children',
      len(mats) == 2 and len(mats[0]['submaterials']) == 2 and mats[1]['submaterials'] == [], str(mats))
tex = mats[1]['maps'][0]
check('info: texture resolved from a Windows path', tex['kind'] == 'diffuse' and tex['resolved'] is not None and
      tex['resolved'].endswith('lamp_panel.png'), str(tex))
meshes = {m['node']: m for m in info['meshes']}
check('info: box split into 24 render vertices', meshes['Base']['vertices'] == 24 and meshes['Base']['triangles'] == 12,
      str(meshes.get('Base')))
check('info: one clip over the scene', len(info['clips']) == 1 and abs(info['clips'][0]['end_s'] - 2.0) < 1e-6,
      str(info['clips']))
check('info: no diagnostics on the sample', info['diagnostics'] == [], str(info['diagnostics']))

rc, out, _ = run('info', SAMPLE)
check('info text has the tree', rc == 0 and 'Forearm' in out and 'materials' in out, out)

# Diagnostics format and exit codes on the lecture's malformed pyramid
rc, out, err = run('info', PYRAMID)
check('pyramid loads despite errors (exit 0)', rc == 0, err)
lines = [l for l in err.splitlines() if ': error: ' in l]
check('pyramid: errors at lines 19 and 20 with columns',
      any(re.search(r'lecture_pyramid\.ase:19:\d+: error: ', l) for l in lines) and
      any(re.search(r'lecture_pyramid\.ase:20:\d+: error: ', l) for l in lines), err)
check('pyramid: the face count mismatch is reported',
      any(re.search(r'lecture_pyramid\.ase:\d+:\d+: error: .*\b6 entries\b.*\bdeclares 7\b', l) for l in lines), err)
rc, _, _ = run('info', PYRAMID, '--strict')
check('--strict turns errors into exit 1', rc == 1)
rc, out, _ = run('info', PYRAMID, '--json')
pj = json.loads(out)
check('pyramid: 4 faces kept', pj['meshes'][0]['triangles'] == 4, str(pj['meshes']))
check('pyramid: diagnostics in JSON carry line/column',
      any(d['line'] == 19 and d['column'] > 0 and d['severity'] == 'error' for d in pj['diagnostics']))

rc, _, err = run('info', os.path.join(SRC, 'does-not-exist.ase'))
check('missing file exits 1 with a message', rc == 1 and 'error' in err, err)
rc, _, err = run('info', os.path.join(CORPUS, 'assimp', 'models', 'invalid', 'empty.ase'))
check('empty file exits 1 with a message', rc == 1 and 'error' in err, err)
rc, _, err = run('info', os.path.join(SRC, 'README.md'))
check('non-ASE content is refused (exit 1)', rc == 1 and 'error' in err, err)

# mesh
rc, out, err = run('mesh', PYRAMID, '--json')
m = json.loads(out)['meshes'][0]
check('mesh --json has buffers', rc == 0 and len(m['indices']) == 12 and len(m['positions']) > 0, err)
rc, out, _ = run('mesh', PYRAMID, '--json', '--axes', 'd3d')
d = json.loads(out)['meshes'][0]
# The pyramid has no NODE_TM, so local = world = the file; d3d is (x, z, y).
first = d['positions'][d['indices'][0]]
check('mesh --axes d3d swaps y and z (lecture)', any(abs(first[0] - x) < 1e-4 and abs(first[1] - z) < 1e-4 and
      abs(first[2] - y) < 1e-4 for x, y, z in [(19.6581, -24.7863, 66.1019), (-28.2051, -68.6610, 0.0050),
      (67.5214, -68.6610, 0.0050), (67.5214, 19.0883, 0.0050), (-28.2051, 19.0883, 0.0050)]), str(first))
rc, out, _ = run('mesh', SAMPLE, '--node', 'Shade', '--json')
mj = json.loads(out)
check('mesh --node picks one mesh', rc == 0 and [x['node'] for x in mj['meshes']] == ['Shade'])
rc, _, _ = run('mesh', SAMPLE, '--node', 'NoSuchNode')
check('mesh --node unknown is a usage error', rc == 2)

# sample (animation)
rc, out, err = run('sample', SAMPLE, '--frame', '0', '--json')
check('sample --frame 0 exits 0', rc == 0, err)
if rc == 0:
    sj = json.loads(out)
    check('sample: one entry per node, file order', [n['name'] for n in sj['nodes']] == names)
    check('sample: time fields', sj['frame'] == 0 and sj['tick'] == 0 and sj['time_s'] == 0 and sj['axes'] == 'max')
    rc2, out2, _ = run('sample', SAMPLE, '--time', '0.5', '--json')
    rc3, out3, _ = run('sample', SAMPLE, '--frame', '15', '--json')
    rc4, out4, _ = run('sample', SAMPLE, '--tick', '2400', '--json')
    w2 = json.loads(out2)['nodes'][3]['world']
    w3 = json.loads(out3)['nodes'][3]['world']
    w4 = json.loads(out4)['nodes'][3]['world']
    same = all(abs(a - b) < 1e-4 and abs(a - c) < 1e-4 for ra, rb, rc_ in zip(w2, w3, w4) for a, b, c in zip(ra, rb, rc_))
    check('sample: --time 0.5 == --frame 15 == --tick 2400', same)
    w0 = sj['nodes'][3]['world']
    check('sample: the shade moves', any(abs(a - b) > 1e-3 for ra, rb in zip(w0, w3) for a, b in zip(ra, rb)))
rc, _, _ = run('sample', SAMPLE)
check('sample without a time is a usage error', rc == 2)

# sample --blend / --layer / --transition (docs/cli.md "Blending") on tiny_4anim.x
TINY4 = os.path.join(CORPUS, 'directx-sdk', 'Direct3D', 'MultiAnimation', 'tiny_4anim.x')


def pose(*args):
    rc, out, err = run('sample', TINY4, '--json', *args)
    if rc != 0:
        return None, rc, err
    return {n['name']: n for n in json.loads(out)['nodes']}, rc, err


def max_diff(a, b, key='world', names=None):
    return max(abs(x - y) for name in (names or a) for ra, rb in zip(a[name][key], b[name][key]) for x, y in zip(ra, rb))


walk, rc, err = pose('--clip', 'Walk', '--time', '0.3')
check('sample tiny_4anim --clip Walk exits 0', walk is not None, err)
if walk:
    for label, args in (('Walk=1,Jog=0', ('--blend', 'Walk=1,Jog=0')), ('Walk=1,Walk=3', ('--blend', 'Walk=1,Walk=3')),
                        ('Walk=0.5,Walk=0.5', ('--blend', 'Walk=0.5,Walk=0.5'))):
        got, rc, err = pose('--clip', 'Walk', '--time', '0.3', *args)
        check('sample --blend %s equals Walk' % label, got is not None and max_diff(got, walk) < 1e-2, err)
    jog, _, _ = pose('--clip', 'Jog', '--time', '0.3')
    half, rc, err = pose('--clip', 'Walk', '--time', '0.3', '--blend', 'Walk=0.5,Jog=0.5')
    check('sample --blend Walk=0.5,Jog=0.5 is neither', half is not None and max_diff(half, walk) > 1 and
          max_diff(half, jog) > 1, err)
    wave, rc, err = pose('--clip', 'Walk', '--time', '0.3', '--layer', 'Bip01_Spine1=Wave')
    info = json.loads(run('info', TINY4, '--json')[1])
    parent = {n['name']: n['parent'] for n in info['nodes']}

    def under(name, root):
        while name is not None:
            if name == root:
                return True
            name = parent[name]
        return False
    outside = [n for n in walk if not under(n, 'Bip01_Spine1')]
    inside = [n for n in walk if under(n, 'Bip01_Spine1')]
    check('sample --layer: nodes outside the mask keep the base',
          wave is not None and max_diff(wave, walk, 'local', outside) < 1e-3, err)
    check('sample --layer: nodes inside the mask move', wave is not None and max_diff(wave, walk, 'world', inside) > 1)
    start, rc, err = pose('--clip', 'Walk', '--time', '0.2', '--transition', 'Walk:Jog@0.2')
    walk02, _, _ = pose('--clip', 'Walk', '--time', '0.2')
    check('sample --transition at its start equals the source',
          start is not None and walk02 is not None and max_diff(start, walk02) < 1e-2, err)
    end, rc, err = pose('--time', '0.55', '--transition', 'Walk:Jog@0.2')
    jog035, _, _ = pose('--clip', 'Jog', '--time', '0.35')
    check('sample --transition after its 0.25 s equals the target',
          end is not None and jog035 is not None and max_diff(end, jog035) < 1e-2, err)
    mid, rc, err = pose('--time', '0.3', '--transition', 'Walk:Jog@0.2', '--transition-duration', '1')
    check('sample --transition midway is neither', mid is not None and max_diff(mid, walk) > 1e-2, err)
    for bad in (('--blend', 'Nope=1'), ('--blend', 'Walk=x'), ('--blend', 'Walk=0'), ('--layer', 'NoSuchNode=Wave'),
                ('--layer', 'Bip01_Spine1=Wave@-1'), ('--transition', 'Walk-Jog'), ('--transition', 'Walk:Nope@0')):
        rc, _, err = run('sample', TINY4, '--time', '0', *bad)
        check('sample %s is a usage error (2)' % ' '.join(bad), rc == 2 and 'error' in err, err)
    rc, out, err = run('mesh', TINY4, '--blend', 'Walk=1,Jog=1', '--json')
    check('mesh --blend exits 0 with world-space buffers', rc == 0 and json.loads(out)['space'] == 'world', err)

    # A character file's masks and transition durations, by name.
    import shutil
    import tempfile
    cdir = tempfile.mkdtemp()
    try:
        shutil.copy(TINY4, os.path.join(cdir, 'tiny_4anim.x'))
        char = os.path.join(cdir, 't.character.json')
        with open(char, 'w') as f:
            json.dump({'asekit_character': 1, 'name': 'T', 'model': 'tiny_4anim.x',
                       'clips': [{'name': 'walk', 'source': 'Walk', 'start_frame': 0, 'end_frame': 30},
                                 {'name': 'jog', 'source': 'Jog', 'start_frame': 0, 'end_frame': 90},
                                 {'name': 'wave', 'source': 'Wave', 'start_frame': 0, 'end_frame': 90}],
                       'masks': [{'name': 'upper', 'include': ['Bip01_Spine1'], 'exclude': []}],
                       'transitions': [{'from': 'walk', 'to': 'jog', 'duration_s': 0.5}]}, f)

        def char_pose(*args):
            rc, out, err = run('sample', char, '--json', *args)
            return ({n['name']: n for n in json.loads(out)['nodes']} if rc == 0 else None), err
        got, err = char_pose('--clip', 'walk', '--time', '0.3', '--layer', 'upper=wave')
        check('sample CHARACTER --layer MASK=CLIP uses the mask by name',
              got is not None and wave is not None and max_diff(got, wave) < 1e-2, err)
        jog025, _, _ = pose('--clip', 'Jog', '--time', '0.25')
        mid, err = char_pose('--clip', 'walk', '--time', '0.45', '--transition', 'walk:jog@0.2')
        check('sample CHARACTER --transition takes its 0.5 s duration',
              mid is not None and jog025 is not None and max_diff(mid, jog025) > 1, err)
        done, err = char_pose('--clip', 'walk', '--time', '0.45', '--transition', 'walk:jog@0.2',
                              '--transition-duration', '0.25')
        check('sample CHARACTER --transition-duration overrides it',
              done is not None and jog025 is not None and max_diff(done, jog025) < 1e-2, err)
        rc, _, err = run('sample', char, '--time', '0', '--layer', 'nosuchmask=wave')
        check('sample CHARACTER --layer with an unknown mask is a usage error (2)', rc == 2, err)
    finally:
        shutil.rmtree(cdir, ignore_errors=True)

# convert (glTF / OBJ), and reading glTF back
import hashlib
import shutil
import tempfile


def digest(path):
    with open(path, 'rb') as f:
        return hashlib.sha256(f.read()).hexdigest()


def leftovers(folder):
    return [f for _, _, fs in os.walk(folder) for f in fs if '.tmp' in f]


tmp = tempfile.mkdtemp(prefix='asekit_cli_')
try:
    glb = os.path.join(tmp, 'lamp.glb')
    rc, _, err = run('convert', SAMPLE, '-o', glb)
    check('convert -o .glb exits 0', rc == 0, err)
    with open(glb, 'rb') as f:
        check('convert writes a GLB', f.read(4) == b'glTF')
    rc, out, err = run('info', glb, '--json')
    gj = json.loads(out) if rc == 0 else {}
    check('info reads the .glb back as gltf', rc == 0 and gj.get('format') == 'gltf', err)
    check('the .glb has the sample\'s nodes in order', [n['name'] for n in gj.get('nodes', [])] == names)
    rc, _, err = run('render', glb, '-o', os.path.join(tmp, 'from_glb.png'), '--frame', '20', '--size', '64x48')
    check('render reads a .glb', rc == 0 and os.path.getsize(os.path.join(tmp, 'from_glb.png')) > 0, err)

    gltf = os.path.join(tmp, 'lamp.gltf')
    rc, _, err = run('convert', SAMPLE, '-o', gltf)
    side = sorted(os.listdir(tmp))
    check('convert -o .gltf writes the .bin and the texture next to it',
          rc == 0 and 'lamp.bin' in side and any(f.startswith('lamp_0.') for f in side), str(side) + err)
    before = {f: digest(os.path.join(tmp, f)) for f in ('lamp.gltf', 'lamp.bin')}
    rc, _, err = run('convert', gltf, '-o', gltf)
    check('convert refuses to overwrite its input', rc == 1 and digest(gltf) == before['lamp.gltf'], err)
    # a.gltf reads lamp.bin; writing lamp.gltf would replace lamp.bin, the input's buffer.
    shutil.copy(gltf, os.path.join(tmp, 'a.gltf'))
    os.remove(gltf)
    rc, _, err = run('convert', os.path.join(tmp, 'a.gltf'), '-o', gltf)
    check('convert refuses to overwrite a buffer its input reads',
          rc == 1 and digest(os.path.join(tmp, 'lamp.bin')) == before['lamp.bin'] and not os.path.exists(gltf), err)
    rc, _, err = run('convert', os.path.join(tmp, 'a.gltf'), '-o', os.path.join(tmp, 'again.glb'))
    check('a .gltf with external buffers converts to .glb', rc == 0, err)
    obj = os.path.join(tmp, 'lamp.obj')
    rc, _, err = run('convert', glb, '-o', obj, '--frame', '10')
    check('convert .glb -o .obj --frame', rc == 0 and os.path.exists(os.path.join(tmp, 'lamp.mtl')), err)
    # The glTF exporter's diagnostics are printed with their gltf.* codes (docs/cli.md "Messages"):
    # a texture file that is no image is left out with a warning, and the rest is written.
    junk = os.path.join(tmp, 'junk')
    os.makedirs(junk)
    shutil.copy(SAMPLE, os.path.join(junk, 'lamp.ase'))
    with open(os.path.join(junk, 'lamp_panel.png'), 'w') as f:
        f.write('not an image')
    rc, _, err = run('convert', os.path.join(junk, 'lamp.ase'), '-o', os.path.join(junk, 'lamp.glb'))
    lines = [l for l in err.splitlines() if l.startswith(os.path.join(junk, 'lamp.ase') + ': warning: ')]
    check('convert prints an export warning as PATH: warning: MESSAGE [gltf.code]',
          rc == 0 and len(lines) == 1 and 'not exported' in lines[0] and lines[0].endswith(' [gltf.texture-decode]')
          and os.path.exists(os.path.join(junk, 'lamp.glb')), err)

    # A folder: two good models (one in a subfolder), one that fails; structure kept.
    src = os.path.join(tmp, 'in')
    os.makedirs(os.path.join(src, 'sub'))
    shutil.copy(SAMPLE, os.path.join(src, 'lamp.ase'))
    shutil.copy(glb, os.path.join(src, 'sub', 'lamp2.glb'))
    with open(os.path.join(src, 'broken.x'), 'w') as f:
        f.write('not a model at all')
    dst = os.path.join(tmp, 'out')
    rc, _, err = run('convert', src, '-o', dst)
    check('convert FOLDER: exit 1 when one input fails', rc == 1, err)
    check('convert FOLDER: summary line', 'asekit convert: 2 converted' in err and '1 failed' in err, err)
    check('convert FOLDER: outputs keep the structure',
          os.path.exists(os.path.join(dst, 'lamp.glb')) and os.path.exists(os.path.join(dst, 'sub', 'lamp2.glb')),
          str(list(os.walk(dst))))
    check('convert leaves no temporary files', not leftovers(tmp), str(leftovers(tmp)))
    check('convert FOLDER leaves its inputs alone', digest(os.path.join(src, 'lamp.ase')) == digest(SAMPLE))
finally:
    shutil.rmtree(tmp, ignore_errors=True)

# X time (docs/x-notes.md): a frame-keyed file is noted by info; --ticks-per-second overrides.
MAK = os.path.join(CORPUS, 'blitz3d', 'mak', 'anim', 'makbot', 'mak_running.x')
if have([MAK]):
    rc, out, err = run('info', MAK)
    check('info notes a frame-keyed X file', rc == 0 and 'keys taken as frames at 30 per second' in err, err)
    check('a frame-keyed X file plays its 24 frames', 'frames 0..23 at 30 fps' in out, out)
    rc, out, err = run('info', '--ticks-per-second', '4800', MAK)
    check('--ticks-per-second overrides the rule', rc == 0 and '0.005s' in out and 'frames at 30' not in err, out + err)
    rc, out, err = run('info', '--ticks-per-second', '0', MAK)
    check('--ticks-per-second 0 is a usage error', rc == 2, err)

finish()
