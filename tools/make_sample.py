#!/usr/bin/env python3
"""Writes asekit's bundled sample: samples/desk_lamp.ase and its texture, and the
lamp as a character (docs/character.md): samples/desk_lamp.character.json with
two clips, an event, a mask, a transition, an attachment (samples/bulb.ase, a
small box written here too) and a hit volume.

The sample is authored here (not taken from anywhere) so that it exercises
what real 3ds Max exports do:
  * a node hierarchy Base > Arm > Forearm > Shade, plus a Dummy helper;
  * a Multi/Sub-Object material (two sub-materials, picked by MESH_MTLID) and a
    Standard material with a diffuse texture (textures/lamp_panel.png, written
    by this script) referenced by a Windows absolute path, as Max writes them;
  * texture vertices and faces (UVs split per box side), smoothing groups and
    MESH_NORMALS (object space), a mirrored (negative-determinant) node;
  * TM_ANIMATION with position, relative rotation and scale samples, written
    only when the value changes (the exporter's habit), over 61 frames.

Conventions (docs/ase-format.md): row vectors, NODE_TM = world at frame 0,
MESH_VERTEX in world space, normals in object space, samples are the LOCAL
transform Local = S.R.T, rotation samples are deltas R_k = R_(k-1).D_k with
D the column-vector matrix of the Hamilton quaternion (axis sin(a/2), cos(a/2))
read as a row-vector matrix.

usage: make_sample.py [OUTDIR]   (default: samples/ next to this script's parent)
"""
import math
import os
import struct
import sys
import zlib

FPS = 30
TPF = 160
LAST = 60


# --- small row-vector 4x4 algebra (lists of 4 rows) -------------------------
def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def mat_identity():
    return [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]


def mat_inverse(m):
    # Affine inverse: rows 0..2 are the linear part, row 3 the translation.
    a = [row[:3] for row in m[:3]]
    det = (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
           - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
           + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))
    inv = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(3):
            r = [x for x in range(3) if x != j]
            c = [x for x in range(3) if x != i]
            minor = a[r[0]][c[0]] * a[r[1]][c[1]] - a[r[0]][c[1]] * a[r[1]][c[0]]
            inv[i][j] = (-1) ** (i + j) * minor / det
    t = m[3][:3]
    it = [-sum(t[k] * inv[k][j] for k in range(3)) for j in range(3)]
    return [inv[0] + [0.0], inv[1] + [0.0], inv[2] + [0.0], it + [1.0]]


def quat_axis_angle(axis, angle):
    n = math.sqrt(sum(c * c for c in axis))
    s = math.sin(angle / 2) / n
    return (axis[0] * s, axis[1] * s, axis[2] * s, math.cos(angle / 2))


def quat_mul(a, b):  # Hamilton product a*b, (x, y, z, w)
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def quat_conj(q):
    return (-q[0], -q[1], -q[2], q[3])


def quat_rows(q):
    """Max rotation rows: the column-vector matrix of q, read as rows."""
    x, y, z, w = q
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 0.0],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 0.0],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), 0.0],
            [0.0, 0.0, 0.0, 1.0]]


def quat_to_axis_angle(q):
    x, y, z, w = q
    if w < 0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(max(0.0, 1 - w * w))
    angle = 2 * math.atan2(s, w)
    if s < 1e-9:
        return (0.0, 0.0, 1.0), 0.0
    return (x / s, y / s, z / s), angle


def srt(scale, q, pos):
    s = [[scale[0], 0, 0, 0], [0, scale[1], 0, 0], [0, 0, scale[2], 0], [0, 0, 0, 1]]
    t = mat_identity()
    t[3] = [pos[0], pos[1], pos[2], 1.0]
    return mat_mul(mat_mul(s, quat_rows(q)), t)


def xform(p, m):
    return [sum(([p[0], p[1], p[2], 1.0][k]) * m[k][j] for k in range(4)) for j in range(3)]


def xdir(d, m):
    return [sum(d[k] * m[k][j] for k in range(3)) for j in range(3)]


def r4(x):
    return float('%.4f' % x)


def f4(*v):
    return '\t'.join('%.4f' % (0.0 if abs(x) < 5e-5 else x) for x in v)


