#!/usr/bin/env python3
"""End-to-end checks of character files in the asekit CLI (docs/character.md).

usage: test_character_cli.py ASEKIT_BINARY SOURCE_DIR CORPUS_DIR
"""
import json
import os
import random
import re
import shutil
import sys
import tempfile

from cliutil import check, finish, have, runner

BIN, SRC, CORPUS = sys.argv[1], sys.argv[2], sys.argv[3]
SAMPLES = os.path.join(SRC, 'samples')
LAMP = os.path.join(SAMPLES, 'desk_lamp.character.json')
TINY_DIR = os.path.join(CORPUS, 'directx-sdk', 'Media', 'Tiny')
ANIM_DIR = os.path.join(CORPUS, 'directx-sdk', 'Direct3D', 'MultiAnimation')
PISTOL_DIR = os.path.join(CORPUS, 'blitz3d', 'zenith', 'scare', 'models', 'pistol')
run = runner(BIN)


def where(text, needle):
    """line:column of the first occurrence of needle (1-based), counted here."""
    at = text.index(needle)
    line = text.count('\n', 0, at) + 1
    col = at - (text.rfind('\n', 0, at) + 1) + 1
    return '%d:%d' % (line, col)


# The bundled sample.
rc, out, err = run('character', 'check', LAMP)
check('check accepts the sample', rc == 0 and '0 errors' in out, out + err)
rc, out, err = run('info', LAMP, '--json')
info = json.loads(out) if rc == 0 else {}
clips = {c['name']: c for c in info.get('clips', [])}
check('info lists character clips on their own timelines',
      set(clips) == {'raise', 'spin'} and clips['raise']['start_s'] == 0 and abs(clips['raise']['end_s'] - 1.0) < 1e-9
      and abs(clips['spin']['source_start_s'] - 1.0) < 1e-9 and clips['spin']['loop'] is False, info.get('clips'))
check('info lists events', [e['name'] for e in clips.get('raise', {}).get('events', [])] == ['click'] and
      abs(clips['raise']['events'][0]['time_s'] - 0.5) < 1e-9, clips.get('raise'))
check('info lists masks, transitions, attachments, hit volumes',
      info.get('masks', [{}])[0].get('nodes') == ['Forearm', 'Shade'] and len(info.get('transitions', [])) == 1 and
      info['attachments'][0]['bone'] == 'Shade' and [h['shape'] for h in info['hit_volumes']] == ['sphere', 'box'],
      {k: info.get(k) for k in ('masks', 'transitions', 'attachments', 'hit_volumes')})

# sample: a character clip at clip time t is the model's timeline at start + t.
rc1, a, _ = run('sample', LAMP, '--clip', 'spin', '--time', '0.4', '--json')
rc2, b, _ = run('sample', os.path.join(SAMPLES, 'desk_lamp.ase'), '--time', '1.4', '--json')
check('sample --clip on a character maps onto its source range',
      rc1 == 0 and rc2 == 0 and [n['world'] for n in json.loads(a)['nodes']] == [n['world'] for n in json.loads(b)['nodes']])

rc1, a, _ = run('mesh', LAMP, '--clip', 'spin', '--time', '0.4', '--json')
rc2, b, _ = run('mesh', os.path.join(SAMPLES, 'desk_lamp.ase'), '--time', '1.4', '--json')
check('mesh --clip on a character maps onto its source range',
      rc1 == 0 and rc2 == 0 and json.loads(a)['meshes'] == json.loads(b)['meshes'] and json.loads(a)['meshes'])

