"""PNG helpers for the Python tests (no third-party modules): decode the 8-bit
RGB/RGBA non-interlaced PNGs asekit (and f3d) write, written from the PNG
specification (filters None, Sub, Up, Average, Paeth); write RGB; crop; and the
pixel metrics the goldens are compared with (docs/rendering.md).

An image is (width, height, channels, rows): rows[y] is the bytes of row y,
`channels` (3 or 4) bytes a pixel. Scripts import it with
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
"""
import struct
import zlib

CHANNEL_TOLERANCE = 8      # image/image.h kGoldenChannelTolerance
MAX_FRACTION = 0.005       # image/image.h kGoldenMaxFraction


def _unfilter(raw, w, h, ch):
    stride = w * ch
    rows, prev = [], bytearray(stride)
    for y in range(h):
        ftype = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - ch] if i >= ch else 0
            b = prev[i]
            c = prev[i - ch] if i >= ch else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return rows


def read_png(path):
    """Decodes an 8-bit RGB/RGBA non-interlaced PNG to (w, h, channels, rows);
    AssertionError on anything else."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG: " + path
    pos, idat, w, h, ch = 8, b"", 0, 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        pos += 12 + n
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and not interlace, "unexpected PNG format: " + path
            ch = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    return w, h, ch, _unfilter(zlib.decompress(idat), w, h, ch)


def write_png(path, img):
    """Writes an RGB image (channels 3) as a PNG."""
    w, h, _, rows = img
    chunk = lambda k, b: struct.pack(">I", len(b)) + k + b + struct.pack(">I", zlib.crc32(k + b))
    raw = b"".join(b"\x00" + r for r in rows)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def pixel(img, x, y):
    """(r, g, b) at (x, y)."""
    ch = img[2]
    return tuple(img[3][y][x * ch:x * ch + 3])


def alpha_mask(img):
    """Rows of bools: alpha > 0 (an RGBA image)."""
    w, _, ch, rows = img
    assert ch == 4, "expected an RGBA PNG"
    return [[r[x * 4 + 3] > 0 for x in range(w)] for r in rows]


def crop(img, box):
    """The RGB image inside box = (x0, y0, x1, y1)."""
    w, h, ch, rows = img
    x0, y0, x1, y1 = box
    return (x1 - x0, y1 - y0, 3, [bytes(b for x in range(x0, x1) for b in r[x * ch:x * ch + 3]) for r in rows[y0:y1]])


def distinct_colours(img):
    """How many colours a 7-pixel grid over the image sees."""
    w, h, ch, rows = img
    seen = set()
    for y in range(0, h, 7):
        r = rows[y]
        for x in range(0, w, 7):
            seen.add(r[x * ch:x * ch + 3])
    return len(seen)


def differing_pixels(a, b, box=None):
    """How many pixels of a 3-pixel grid (inside box) differ at all in R, G or B."""
    (w, h, ch, ra), (_, _, chb, rb) = a, b
    x0, y0, x1, y1 = box or (0, 0, w, h)
    n = 0
    for y in range(y0, min(y1, h), 3):
        for x in range(x0, min(x1, w), 3):
            if ra[y][x * ch:x * ch + 3] != rb[y][x * chb:x * chb + 3]:
                n += 1
    return n


def far_pixels(a, b, tol=48):
    """How many pixels of two RGB images of one size differ by more than tol in a channel."""
    n = 0
    for ra, rb in zip(a[3], b[3]):
        for i in range(0, len(ra), 3):
            if max(abs(ra[i + k] - rb[i + k]) for k in range(3)) > tol:
                n += 1
    return n


def differing(a, b, tol=CHANNEL_TOLERANCE):
    """The (x, y) where any of R, G, B differs by more than tol (same sizes)."""
    (w, h, cha, ra), (_, _, chb, rb) = a, b
    return [(x, y) for y in range(h) for x in range(w)
            if max(abs(ra[y][x * cha + k] - rb[y][x * chb + k]) for k in range(3)) > tol]


def golden_fraction(actual, golden):
    """The golden metric: fraction of differing pixels (1 when the sizes differ)."""
    if actual[:2] != golden[:2]:
        return 1.0
    return len(differing(actual, golden)) / float(actual[0] * actual[1])
