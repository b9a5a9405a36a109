#!/usr/bin/env python3
"""Writes the small OBJ models in assets/models/ (closed, outward-wound triangle meshes, metres).

Run from the repository root: python3 scripts/make_models.py. The files are committed; this script is
how they were made.
"""
import math
import os

OUT = os.path.join(os.path.dirname(__file__), "..", "assets", "models")


def write(name, comment, verts, faces):
    with open(os.path.join(OUT, name + ".obj"), "w") as f:
        f.write("# sphdemo model: %s\n# made by scripts/make_models.py; %d vertices, %d faces\n" % (comment, len(verts), len(faces)))
        for v in verts:
            f.write("v %.5f %.5f %.5f\n" % v)
        for t in faces:
            f.write("f " + " ".join(str(i + 1) for i in t) + "\n")


def ramp():
    # a wedge 0.3 m long (x), 0.2 m wide (y), rising to 0.12 m at +x
    L, W, H = 0.3, 0.2, 0.12
    v = [(0, 0, 0), (L, 0, 0), (L, 0, H), (0, W, 0), (L, W, 0), (L, W, H)]
    f = [(0, 2, 1), (3, 4, 5), (0, 1, 4, 3), (1, 2, 5, 4), (0, 3, 5, 2)]
    write("ramp", "a wedge, 0.3 x 0.2 m, 0.12 m high", v, f)


def pillar():
    r, h, n = 0.05, 0.4, 24
    v = [(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), z) for z in (0.0, h) for k in range(n)]
    v += [(0, 0, 0), (0, 0, h)]
    f = []
    for k in range(n):
        a, b = k, (k + 1) % n
        f.append((a, b, n + b, n + a))
        f.append((2 * n, b, a))
        f.append((2 * n + 1, n + a, n + b))
    write("pillar", "a cylinder, radius 0.05 m, 0.4 m high", v, f)


def rock():
    t = (1 + math.sqrt(5)) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6), (7, 1, 8),
         (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    mid = {}

    def middle(a, b):
        key = (min(a, b), max(a, b))
        if key not in mid:
            p, q = v[a], v[b]
            v.append(((p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2))
            mid[key] = len(v) - 1
        return mid[key]

    g = []
    for a, b, c in f:
        ab, bc, ca = middle(a, b), middle(b, c), middle(c, a)
        g += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    out = []
    for i, p in enumerate(v):
        l = math.sqrt(sum(x * x for x in p))
        bump = 1.0 + 0.12 * math.sin(3.1 * i) * math.cos(1.7 * i)  # fixed, so the file is reproducible
        s = 0.08 * bump / l
        out.append((p[0] * s, p[1] * s, 0.75 * p[2] * s))
    write("rock", "a lumpy stone, about 0.16 m across", out, g)


def boat():
    # a hull: deck 0.3 x 0.14 m at 0.07 m, keel 0.2 x 0.06 m
    v = [(-0.10, -0.03, 0), (0.10, -0.03, 0), (0.10, 0.03, 0), (-0.10, 0.03, 0),
         (-0.15, -0.07, 0.07), (0.15, -0.07, 0.07), (0.15, 0.07, 0.07), (-0.15, 0.07, 0.07)]
    f = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    write("boat", "a flat-bottomed hull, 0.3 x 0.14 m, 0.07 m high", v, f)


if __name__ == "__main__":
    os.makedirs(OUT, exist_ok=True)
    ramp()
    pillar()
    rock()
    boat()