# convert: one glTF animation per character clip, named as the clip, with its
# flags and events (the library test compares poses and runs the validator).
conv_dir = tempfile.mkdtemp(prefix='asekit_char_convert_')
try:
    glb = os.path.join(conv_dir, 'lamp.glb')
    rc, _, err = run('convert', LAMP, '-o', glb)
    doc = {}
    if rc == 0:
        with open(glb, 'rb') as f:
            data = f.read()
        n = int.from_bytes(data[12:16], 'little')
        doc = json.loads(data[20:20 + n])
    anims = doc.get('animations', [])
    check('convert writes one animation per character clip, named and with extras',
          rc == 0 and [a['name'] for a in anims] == ['raise', 'spin']
          and [a['extras']['loop'] for a in anims] == [True, False]
          and [a['extras']['speed'] for a in anims] == [1, 0.5]
          and [e['name'] for e in anims[0]['extras']['events']] == ['click']
          and abs(anims[0]['extras']['events'][0]['time_s'] - 0.5) < 1e-9, err)
    rc, _, err = run('convert', LAMP, '-o', os.path.join(conv_dir, 'lamp.obj'))
    check('convert refuses OBJ output for a character', rc == 1 and 'glTF' in err, err)
finally:
    shutil.rmtree(conv_dir, ignore_errors=True)