# --- the scene --------------------------------------------------------------
Z = (0.0, 0.0, 1.0)
Y = (0.0, 1.0, 0.0)
X = (1.0, 0.0, 0.0)


def base_local(f):
    return (1.0, 1.0, 1.0), quat_axis_angle(Z, 0.0), (0.0, 0.0, 0.0)


def arm_local(f):  # swings about its local Y axis, starts tilted
    a = math.radians(-20 + 35 * math.sin(2 * math.pi * f / LAST))
    return (1.0, 1.0, 1.0), quat_axis_angle(Y, a), (0.0, 0.0, 8.0)


def forearm_local(f):  # bends and slides a little along its parent's X
    a = math.radians(50 - 40 * math.sin(2 * math.pi * f / LAST))
    return (1.0, 1.0, 1.0), quat_axis_angle(Y, a), (0.0, 0.0, 30.0 + 2.0 * math.sin(4 * math.pi * f / LAST))


def shade_local(f):  # spins about Z and pulses in size after frame 30
    a = math.radians(360.0 * f / LAST)
    k = 1.0 if f <= 30 else 1.0 + 0.25 * math.sin(math.pi * (f - 30) / 30)
    return (k, k, k), quat_axis_angle(Z, a), (0.0, 0.0, 28.0)


def mirror_local(f):  # a mirrored copy of the base plate, static
    return (1.0, 1.0, -1.0), quat_axis_angle(Z, 0.0), (40.0, 0.0, 0.0)


def helper_local(f):
    return (1.0, 1.0, 1.0), quat_axis_angle(Z, math.radians(30)), (0.0, 0.0, 60.0)


NODES = [
    # name, parent, local(f), mesh, material, tracks
    ('Base', None, base_local, ('box', (24, 24, 8), (0, 0, 4)), 0, ''),
    ('Arm', 'Base', arm_local, ('box', (4, 4, 30), (0, 0, 15)), 0, 'r'),
    ('Forearm', 'Arm', forearm_local, ('box', (3, 3, 28), (0, 0, 14)), 0, 'pr'),
    ('Shade', 'Forearm', shade_local, ('pyramid', (16, 16, 12), (0, 0, 0)), 1, 'rs'),
    ('BaseMirror', None, mirror_local, ('box', (10, 10, 2), (0, 0, 1)), 0, ''),
    ('LampTarget', 'Base', helper_local, None, None, ''),
]


def world_at(name, f):
    for n, parent, local, *_ in NODES:
        if n == name:
            s, q, p = local(f)
            m = srt(s, q, p)
            return m if parent is None else mat_mul(m, world_at(parent, f))
    raise KeyError(name)


