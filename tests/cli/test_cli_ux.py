#!/usr/bin/env python3
"""What testing asekit as a new user found (issue 15), and folder convert of characters.

Help texts, uniform error prefixes, `sample --node`, unknown clip names listing the
clips, folder `convert` (progress only on a terminal, repeated diagnostics collapsed,
failures named, characters converted and validator-clean) and contact sheets
(per-cell size, labels, framing).

usage: test_cli_ux.py ASEKIT_BINARY SOURCE_DIR CORPUS_DIR NODE_MODULES
"""
import json
import os
import pty
import re
import select
import shutil
import subprocess
import sys
import tempfile

from cliutil import check, finish, have, runner

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import pngutil  # noqa: E402

BIN, SRC, CORPUS, NODE_MODULES = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
SAMPLES = os.path.join(SRC, 'samples')
LAMP = os.path.join(SAMPLES, 'desk_lamp.ase')
LAMP_CHAR = os.path.join(SAMPLES, 'desk_lamp.character.json')
CUBE_X = os.path.join(CORPUS, 'assimp', 'models', 'X', 'test_cube_text.x')
TINY_4ANIM = os.path.join(CORPUS, 'directx-sdk', 'Direct3D', 'MultiAnimation', 'tiny_4anim.x')
run = runner(BIN)

USAGE_LINE = re.compile(r'^asekit: error: \S')
FILE_LINE = re.compile(r'^.+?(:\d+:\d+|:@\d+)?: (error|warning|note): .+')
CODED = re.compile(r' \[[a-z0-9_]+(\.[a-z0-9_-]+)+\]( \(\d+ more like this\))?$')


def run_pty(*args):
    """Runs with stderr (and stdout) on a pseudo-terminal; returns (rc, output)."""
    pid, fd = pty.fork()
    if pid == 0:
        os.execv(BIN, [BIN, *args])
    out = b''
    while True:
        r, _, _ = select.select([fd], [], [], 60)
        if not r:
            break
        try:
            chunk = os.read(fd, 65536)
        except OSError:
            break
        if not chunk:
            break
        out += chunk
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status), out.decode('utf-8', 'replace')