tmp = tempfile.mkdtemp(prefix='asekit_char_cli_')
try:
    # Events against a brute-force reference: every occurrence on the unrolled
    # playback timeline, whatever the step (steps longer than a loop too).
    doc = {'asekit_character': 1, 'model': 'desk_lamp.ase',
           'clips': [{'name': 'c', 'start_frame': 10, 'end_frame': 40, 'speed': 1.5,
                      'events': [{'frame': 10, 'name': 'first'}, {'frame': 23.5, 'name': 'mid'},
                                 {'frame': 40, 'name': 'last'}]}]}
    ev_file = os.path.join(tmp, 'ev.character.json')
    with open(ev_file, 'w') as f:
        json.dump(doc, f)
    dur, speed = 30 / 30.0, 1.5
    times = [('first', 0.0), ('mid', 13.5 / 30.0), ('last', 1.0)]

    def reference(t_to):
        # Playing from 0, playback p reaches clip time (p * speed) mod dur; pass k of
        # an event at te is at playback (te + k * dur) / speed, and fires when
        # 0 <= p <= t_to (p == 0 only as the playback start). Reaching the end is a
        # wrap, so "last" (te = dur) and the next pass's "first" both fire there.
        out = []
        for name, te in times:
            k = 0
            while (te + k * dur) / speed <= t_to + 1e-9:
                out.append((round((te + k * dur) / speed, 6), name))
                k += 1
        return sorted(out)

    rng = random.Random(13)
    ok = True
    detail = ''
    for trial in range(40):
        step = rng.choice([rng.uniform(0.01, 0.2), rng.uniform(0.2, 3.0), 1.0 / 30.0])
        t_to = rng.uniform(0.5, 6.0)
        rc, out, err = run('events', ev_file, '--texture-dir', SAMPLES, '--clip', 'c', '--from', '0', '--to',
                           repr(t_to), '--step', repr(step), '--json')
        got = sorted((round(e['time_s'], 6), e['name']) for e in json.loads(out)) if rc == 0 else None
        want = reference(t_to)
        if got != want:
            ok = False
            detail = 'step %r to %r: got %r want %r %s' % (step, t_to, got, want, err)
            break
    check('events match a brute-force reference over random steps', ok, detail)
    rc, out, _ = run('events', ev_file, '--texture-dir', SAMPLES, '--clip', 'c', '--from', '2', '--to', '1', '--json')
    check('events: playing backwards fires nothing', rc == 0 and json.loads(out) == [], out)
    rc, out, _ = run('events', ev_file, '--texture-dir', SAMPLES, '--clip', 'nope', '--from', '0', '--to', '1')
    check('events: unknown clip is a usage error', rc == 2)

    # Read-back (issue 13): `events` on the character's GLB prints what it
    # prints on the character file, text and JSON, for a looping clip at speed
    # 1.5 (events at both ends) and a Tiny clip with a bone and data.
    glb = os.path.join(tmp, 'ev.glb')
    rc, _, err = run('convert', ev_file, '--texture-dir', SAMPLES, '-o', glb)
    check('convert of the events character', rc == 0, err)
    same = rc == 0
    detail = ''
    for args in (['--from', '0', '--to', '3.7', '--step', '0.1'], ['--from', '0.2', '--to', '5', '--step', '2.5'],
                 ['--from', '0', '--to', '2', '--json']):
        a = run('events', ev_file, '--texture-dir', SAMPLES, '--clip', 'c', *args)
        b = run('events', glb, '--clip', 'c', *args)
        if a[0] != 0 or a[:2] != b[:2] or not a[1].strip():
            same = False
            detail = '%r: character %r, GLB %r' % (args, a, b)
    check('events on the GLB equal events on the character', same, detail)
    if have([os.path.join(TINY_DIR, 'tiny.x'), os.path.join(ANIM_DIR, 'tiny_4anim.x')]):
        tiny = os.path.join(tmp, 'tiny.character.json')
        with open(tiny, 'w') as f:
            json.dump({'asekit_character': 1, 'model': 'tiny.x',
                       'animation_sources': [{'file': 'tiny_4anim.x', 'prefix': '4anim/'}],
                       'clips': [{'name': 'walk', 'source': '4anim/Walk', 'start_frame': 5, 'end_frame': 25,
                                  'events': [{'frame': 7, 'name': 'footstep', 'bone': 'Bip01_L_Foot',
                                              'data': {'side': 'left', 'volume': 0.5}},
                                             {'frame': 25, 'name': 'end'}]}]}, f)
        dirs = ['--texture-dir', TINY_DIR, '--texture-dir', ANIM_DIR]
        tiny_glb = os.path.join(tmp, 'tiny.glb')
        rc, _, err = run('convert', tiny, *dirs, '-o', tiny_glb)
        check('convert of the Tiny character', rc == 0, err)
        for args in (['--from', '0', '--to', '4'], ['--from', '0', '--to', '4', '--json']):
            a = run('events', tiny, *dirs, '--clip', 'walk', *args)
            b = run('events', tiny_glb, '--clip', 'walk', *args)
            check('events with bone and data on the GLB equal the character\'s (%s)' % ' '.join(args),
                  rc == 0 and a[0] == 0 and a[:2] == b[:2] and 'Bip01_L_Foot' in a[1] and 'left' in a[1],
                  '%r / %r' % (a, b))

    # Bad input table: the diagnostic, its position into the JSON and the exit code.
    with open(os.path.join(tmp, 'notes.txt'), 'w') as f:
        f.write('not a model\n')
    os.symlink(os.path.join(SAMPLES, 'desk_lamp.ase'), os.path.join(tmp, 'link.ase'))
    shutil.copy(os.path.join(SAMPLES, 'desk_lamp.ase'), os.path.join(tmp, 'lamp.ase'))
    bad = [
        ('syntax', '{"asekit_character": 1, "model": "lamp.ase",\n  "clips": [}', 'character.json', '}', 1),
        ('type', '{"asekit_character": 1, "model": "lamp.ase", "clips": [{"name": 3}]}', 'must be a string', '3}', 1),
        ('unknown source', '{"asekit_character": 1, "model": "lamp.ase", "clips": [{"name": "a", "source": "Run"}]}',
         'no source clip named', '"Run"', 1),
        ('unknown bone', '{"asekit_character": 1, "model": "lamp.ase", "root_bone": "Tail"}', 'no node named', '"Tail"', 1),
        ('range', '{"asekit_character": 1, "model": "lamp.ase", "clips": [{"name": "a", "end_frame": 61}]}',
         'outside the source clip', '61', 1),
        ('duplicate', '{"asekit_character": 1, "model": "lamp.ase", "clips": [{"name": "a"}, {"name": "a"}]}',
         'duplicate clip name', '"a"}]', 1),
        ('outside the folder', '{"asekit_character": 1, "model": "../lamp.ase"}', 'outside', '"../lamp.ase"', 1),
        ('symlink out', '{"asekit_character": 1, "model": "link.ase"}', 'outside', '"link.ase"', 1),
        ('source fails', '{"asekit_character": 1, "model": "lamp.ase", "animation_sources": [{"file": "notes.txt"}]}',
         'could not be loaded', '"notes.txt"', 1),
    ]
    for name, text, msg, at, code in bad:
        path = os.path.join(tmp, 'bad.character.json')
        with open(path, 'w') as f:
            f.write(text)
        rc, out, err = run('character', 'check', path)
        pos = '%s:%s: error: ' % (path, where(text, at))
        line = [l for l in err.splitlines() if l.startswith(pos)]
        check('bad input: ' + name, rc == code and line and msg in line[0], (rc, err))
    rc, out, err = run('character', 'check', os.path.join(tmp, 'lamp.ase'))
    check('check on a model (not a character) exits 1', rc == 1, err)

    # init on every corpus model with clips gives a file check accepts. The
    # corpus holds 50 model files, 33 of them with clips; only its two empty
    # files (assimp/models/invalid/empty.ase, empty.x) may be refused by info,
    # so a model that stops loading, or loses its clips, fails here.
    models = []
    for root, _, files in os.walk(CORPUS):
        for fn in sorted(files):
            if fn.lower().endswith(('.ase', '.x', '.gltf', '.glb')):
                models.append(os.path.join(root, fn))
    tried = 0
    bad_init, bad_info = [], []
    for i, m in enumerate(sorted(models)):
        rc, out, err = run('info', m, '--json')
        if rc != 0 and os.path.getsize(m) > 0:
            bad_info.append((m, rc, err[-300:]))
        if rc != 0 or not json.loads(out)['clips']:
            continue
        tried += 1
        cf = os.path.join(tmp, 'init%d.character.json' % i)
        rc1, _, e1 = run('character', 'init', m, '-o', cf)
        rc2, o2, e2 = run('character', 'check', cf, '--texture-dir', os.path.dirname(m))
        if rc1 != 0 or rc2 != 0:
            bad_init.append((m, rc1, rc2, e1[-300:], e2[-300:]))
    check('info reads each of the %d corpus models but the empty ones' % len(models), len(models) >= 50 and not bad_info,
          bad_info)
    check('character init on %d corpus models with clips: check accepts each' % tried, tried >= 33 and not bad_init,
          bad_init)

    # tiny.x with tiny_4anim.x's clips and the pistol in its right hand.
    tiny = {'asekit_character': 1, 'model': 'tiny.x',
            'animation_sources': [{'file': 'tiny_4anim.x', 'prefix': '4anim/'}],
            'clips': [{'name': 'walk', 'source': '4anim/Walk'}, {'name': 'jog', 'source': '4anim/Jog'}],
            'attachments': [{'name': 'pistol', 'model': 'pistol.x', 'bone': 'Bip01_R_Hand', 'scale': 40}],
            'hit_volumes': [{'name': 'head', 'bone': 'Bip01_Head', 'shape': 'sphere', 'radius': 40}]}
    tiny_file = os.path.join(tmp, 'tiny.character.json')
    with open(tiny_file, 'w') as f:
        json.dump(tiny, f)
    dirs = ['--texture-dir', TINY_DIR, '--texture-dir', ANIM_DIR, '--texture-dir', PISTOL_DIR]
    rc, out, err = run('character', 'check', tiny_file, *dirs)
    check('tiny with clips from tiny_4anim.x checks clean (warnings only)', rc == 0, err)
    no_pistol = dict(tiny, attachments=[])
    np_file = os.path.join(tmp, 'tiny_np.character.json')
    with open(np_file, 'w') as f:
        json.dump(no_pistol, f)
    imgs = {}
    for name, path, extra in (('with', tiny_file, []), ('without', np_file, []), ('volumes', tiny_file, ['--hit-volumes'])):
        png = os.path.join(tmp, name + '.png')
        rc, _, err = run('render', path, *dirs, '--clip', 'jog', '--time', '0.4', '--size', '160x120', '--no-grid',
                         '-o', png, *extra)
        imgs[name] = open(png, 'rb').read() if rc == 0 and os.path.exists(png) else None
    check('render draws the attachment (the image changes with it)',
          imgs['with'] is not None and imgs['without'] is not None and imgs['with'] != imgs['without'])
    check('render --hit-volumes draws them', imgs['volumes'] is not None and imgs['volumes'] != imgs['with'])
finally:
    shutil.rmtree(tmp, ignore_errors=True)

finish()