def box(size, center):
    sx, sy, sz = (c / 2 for c in size)
    cx, cy, cz = center
    corners = [(cx + x * sx, cy + y * sy, cz + z * sz) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
    # Quads (counter-clockwise from outside), smoothing group, MTLID.
    quads = [((0, 2, 3, 1), 1, 1), ((4, 5, 7, 6), 2, 0), ((0, 1, 5, 4), 3, 0),
             ((1, 3, 7, 5), 4, 0), ((3, 2, 6, 7), 5, 0), ((2, 0, 4, 6), 6, 0)]
    faces = []
    tverts = []
    tfaces = []
    for q, sg, mtl in quads:
        base = len(tverts)
        tverts += [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
        faces.append(((q[0], q[1], q[2]), sg, mtl))
        tfaces.append((base, base + 1, base + 2))
        faces.append(((q[2], q[3], q[0]), sg, mtl))
        tfaces.append((base + 2, base + 3, base))
    return corners, faces, tverts, tfaces


def pyramid(size, center):
    sx, sy, h = size[0] / 2, size[1] / 2, size[2]
    cx, cy, cz = center
    v = [(cx - sx, cy - sy, cz), (cx + sx, cy - sy, cz), (cx + sx, cy + sy, cz),
         (cx - sx, cy + sy, cz), (cx, cy, cz - h)]
    # The shade hangs downwards: apex below the rim; rim quad is open (a lamp shade).
    faces = [((0, 4, 1), 1, 0), ((1, 4, 2), 2, 0), ((2, 4, 3), 3, 0), ((3, 4, 0), 4, 0)]
    tverts = [(0.0, 1.0), (0.25, 1.0), (0.5, 1.0), (0.75, 1.0), (0.5, 0.0), (1.0, 1.0)]
    tfaces = [(0, 4, 1), (1, 4, 2), (2, 4, 3), (3, 4, 5)]
    return v, faces, tverts, tfaces


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(v):
    n = math.sqrt(sum(c * c for c in v)) or 1.0
    return tuple(c / n for c in v)


def decompose_tm(m):
    # Only for the readable TM_* lines; the rows are what loaders use.
    sx = math.sqrt(sum(c * c for c in m[0][:3]))
    sy = math.sqrt(sum(c * c for c in m[1][:3]))
    sz = math.sqrt(sum(c * c for c in m[2][:3]))
    det = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
           - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
           + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]))
    if det < 0:
        sz = -sz
    r = [[m[i][j] / s for j in range(3)] for i, s in enumerate((sx, sy, sz))]
    # Quaternion of the column-vector matrix with these numbers.
    tr = r[0][0] + r[1][1] + r[2][2]
    if tr > 0:
        w = math.sqrt(1 + tr) / 2
        q = ((r[2][1] - r[1][2]) / (4 * w), (r[0][2] - r[2][0]) / (4 * w), (r[1][0] - r[0][1]) / (4 * w), w)
    else:
        i = max(range(3), key=lambda k: r[k][k])
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(1 + r[i][i] - r[j][j] - r[k][k]) * 2
        qv = [0.0, 0.0, 0.0]
        qv[i] = s / 4
        qv[j] = (r[j][i] + r[i][j]) / s
        qv[k] = (r[k][i] + r[i][k]) / s
        q = (qv[0], qv[1], qv[2], (r[k][j] - r[j][k]) / s)
    axis, angle = quat_to_axis_angle(q)
    return axis, angle, (sx, sy, sz)


def write_node_tm(out, name, m, ind):
    axis, angle, scale = decompose_tm(m)
    out.append(ind + '*NODE_TM {')
    out.append(ind + '\t*NODE_NAME "%s"' % name)
    out.append(ind + '\t*INHERIT_POS 0 0 0')
    out.append(ind + '\t*INHERIT_ROT 0 0 0')
    out.append(ind + '\t*INHERIT_SCL 0 0 0')
    for i in range(4):
        out.append(ind + '\t*TM_ROW%d %s' % (i, f4(*m[i][:3])))
    out.append(ind + '\t*TM_POS %s' % f4(*m[3][:3]))
    out.append(ind + '\t*TM_ROTAXIS %s' % f4(*axis))
    out.append(ind + '\t*TM_ROTANGLE %s' % f4(angle))
    out.append(ind + '\t*TM_SCALE %s' % f4(*scale))
    out.append(ind + '\t*TM_SCALEAXIS 0.0000\t0.0000\t0.0000')
    out.append(ind + '\t*TM_SCALEAXISANG 0.0000')
    out.append(ind + '}')


