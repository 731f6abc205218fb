"""A small PNG reader and the golden metric of docs/rendering.md, for the CLI tests.

Reads 8-bit RGB / RGBA non-interlaced PNGs (what asekit writes), written here
from the PNG specification (filters None, Sub, Up, Average, Paeth).
"""
import struct
import zlib

CHANNEL_TOLERANCE = 8      # image/image.h kGoldenChannelTolerance
MAX_FRACTION = 0.005       # image/image.h kGoldenMaxFraction


def read_png(path):
    """(width, height, rows): rows[y][x] = (r, g, b)."""
    with open(path, 'rb') as f:
        data = f.read()
    if data[:8] != b'\x89PNG\r\n\x1a\n':
        raise ValueError('not a PNG: ' + path)
    pos, idat, w, h, ctype = 8, b'', 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack('>I4s', data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b'IHDR':
            w, h, depth, ctype, _, _, interlace = struct.unpack('>IIBBBBB', body)
            if depth != 8 or ctype not in (2, 6) or interlace:
                raise ValueError('unsupported PNG layout')
        elif kind == b'IDAT':
            idat += body
        elif kind == b'IEND':
            break
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(h):
        ft = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if ft == 1:
                line[i] = (line[i] + a) & 255
            elif ft == 2:
                line[i] = (line[i] + b) & 255
            elif ft == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ft == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def differing(a, b, tol=CHANNEL_TOLERANCE):
    """The (x, y) where any of R, G, B differs by more than tol (same sizes)."""
    (w, h, ra), (_, _, rb) = a, b
    return [(x, y) for y in range(h) for x in range(w)
            if max(abs(p - q) for p, q in zip(ra[y][x], rb[y][x])) > tol]


def golden_fraction(actual, golden):
    """The golden metric: fraction of differing pixels (1 when the sizes differ)."""
    if actual[:2] != golden[:2]:
        return 1.0
    return len(differing(actual, golden)) / float(actual[0] * actual[1])