def contact_sheet(what, model, tmp):
    sheet = os.path.join(tmp, 'sheet.png')
    rc, _, err = run('render', *model, '-o', sheet, '--contact-sheet', '6', '--columns', '3', '--size', '120x90',
                     '--no-grid', '--background', '00ff00', '--samples', '0')
    img = pngutil.read_png(sheet) if rc == 0 else (0, 0, 3, [])
    gap = 4
    check(what + ' contact sheet: --size is the size of each cell', img[:2] == (3 * 120 + 4 * gap, 2 * 90 + 3 * gap), img[:2])
    if img[0]:
        labels, bands, union = [], set(), []
        for i in range(6):
            ox, oy = gap + (i % 3) * (120 + gap), gap + (i // 3) * (90 + gap)
            # The label: light text on a dark band in the cell's top-left corner.
            band = [pngutil.pixel(img, ox + x, oy + y) for y in range(12) for x in range(60)]
            labels.append(sum(1 for p in band if min(p) > 200) >= 10 and sum(1 for p in band if max(p) < 40) >= 50)
            bands.add(tuple(band))
            # The figure: pixels that are not the green background, outside the label band.
            for y in range(90):
                for x in range(120):
                    r, g, b = pngutil.pixel(img, ox + x, oy + y)
                    if not (g > 200 and r < 60 and b < 60) and not (x < 64 and y < 14):
                        union.append((x, y))
        check(what + ' contact sheet: every cell has a label (text on a band)', all(labels), labels)
        check(what + ' contact sheet: the labels differ from cell to cell', len(bands) == 6)
        if union:
            x0, x1 = min(p[0] for p in union), max(p[0] for p in union)
            y0, y1 = min(p[1] for p in union), max(p[1] for p in union)
            fill = max((x1 - x0 + 1) / 120.0, (y1 - y0 + 1) / 90.0)
            off = max(abs((x0 + x1) / 2.0 - 59.5) / 120.0, abs((y0 + y1) / 2.0 - 44.5) / 90.0)
        else:
            fill, off = 0.0, 1.0
        # The framing keeps 8 % of the half-extent free on each side (render/camera.h).
        check(what + ' contact sheet: the figure fills its cells (%.2f of the cell over the frames)' % fill, fill >= 0.75)
        check(what + ' contact sheet: the figure is centred (off by %.3f of the cell)' % off, off < 0.06)


# ---- Help ----
rc, out, _ = run('--help')
check('top-level help names every format', rc == 0 and all(w in out for w in ('ASE', '.X', 'glTF', 'character')), out)
rc, out, _ = run('convert', '--help')
check('convert --help mentions folders', rc == 0 and 'folder' in out.lower() and 'FOLDER' in out, out)
rc, out, _ = run('sample', '--help')
check('sample --help says a time option is required and has --node',
      rc == 0 and re.search(r'one of --frame, --time(,| or) --tick is required', out) and '--node' in out, out)
rc, out, _ = run('render', '--help')
check('render --help says --size is per cell of a contact sheet', rc == 0 and 'EACH cell' in out, out)

# ---- sample --node ----
rc, full, _ = run('sample', LAMP, '--frame', '12', '--json')
rc2, one, err = run('sample', LAMP, '--frame', '12', '--json', '--node', 'Shade')
ok = rc == 0 and rc2 == 0
want = [n for n in json.loads(full)['nodes'] if n['name'] == 'Shade'] if ok else None
check('sample --node prints that node only, as the full output has it',
      ok and json.loads(one)['nodes'] == want and len(want) == 1, err)
rc, out, err = run('sample', LAMP, '--frame', '12', '--node', 'Shde')
check('sample --node unknown: usage error naming close names', rc == 2 and USAGE_LINE.match(err)
      and 'no node named "Shde"' in err and '"Shade"' in err, err)

# ---- Unknown clips list the clips there are ----
rc, _, err = run('sample', LAMP_CHAR, '--clip', 'wave', '--time', '0')
check('--clip unknown on a character lists its clips', rc == 2 and USAGE_LINE.match(err) and
      'no clip named "wave"' in err and '"raise"' in err and '"spin"' in err, err)
if have([TINY_4ANIM]):
    rc, _, err = run('render', TINY_4ANIM, '--clip', 'wave', '-o', os.devnull)
    check('render --clip unknown on an X file lists its AnimationSets', rc == 2 and
          re.search(r'^asekit: error: no clip named "wave"; the clips are: ', err, re.M) and
          all('"%s"' % c in err for c in ('Walk', 'Jog', 'Wave', 'Loiter')), err)
rc, _, err = run('events', LAMP_CHAR, '--clip', 'wave', '--from', '0', '--to', '1')
check('events --clip unknown lists the clips', rc == 2 and '"raise"' in err, err)

# ---- One prefix for command-line errors ----
usage_cases = [
    ('render', LAMP, '-o', os.devnull, '--size', '0x0'),
    ('render', LAMP, '-o', os.devnull, '--background', 'zz'),
    ('render', LAMP, '-o', os.devnull, '--frames', '3:1'),
    ('events', LAMP_CHAR, '--clip', 'raise', '--from', '0', '--to', '1', '--step', '0'),
    ('sample', LAMP),
    ('sample', LAMP, '--frame', 'nan'),
    ('info', LAMP, '--no-such-option'),
    ('mesh', LAMP, '--node', 'Nope'),
    ('frobnicate',),
    ('convert', LAMP, '-o', 'x.unknown'),
    ('sample', LAMP, '--time', '0', '--blend', 'x=1'),
]
bad = []
for args in usage_cases:
    rc, _, err = run(*args)
    lines = err.splitlines()
    if rc != 2 or not lines or not USAGE_LINE.match(lines[0]):
        bad.append((args, rc, err[:300]))
check('every command-line error starts "asekit: error:" and exits 2 (%d cases)' % len(usage_cases), not bad, bad)

# ---- File diagnostics: PATH[:LINE:COL]: severity: message [code] ----
tmp = tempfile.mkdtemp(prefix='asekit_ux_')
try:
    noisy = os.path.join(tmp, 'noisy.x')
    with open(CUBE_X) as f:
        text = f.read()
    with open(noisy, 'w') as f:
        f.write(text + ''.join('Gizmo%d {\n 1;\n}\n' % 0 for _ in range(40)))
    rc, _, err = run('info', noisy)
    lines = [l for l in err.splitlines() if l.strip()]
    check('file diagnostics are PATH:LINE:COL: severity: message [code]',
          rc == 0 and lines and all(FILE_LINE.match(l) and CODED.search(l) for l in lines), lines[:5])

    # ---- Folder convert ----
    src = os.path.join(tmp, 'in')
    os.makedirs(os.path.join(src, 'sub'))
    for name in ('desk_lamp.ase', 'bulb.ase', 'desk_lamp.character.json'):
        shutil.copy(os.path.join(SAMPLES, name), os.path.join(src, name))
    shutil.copytree(os.path.join(SAMPLES, 'textures'), os.path.join(src, 'textures'))
    shutil.copy(noisy, os.path.join(src, 'sub', 'noisy.x'))
    with open(os.path.join(src, 'sub', 'broken.x'), 'w') as f:
        f.write('not a model at all')
    with open(os.path.join(src, 'notes.json'), 'w') as f:
        f.write('{"not": "a character"}')
    dst = os.path.join(tmp, 'out')
    rc, out, err = run('convert', src, '-o', dst)
    check('convert FOLDER: exit 1 when a file failed', rc == 1, err)
    check('convert FOLDER: no progress when stderr is not a terminal', '\r' not in err and '[#' not in err, err)
    summary = [l for l in err.splitlines() if l.startswith('asekit convert: ')]
    m = re.match(r'asekit convert: (\d+) converted, (\d+) failed, (\d+) skipped; (\d+) errors, (\d+) warnings$',
                 summary[-1]) if summary else None
    check('convert FOLDER: summary counts files, errors and warnings',
          m and m.group(1) == '4' and m.group(2) == '1' and int(m.group(4)) >= 1 and int(m.group(5)) >= 40, err)
    failed_block = err.split('\nfailed:\n', 1)[1].splitlines() if '\nfailed:\n' in err else []
    check('convert FOLDER: the summary names the file that failed',
          len(failed_block) == 1 and failed_block[0].startswith('  ' + os.path.join(src, 'sub', 'broken.x') + ': '),
          err)
    gizmo = [l for l in err.splitlines() if "unknown template 'Gizmo0'" in l]
    check('convert FOLDER: 40 identical diagnostics print once with "(39 more like this)"',
          len(gizmo) == 1 and gizmo[0].endswith('(39 more like this)'), gizmo)
    char_glb = os.path.join(dst, 'desk_lamp.character.glb')
    check('convert FOLDER: a character file converts to its own .glb',
          os.path.exists(char_glb) and os.path.exists(os.path.join(dst, 'desk_lamp.glb'))
          and not os.path.exists(os.path.join(dst, 'notes.glb')), sorted(os.listdir(dst)) if os.path.isdir(dst) else dst)
    doc = {}
    if os.path.exists(char_glb):
        with open(char_glb, 'rb') as f:
            data = f.read()
        n = int.from_bytes(data[12:16], 'little')
        doc = json.loads(data[20:20 + n])
    check('convert FOLDER: the character .glb has one animation per character clip',
          [a['name'] for a in doc.get('animations', [])] == ['raise', 'spin'], doc.get('animations'))
    if have([os.path.join(NODE_MODULES, 'gltf-validator')], ['node'],
            'npm install --prefix build/node gltf-validator@2.0.0-dev.3.10'):
        node = shutil.which('node')
        env = dict(os.environ, NODE_PATH=NODE_MODULES)
        p = subprocess.run([node, os.path.join(SRC, 'tests', 'gltf', 'validate.mjs'), char_glb], capture_output=True,
                           text=True, env=env, timeout=300)
        report = json.loads(p.stdout) if p.returncode == 0 else [{}]
        check('convert FOLDER: the character .glb is validator clean',
              report[0].get('numErrors') == 0 and report[0].get('numWarnings') == 0, (p.stderr, report))

    rc, out, err = run('convert', src, '-o', os.path.join(tmp, 'out_obj'), '--format', 'obj')
    check('convert FOLDER --format obj skips characters (noted, not failed)',
          rc == 1 and 'asekit convert: 3 converted, 1 failed, 1 skipped' in err and
          'desk_lamp.character.json: note: skipped' in err, err)

    rc, text = run_pty('convert', src, '-o', os.path.join(tmp, 'out_tty'))
    check('convert FOLDER on a terminal shows a progress line redrawn with \\r', rc == 1 and '\r' in text and
          re.search(r'\[#+ *\] 5/5', text), repr(text[-600:]))
    # Every diagnostic line starts clean: the progress line is cleared ('\r' then
    # erase-line) before it. What a terminal shows of a line is what follows its last '\r'.
    lines = text.replace('\r\n', '\n').split('\n')
    shown = [l.split('\r')[-1].replace('\x1b[K', '') for l in lines]
    dirty = [l for l in shown if re.search(r'\] \d+/\d+', l) and re.search(r': (error|warning|note):', l)]
    dirty += [l for l in lines if re.search(r'\] \d+/\d+(?!\r\x1b\[K)[^\r\n]', l)]
    check('convert FOLDER on a terminal: diagnostics never share a line with the progress', not dirty, dirty[:3])

    # ---- Contact sheets ----
    sheets = [('desk lamp', [LAMP])]
    if have([TINY_4ANIM]):
        sheets.append(('tiny_4anim Walk', [TINY_4ANIM, '--clip', 'Walk']))
    for what, model in sheets:
        contact_sheet(what, model, tmp)
finally:
    shutil.rmtree(tmp, ignore_errors=True)

finish()