def write_mesh(out, kind, size, center, world):
    corners, faces, tverts, tfaces = (box if kind == 'box' else pyramid)(size, center)
    world_v = [xform(c, world) for c in corners]
    out.append('\t*MESH {')
    out.append('\t\t*TIMEVALUE 0')
    out.append('\t\t*MESH_NUMVERTEX %d' % len(corners))
    out.append('\t\t*MESH_NUMFACES %d' % len(faces))
    out.append('\t\t*MESH_VERTEX_LIST {')
    for i, v in enumerate(world_v):
        out.append('\t\t\t*MESH_VERTEX %4d\t%s' % (i, f4(*v)))
    out.append('\t\t}')
    out.append('\t\t*MESH_FACE_LIST {')
    det = world[0][0] * (world[1][1] * world[2][2] - world[1][2] * world[2][1]) \
        - world[0][1] * (world[1][0] * world[2][2] - world[1][2] * world[2][0]) \
        + world[0][2] * (world[1][0] * world[2][1] - world[1][1] * world[2][0])
    written = []
    for i, ((a, b, c), sg, mtl) in enumerate(faces):
        if det < 0:  # the exporter reverses the corner order of mirrored nodes
            a, b, c = a, c, b
        written.append((a, b, c))
        out.append('\t\t\t*MESH_FACE %4d:    A: %4d B: %4d C: %4d AB:    1 BC:    1 CA:    0\t'
                   ' *MESH_SMOOTHING %d \t*MESH_MTLID %d' % (i, a, b, c, sg, mtl))
    out.append('\t\t}')
    out.append('\t\t*MESH_NUMTVERTEX %d' % len(tverts))
    out.append('\t\t*MESH_TVERTLIST {')
    for i, (u, v) in enumerate(tverts):
        out.append('\t\t\t*MESH_TVERT %d\t%s' % (i, f4(u, v, 0.0)))
    out.append('\t\t}')
    out.append('\t\t*MESH_NUMTVFACES %d' % len(tfaces))
    out.append('\t\t*MESH_TFACELIST {')
    for i, t in enumerate(tfaces):
        if det < 0:
            t = (t[0], t[2], t[1])
        out.append('\t\t\t*MESH_TFACE %d\t%d\t%d\t%d' % (i, t[0], t[1], t[2]))
    out.append('\t\t}')
    out.append('\t\t*MESH_NUMCVERTEX 0')
    # Object-space normals: the geometric normal of the (world) face, rotated
    # back by the node's rotation (its world matrix without scale).
    inv = mat_inverse(world)
    out.append('\t\t*MESH_NORMALS {')
    for i, (a, b, c) in enumerate(written):
        n_world = normalize(cross([world_v[b][k] - world_v[a][k] for k in range(3)],
                                  [world_v[c][k] - world_v[a][k] for k in range(3)]))
        # world normal = object normal . R, so object normal = world normal . R^T;
        # with uniform |scale| the normalised inverse-linear part is R^T up to scale.
        n_obj = normalize(xdir(n_world, inv))
        out.append('\t\t\t*MESH_FACENORMAL %d\t%s' % (i, f4(*n_obj)))
        for v in (a, b, c):
            out.append('\t\t\t\t*MESH_VERTEXNORMAL %d\t%s' % (v, f4(*n_obj)))
    out.append('\t\t}')
    out.append('\t}')


def write_animation(out, name, local, tracks):
    out.append('\t*TM_ANIMATION {')
    out.append('\t\t*NODE_NAME "%s"' % name)
    if 'p' in tracks:
        out.append('\t\t*CONTROL_POS_TRACK {')
        last = None
        for f in range(LAST + 1):
            p = tuple(r4(c) for c in local(f)[2])
            if p != last:
                out.append('\t\t\t*CONTROL_POS_SAMPLE %d\t%s' % (f * TPF, f4(*p)))
                last = p
        out.append('\t\t}')
    if 'r' in tracks:
        out.append('\t\t*CONTROL_ROT_TRACK {')
        prev = (0.0, 0.0, 0.0, 1.0)
        for f in range(LAST + 1):
            q = local(f)[1]
            d = quat_mul(quat_conj(prev), q)  # q = prev * d
            axis, angle = quat_to_axis_angle(d)
            if abs(angle) < 5e-5:
                continue  # identity deltas are not written
            out.append('\t\t\t*CONTROL_ROT_SAMPLE %d\t%s' % (f * TPF, f4(*axis, angle)))
            # Accumulate what the file says, so rounding does not drift.
            prev = quat_mul(prev, quat_axis_angle(tuple(r4(c) for c in axis), r4(angle)))
        out.append('\t\t}')
    if 's' in tracks:
        out.append('\t\t*CONTROL_SCALE_TRACK {')
        last = None
        for f in range(LAST + 1):
            s = tuple(r4(c) for c in local(f)[0])
            if s != last:
                out.append('\t\t\t*CONTROL_SCALE_SAMPLE %d\t%s\t0.0000\t0.0000\t0.0000\t0.0000' % (f * TPF, f4(*s)))
                last = s
        out.append('\t\t}')
    out.append('\t}')


