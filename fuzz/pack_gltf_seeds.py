#!/usr/bin/env python3
"""Packs .gltf files with the external buffers and images they name into fuzz_gltf
seeds: the .gltf bytes, then one section "\\0ASEKIT-FILE:name\\0bytes" per file found
next to it (flat names only, as fuzz/fuzz_gltf_files.h writes them into its scratch
folder). .glb files are copied as they are. Each seed is cut to MAX bytes.

usage: pack_gltf_seeds.py OUT_DIR MAX FILE...
"""
import hashlib
import json
import os
import re
import sys
import urllib.parse

out, limit, files = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
os.makedirs(out, exist_ok=True)
safe = re.compile(r'^[A-Za-z0-9._-]{1,32}$')
for path in files:
    with open(path, 'rb') as f:
        data = f.read()
    if path.lower().endswith('.gltf'):
        try:
            doc = json.loads(data)
        except ValueError:
            doc = {}
        uris = [e.get('uri', '') for k in ('buffers', 'images') for e in doc.get(k, []) if isinstance(e, dict)]
        for uri in uris:
            if not isinstance(uri, str) or uri.startswith('data:'):
                continue
            name = urllib.parse.unquote(uri)
            ext = os.path.join(os.path.dirname(path), name)
            if safe.match(name) and os.path.isfile(ext):
                with open(ext, 'rb') as f:
                    data += b'\0ASEKIT-FILE:' + name.encode() + b'\0' + f.read()
    data = data[:limit]
    with open(os.path.join(out, hashlib.md5(path.encode()).hexdigest()[:16]), 'wb') as f:
        f.write(data)
print('packed %d seeds into %s' % (len(files), out))
