#!/usr/bin/env python3
"""Makes ashlar's own assets (standard library only, deterministic):
meshes/knot.obj (a (2,3) torus knot tube with normals and UVs), meshes/icosphere.obj (a faceted
geodesic sphere), textures/checker.png and textures/marble.png. Run from anywhere:
python3 assets/generate.py"""
import math, os, struct, zlib, random

HERE = os.path.dirname(os.path.abspath(__file__))

def knot_obj(path, seg=240, sides=20, tube=0.22):
    def curve(t):  # (2,3) torus knot, scaled to fit about [-1,1]
        r = 2 + math.cos(3 * t)
        return (0.35 * r * math.cos(2 * t), 0.35 * math.sin(3 * t), 0.35 * r * math.sin(2 * t))
    def sub(a, b): return tuple(x - y for x, y in zip(a, b))
    def cross(a, b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
    def norm(a):
        l = math.sqrt(sum(x * x for x in a)); return tuple(x / l for x in a)
    lines = ["# (2,3) torus knot made by assets/generate.py for ashlar"]
    verts, normals, uvs = [], [], []
    for i in range(seg + 1):
        t = 2 * math.pi * i / seg
        p = curve(t)
        tangent = norm(sub(curve(t + 1e-4), curve(t - 1e-4)))
        # A frame from the curve's acceleration (Frenet), stable for this knot.
        acc = sub(sub(curve(t + 1e-3), p), sub(p, curve(t - 1e-3)))
        b = norm(cross(tangent, acc)); n = cross(b, tangent)
        for j in range(sides + 1):
            a = 2 * math.pi * j / sides
            d = tuple(math.cos(a) * n[k] + math.sin(a) * b[k] for k in range(3))
            verts.append(tuple(p[k] + tube * d[k] for k in range(3)))
            normals.append(d)
            uvs.append((4.0 * i / seg, j / sides))
    for v in verts: lines.append("v %.6f %.6f %.6f" % v)
    for n in normals: lines.append("vn %.6f %.6f %.6f" % n)
    for uv in uvs: lines.append("vt %.6f %.6f" % uv)
    row = sides + 1
    for i in range(seg):
        for j in range(sides):
            a = i * row + j + 1; b = a + row
            # Counter-clockwise seen from outside the tube.
            lines.append("f %d/%d/%d %d/%d/%d %d/%d/%d" % (a, a, a, a + 1, a + 1, a + 1, b, b, b))
            lines.append("f %d/%d/%d %d/%d/%d %d/%d/%d" % (a + 1, a + 1, a + 1, b + 1, b + 1, b + 1, b, b, b))
    with open(path, "w") as f: f.write("\n".join(lines) + "\n")

def icosphere_obj(path, levels=2):
    """The icosahedron, each face split into 4 `levels` times, vertices pushed onto the unit
    sphere. One normal per face (flat): shading normal = geometric normal, so it is a convex
    receiver that cannot shadow itself (the stability study's mesh)."""
    def norm(a):
        l = math.sqrt(sum(x * x for x in a)); return tuple(x / l for x in a)
    g = (1 + math.sqrt(5)) / 2
    verts = [norm(v) for v in [(-1, g, 0), (1, g, 0), (-1, -g, 0), (1, -g, 0), (0, -1, g), (0, 1, g),
                               (0, -1, -g), (0, 1, -g), (g, 0, -1), (g, 0, 1), (-g, 0, -1), (-g, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
             (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
             (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        mid = {}
        def middle(a, b):
            key = (min(a, b), max(a, b))
            if key not in mid:
                verts.append(norm(tuple((verts[a][k] + verts[b][k]) / 2 for k in range(3))))
                mid[key] = len(verts) - 1
            return mid[key]
        nxt = []
        for a, b, c in faces:
            ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
            nxt += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = nxt
    def sub(a, b): return tuple(x - y for x, y in zip(a, b))
    def cross(a, b): return (a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0])
    lines = ["# geodesic sphere (%d faces, flat normals) made by assets/generate.py for ashlar" % len(faces)]
    for v in verts: lines.append("v %.6f %.6f %.6f" % v)
    for a, b, c in faces:
        lines.append("vn %.6f %.6f %.6f" % norm(cross(sub(verts[b], verts[a]), sub(verts[c], verts[a]))))
    for i, (a, b, c) in enumerate(faces):
        # Counter-clockwise seen from outside.
        lines.append("f %d//%d %d//%d %d//%d" % (a + 1, i + 1, b + 1, i + 1, c + 1, i + 1))
    with open(path, "w") as f: f.write("\n".join(lines) + "\n")

def png(path, w, h, pixel):
    raw = b"".join(b"\x00" + b"".join(bytes(pixel(x, y)) for x in range(w)) for y in range(h))
    def chunk(t, d): return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)) \
        + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as f: f.write(data)

def checker(x, y):
    on = ((x // 32) + (y // 32)) % 2 == 0
    return (214, 206, 190) if on else (52, 60, 82)

random.seed(7)
GRID = [[random.random() for _ in range(17)] for _ in range(17)]
def value_noise(u, v):  # periodic over 16 cells
    i, j = int(u) % 16, int(v) % 16; fu, fv = u - int(u), v - int(v)
    s = lambda t: t * t * (3 - 2 * t)
    a, b = GRID[j][i], GRID[j][(i + 1) % 16]; c, d = GRID[(j + 1) % 16][i], GRID[(j + 1) % 16][(i + 1) % 16]
    return (a + (b - a) * s(fu)) * (1 - s(fv)) + (c + (d - c) * s(fu)) * s(fv)
def marble(x, y):
    u, v = x / 256 * 16, y / 256 * 16
    turb = sum(value_noise(u * 2 ** k % 16, v * 2 ** k % 16) / 2 ** k for k in range(4))
    t = 0.5 + 0.5 * math.sin(2 * math.pi * (x / 256 * 2 + turb * 1.5))
    base, vein = (232, 224, 212), (128, 92, 74)
    return tuple(int(vein[k] + (base[k] - vein[k]) * t ** 0.5) for k in range(3))

knot_obj(os.path.join(HERE, "meshes", "knot.obj"))
icosphere_obj(os.path.join(HERE, "meshes", "icosphere.obj"))
png(os.path.join(HERE, "textures", "checker.png"), 256, 256, checker)
png(os.path.join(HERE, "textures", "marble.png"), 256, 256, marble)