def material_block(out):
    out.append('*MATERIAL_LIST {')
    out.append('\t*MATERIAL_COUNT 2')
    out.append('\t*MATERIAL 0 {')
    out.append('\t\t*MATERIAL_NAME "LampBody"')
    out.append('\t\t*MATERIAL_CLASS "Multi/Sub-Object"')
    out.append('\t\t*MATERIAL_AMBIENT 0.1000\t0.1000\t0.1000')
    out.append('\t\t*MATERIAL_DIFFUSE 0.5000\t0.5000\t0.5000')
    out.append('\t\t*MATERIAL_SPECULAR 0.9000\t0.9000\t0.9000')
    out.append('\t\t*MATERIAL_SHINE 0.2500')
    out.append('\t\t*MATERIAL_SHINESTRENGTH 0.0500')
    out.append('\t\t*MATERIAL_TRANSPARENCY 0.0000')
    out.append('\t\t*MATERIAL_WIRESIZE 1.0000')
    out.append('\t\t*NUMSUBMTLS 2')
    subs = [('PaintedMetal', (0.1, 0.1, 0.1), (0.75, 0.22, 0.12), (0.9, 0.9, 0.9), 0.45, 0.6, True),
            ('RubberFoot', (0.02, 0.02, 0.02), (0.08, 0.08, 0.09), (0.2, 0.2, 0.2), 0.1, 0.1, False)]
    for i, (name, amb, dif, spe, shine, strength, tex) in enumerate(subs):
        out.append('\t\t*SUBMATERIAL %d {' % i)
        out.append('\t\t\t*MATERIAL_NAME "%s"' % name)
        out.append('\t\t\t*MATERIAL_CLASS "Standard"')
        out.append('\t\t\t*MATERIAL_AMBIENT %s' % f4(*amb))
        out.append('\t\t\t*MATERIAL_DIFFUSE %s' % f4(*dif))
        out.append('\t\t\t*MATERIAL_SPECULAR %s' % f4(*spe))
        out.append('\t\t\t*MATERIAL_SHINE %s' % f4(shine))
        out.append('\t\t\t*MATERIAL_SHINESTRENGTH %s' % f4(strength))
        out.append('\t\t\t*MATERIAL_TRANSPARENCY 0.0000')
        out.append('\t\t\t*MATERIAL_WIRESIZE 1.0000')
        out.append('\t\t\t*MATERIAL_SHADING Blinn')
        out.append('\t\t\t*MATERIAL_XP_FALLOFF 0.0000')
        out.append('\t\t\t*MATERIAL_SELFILLUM 0.0000')
        out.append('\t\t\t*MATERIAL_FALLOFF In')
        out.append('\t\t\t*MATERIAL_XP_TYPE Filter')
        if tex:
            map_block(out, '\t\t\t', 'Panel', 'C:\\lamp_project\\textures\\lamp_panel.png')
        out.append('\t\t}')
    out.append('\t}')
    out.append('\t*MATERIAL 1 {')
    out.append('\t\t*MATERIAL_NAME "Shade"')
    out.append('\t\t*MATERIAL_CLASS "Standard"')
    out.append('\t\t*MATERIAL_AMBIENT 0.2000\t0.2000\t0.1500')
    out.append('\t\t*MATERIAL_DIFFUSE 0.9500\t0.8500\t0.5500')
    out.append('\t\t*MATERIAL_SPECULAR 1.0000\t1.0000\t1.0000')
    out.append('\t\t*MATERIAL_SHINE 0.3000')
    out.append('\t\t*MATERIAL_SHINESTRENGTH 0.2000')
    out.append('\t\t*MATERIAL_TRANSPARENCY 0.1500')
    out.append('\t\t*MATERIAL_WIRESIZE 1.0000')
    out.append('\t\t*MATERIAL_SHADING Blinn')
    out.append('\t\t*MATERIAL_XP_FALLOFF 0.0000')
    out.append('\t\t*MATERIAL_SELFILLUM 0.3000')
    out.append('\t\t*MATERIAL_TWOSIDED')
    out.append('\t\t*MATERIAL_FALLOFF In')
    out.append('\t\t*MATERIAL_XP_TYPE Filter')
    map_block(out, '\t\t', 'ShadePanel', 'C:\\lamp_project\\textures\\lamp_panel.png')
    out.append('\t}')
    out.append('}')


