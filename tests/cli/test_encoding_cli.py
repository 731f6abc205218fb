#!/usr/bin/env python3
"""Legacy encodings through the CLI (docs/encodings.md).

usage: test_encoding_cli.py ASEKIT_BINARY SOURCE_DIR CORPUS_DIR
Checks that the fixtures are what make_fixtures.py writes, that info prints
UTF-8 names (text and JSON bytes) with the encoding report, --encoding on
every command, the undecodable-string warning, and OBJ output names.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from cliutil import check, finish

BIN, SRC, CORPUS = sys.argv[1], sys.argv[2], sys.argv[3]
FIX = os.path.join(SRC, 'tests', 'fixtures', 'encoding')
TEX = os.path.join(FIX, 'textures')


def run(*args):
    p = subprocess.run([BIN, *args], capture_output=True, timeout=120)
    return p.returncode, p.stdout, p.stderr.decode('utf-8', 'replace')


# 1. The committed fixtures are the generator's output.
sys.dont_write_bytecode = True
sys.path.insert(0, FIX)
import make_fixtures  # noqa: E402
for rel, data in make_fixtures.files().items():
    with open(os.path.join(FIX, rel), 'rb') as f:
        check('fixture %s is what make_fixtures.py writes' % rel, f.read() == data)

# 2. info --json: real UTF-8 bytes, encoding report, texture match.
rc, out, err = run('info', os.path.join(FIX, 'hangul_cp949.ase'), '--json', '--texture-dir', TEX)
check('info --json exits 0', rc == 0, err)
check('JSON holds the names as UTF-8 bytes (no \\u or \\x escapes)',
      '"받침대"'.encode() in out and b'\\u' not in out and b'\\\\x' not in out, out[:300])
j = json.loads(out)
check('JSON: encoding CP949, guessed', j['encoding'] == 'CP949' and j['encoding_guessed'] is True and
      j['encoding_source'] == 'detected', (j.get('encoding'), j.get('encoding_guessed')))
check('JSON: node names', [n['name'] for n in j['nodes']] == ['받침대', '전등갓'], j['nodes'])
m = j['materials'][0]
check('JSON: material and texture', m['name'] == '램프재질' and m['maps'][0]['path'] == 'C:\\프로젝트\\텍스처\\램프.png'
      and m['maps'][0]['resolved'].endswith('램프.png') and m['maps'][0]['matched'] == 'decoded-name', m)
rc, out, err = run('info', os.path.join(FIX, 'hangul_cp949.ase'), '--texture-dir', TEX)
text = out.decode('utf-8', 'replace')
check('info text: UTF-8 names and the encoding line', rc == 0 and '  받침대 [mesh]' in text and
      'encoding: CP949 (guessed: detected' in text and '(decoded-name)' in text, text)
rc, out, _ = run('info', os.path.join(FIX, 'hangul_utf16be.ase'), '--json')
j = json.loads(out)
check('UTF-16 BE copy: same names, encoding from the BOM', [n['name'] for n in j['nodes']] == ['받침대', '전등갓']
      and j['encoding'] == 'UTF-16BE' and j['encoding_guessed'] is False, j.get('encoding'))
three = os.path.join(CORPUS, 'assimp', 'models', 'ASE', 'ThreeCubesGreen_UTF16BE.ASE')
rc, out, err = run('info', three, '--json')
names = [n['name'] for n in json.loads(out)['nodes']] if rc == 0 else []
check('ThreeCubesGreen_UTF16BE.ASE: names カタカナ2 and 日本語', 'カタカナ2' in names and '日本語' in names, names)

# 3. --encoding: on every command, overrides, and refuses unknown names.
rc, out, _ = run('--help')
commands = re.findall(r'^  (\w+)\s{2,}', out.decode(), re.M)
check('the command list was read', len(commands) >= 4, commands)
# A command group (character) is checked through each of its subcommands.
expanded = []
for cmd in commands:
    rc, out, _ = run(cmd, '--help')
    subs = re.findall(r'^  (\w+)\s{2,}', out.decode().split('Subcommands:')[1], re.M) if b'Subcommands:' in out else []
    expanded += [cmd + ' ' + s for s in subs] if subs else [cmd]
for cmd in expanded:
    rc, out, _ = run(*cmd.split(), '--help')
    check(cmd + ' --help lists --encoding', b'--encoding' in out)
    rc, _, err = run(*cmd.split(), os.path.join(FIX, 'hangul_cp949.ase'), '--encoding', 'NO-SUCH-CODEPAGE')
    check(cmd + ' --encoding NO-SUCH-CODEPAGE is a usage error (2)', rc == 2, (rc, err[-200:]))
rc, out, _ = run('info', os.path.join(FIX, 'hangul_cp949.ase'), '--json', '--encoding', 'CP1252')
j = json.loads(out)
check('--encoding CP1252 overrides detection', j['encoding'] == 'CP1252' and j['encoding_guessed'] is False and
      j['nodes'][0]['name'] == b'\xb9\xde\xc4\xa7\xb4\xeb'.decode('cp1252'), j['nodes'][0])

# 4. An undecodable string: one warning at its line and column, name kept with U+FFFD.
bad = os.path.join(FIX, 'undecodable_cp949.ase')
rc, out, err = run('info', bad, '--json')
warn = [l for l in err.splitlines() if 'is not valid CP949' in l]
with open(bad, 'rb') as f:
    lines = f.read().split(b'\n')
third = [i + 1 for i, l in enumerate(lines) if l.startswith(b'*GEOMOBJECT')][2]
check('one encoding warning with file:line:column', len(warn) == 1 and
      warn[0].startswith('%s:%d:1: warning: node name' % (bad, third)), warn)
check('the name is kept with U+FFFD', json.loads(out)['nodes'][2]['name'] == 'bad\ufffd\x0fname\ufffd')

# 5. OBJ / MTL output keeps the names and copies the texture.
with tempfile.TemporaryDirectory() as tmp:
    obj = os.path.join(tmp, '받침대.obj')
    rc, _, err = run('convert', os.path.join(FIX, 'hangul_cp949.ase'), '-o', obj, '--texture-dir', TEX)
    check('convert to OBJ exits 0', rc == 0, err)
    if rc == 0:
        o = open(obj, 'rb').read().decode('utf-8')
        mtl = open(os.path.join(tmp, '받침대.mtl'), 'rb').read().decode('utf-8')
        maps = re.findall(r'^map_Kd (.+)$', mtl, re.M)
        check('OBJ: groups and mtllib in UTF-8', 'o 받침대' in o and 'o 전등갓' in o and 'mtllib 받침대.mtl' in o, o[:200])
        check('MTL: material name and a copied map under its Hangul name', 'newmtl 램프재질' in mtl and len(maps) == 1
              and maps[0].endswith('램프.png') and os.path.isfile(os.path.join(tmp, maps[0])), mtl)

finish()