def map_block(out, ind, name, path):
    out.append(ind + '*MAP_DIFFUSE {')
    out.append(ind + '\t*MAP_NAME "%s"' % name)
    out.append(ind + '\t*MAP_CLASS "Bitmap"')
    out.append(ind + '\t*MAP_SUBNO 1')
    out.append(ind + '\t*MAP_AMOUNT 1.0000')
    out.append(ind + '\t*BITMAP "%s"' % path)
    out.append(ind + '\t*MAP_TYPE Screen')
    for k, v in (('UVW_U_OFFSET', 0.0), ('UVW_V_OFFSET', 0.0), ('UVW_U_TILING', 1.0),
                 ('UVW_V_TILING', 1.0), ('UVW_ANGLE', 0.0), ('UVW_BLUR', 1.0),
                 ('UVW_BLUR_OFFSET', 0.0), ('UVW_NOUSE_AMT', 1.0), ('UVW_NOISE_SIZE', 1.0)):
        out.append(ind + '\t*%s %s' % (k, f4(v)))
    out.append(ind + '\t*UVW_NOISE_LEVEL 1')
    out.append(ind + '\t*UVW_NOISE_PHASE 0.0000')
    out.append(ind + '\t*BITMAP_FILTER Pyramidal')
    out.append(ind + '}')


def write_png(path, w, h, pixel):
    raw = b''.join(b'\x00' + b''.join(bytes(pixel(x, y)) for x in range(w)) for y in range(h))
    def chunk(tag, data):
        c = struct.pack('>I', len(data)) + tag + data
        return c + struct.pack('>I', zlib.crc32(tag + data) & 0xffffffff)
    png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 2, 0, 0, 0))
    png += chunk(b'IDAT', zlib.compress(raw, 9)) + chunk(b'IEND', b'')
    with open(path, 'wb') as f:
        f.write(png)


def panel_pixel(x, y):
    # Brushed panel with rivets: a pattern that shows orientation (the "F" mark
    # in the top-left corner makes flipped UVs obvious in a render).
    v = 150 + int(30 * math.sin(x * 0.7)) // 2 + ((x * 7 + y * 3) % 11)
    c = [v, v, v]
    if 6 <= x <= 8 and 6 <= y <= 22 or 6 <= y <= 8 and 6 <= x <= 18 or 13 <= y <= 15 and 6 <= x <= 14:
        c = [30, 30, 160]
    for rx, ry in ((4, 58), (59, 58), (59, 4), (32, 58)):
        if (x - rx) ** 2 + (y - ry) ** 2 <= 4:
            c = [60, 60, 60]
    return c


def write_bulb(outdir):
    """A small box with its pivot at the origin: the lamp's bulb, attached to the Shade."""
    ident = mat_identity()
    out = ['*3DSMAX_ASCIIEXPORT\t200',
           '*COMMENT "AsciiExport Version  2,00 - written by asekit tools/make_sample.py"',
           '*SCENE {', '\t*SCENE_FILENAME "bulb.max"', '\t*SCENE_FIRSTFRAME 0', '\t*SCENE_LASTFRAME 0',
           '\t*SCENE_FRAMESPEED %d' % FPS, '\t*SCENE_TICKSPERFRAME %d' % TPF, '}',
           '*GEOMOBJECT {', '\t*NODE_NAME "Bulb"']
    write_node_tm(out, 'Bulb', ident, '\t')
    write_mesh(out, 'box', (4, 4, 4), (0, 0, -2), ident)
    out.append('\t*WIREFRAME_COLOR 1.0000\t0.9000\t0.5000')
    out.append('}')
    with open(os.path.join(outdir, 'bulb.ase'), 'w', newline='\r\n') as f:
        f.write('\n'.join(out) + '\n')


# The character: frames 0..30 raise the arm (looping), 30..60 spin the shade
# (one-shot); a "click" event when the shade turns on at frame 15.
CHARACTER = """{
  "asekit_character": 1,
  "name": "Desk lamp",
  "model": "desk_lamp.ase",
  "root_bone": "Base",
  "clips": [
    {
      "name": "raise",
      "start_frame": 0,
      "end_frame": 30,
      "loop": true,
      "events": [
        {"frame": 15, "name": "click", "bone": "Shade", "data": {"light": "on"}}
      ]
    },
    {
      "name": "spin",
      "start_frame": 30,
      "end_frame": 60,
      "loop": false,
      "speed": 0.5
    }
  ],
  "masks": [
    {"name": "head", "include": ["Forearm"], "exclude": []}
  ],
  "transitions": [
    {"from": "raise", "to": "spin", "duration_s": 0.25}
  ],
  "attachments": [
    {"name": "bulb", "model": "bulb.ase", "bone": "Shade", "translation": [0, 0, -3], "rotation_deg": [0, 0, 45], "scale": 1}
  ],
  "hit_volumes": [
    {"name": "shade", "bone": "Shade", "shape": "sphere", "center": [0, 0, 0], "radius": 9},
    {"name": "base", "bone": "Base", "shape": "box", "center": [0, 0, 4], "half_extents": [12, 12, 4], "rotation_deg": [0, 0, 0]}
  ]
}
"""


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(root, 'samples')
    os.makedirs(os.path.join(outdir, 'textures'), exist_ok=True)
    out = ['*3DSMAX_ASCIIEXPORT\t200',
           '*COMMENT "AsciiExport Version  2,00 - written by asekit tools/make_sample.py"',
           '*SCENE {', '\t*SCENE_FILENAME "desk_lamp.max"', '\t*SCENE_FIRSTFRAME 0',
           '\t*SCENE_LASTFRAME %d' % LAST, '\t*SCENE_FRAMESPEED %d' % FPS,
           '\t*SCENE_TICKSPERFRAME %d' % TPF,
           '\t*SCENE_BACKGROUND_STATIC 0.2000\t0.2200\t0.2500',
           '\t*SCENE_AMBIENT_STATIC 0.1000\t0.1000\t0.1000', '}']
    material_block(out)
    for name, parent, local, mesh, mat, tracks in NODES:
        world = [[r4(c) for c in row] for row in world_at(name, 0)]
        kind = 'GEOMOBJECT' if mesh else 'HELPEROBJECT'
        out.append('*%s {' % kind)
        out.append('\t*NODE_NAME "%s"' % name)
        if parent:
            out.append('\t*NODE_PARENT "%s"' % parent)
        if not mesh:
            out.append('\t*HELPER_CLASS "Dummy"')
        write_node_tm(out, name, world, '\t')
        if mesh:
            write_mesh(out, mesh[0], mesh[1], mesh[2], world)
            out.append('\t*PROP_MOTIONBLUR 0')
            out.append('\t*PROP_CASTSHADOW 1')
            out.append('\t*PROP_RECVSHADOW 1')
        else:
            lo = xform((-2, -2, -2), world)
            hi = xform((2, 2, 2), world)
            out.append('\t*BOUNDINGBOX_MIN %s' % f4(*[min(a, b) for a, b in zip(lo, hi)]))
            out.append('\t*BOUNDINGBOX_MAX %s' % f4(*[max(a, b) for a, b in zip(lo, hi)]))
        if tracks:
            write_animation(out, name, local, tracks)
        if mesh:
            out.append('\t*MATERIAL_REF %d' % mat)
        else:
            out.append('\t*WIREFRAME_COLOR 0.6000\t0.8941\t0.6000')
        out.append('}')
    with open(os.path.join(outdir, 'desk_lamp.ase'), 'w', newline='\r\n') as f:
        f.write('\n'.join(out) + '\n')
    write_png(os.path.join(outdir, 'textures', 'lamp_panel.png'), 64, 64, panel_pixel)
    write_bulb(outdir)
    with open(os.path.join(outdir, 'desk_lamp.character.json'), 'w', newline='\n') as f:
        f.write(CHARACTER)
    print('wrote', os.path.join(outdir, 'desk_lamp.ase'), 'bulb.ase', 'desk_lamp.character.json')


if __name__ == '__main__':
    main()
