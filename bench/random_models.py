#!/usr/bin/env python3
"""Writes random hostile models (OFF) into a folder, for bench/survey.py --random: shapes a real
mesh may have in small, drawn at random. Ten kinds, in turn:

  lattice    triangles with corners on a 4x4x4 grid of integers (coincident, coplanar, crossing)
  damaged    a ball (0-2 subdivisions), noisy, some faces turned, some removed, some repeated
  copies     a ball several times over: overlapping, coincident, a thousandth the size, far away
  tiny       one to four random triangles, corners at the origin (segments, points)
  flat       a ball flattened to zero, 1e-12 or 1e-6 along an axis, or two axes
  fins       up to 40 triangles sharing one edge
  sheet      an open wavy grid, with a tiny sheet above it or not
  huge       a triangle up to 1e7 across under a unit box
  crossing   two grids through each other at an angle
  scales     random triangles whose corners differ by up to 16 orders of magnitude

usage: bench/random_models.py DIR [--count N] [--seed S]
"""
import argparse
import os

import numpy as np

KINDS = ["lattice", "damaged", "copies", "tiny", "flat", "fins", "sheet", "huge", "crossing",
         "scales"]


def icosahedron():
    t = (1 + 5 ** 0.5) / 2
    v = np.array([(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                  (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)], float)
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
         (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
         (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    return v / np.linalg.norm(v[0]), np.array(f)


def subdivided(v, f):
    """Each triangle split 1:4, the new vertices pushed out onto the unit sphere."""
    v = [tuple(p) for p in v]
    middle = {}
    out = []

    def mid(a, b):
        key = (min(a, b), max(a, b))
        if key not in middle:
            p = (np.array(v[a]) + np.array(v[b])) / 2
            middle[key] = len(v)
            v.append(tuple(p / np.linalg.norm(p)))
        return middle[key]

    for a, b, c in f:
        ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
        out += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
    return np.array(v), np.array(out)


def ball(levels):
    v, f = icosahedron()
    for _ in range(levels):
        v, f = subdivided(v, f)
    return v, f


def grid(n):
    xs = np.linspace(0, 1, n)
    v = np.array([(x, y, 0.0) for y in xs for x in xs])
    f = []
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            f += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]
    return v, np.array(f)


def joined(parts):
    vs, fs, base = [], [], 0
    for v, f in parts:
        vs.append(np.asarray(v, float))
        fs.append(np.asarray(f, int) + base)
        base += len(v)
    return np.vstack(vs), np.vstack(fs)


def unit_box(offset):
    v = np.array([(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)], float) + offset
    f = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4), (2, 6, 3), (3, 6, 7),
         (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]
    return v, np.array(f)


def make(kind, rng):
    if kind == "lattice":
        n = rng.integers(1, 60)
        return rng.integers(0, 4, size=(3 * n, 3)).astype(float), np.arange(3 * n).reshape(n, 3)
    if kind == "damaged":
        v, f = ball(rng.integers(0, 3))
        v = v + rng.normal(0, rng.choice([0, 0.01, 0.2, 1.0]), v.shape)
        f = f.copy()
        turned = rng.random(len(f)) < 0.1
        f[turned] = f[turned][:, ::-1]
        keep = rng.random(len(f)) > rng.choice([0, 0.05, 0.3])
        f = f[keep] if keep.any() else f
        if rng.random() < 0.3:
            f = np.vstack([f, f[: len(f) // 3]])
        return v, f
    if kind == "copies":
        v, f = ball(1)
        parts = [(v * rng.choice([1, 1e-3, 0.5]) + rng.choice([0, 0.3, 1e3]) * rng.normal(size=3),
                  f) for _ in range(rng.integers(2, 6))]
        if rng.random() < 0.5:
            parts.append(parts[0])
        return joined(parts)
    if kind == "tiny":
        n = rng.integers(1, 5)
        v = rng.normal(size=(3 * n, 3))
        v[rng.random(3 * n) < 0.3] = 0
        return v, np.arange(3 * n).reshape(n, 3)
    if kind == "flat":
        v, f = ball(1)
        v[:, rng.integers(0, 3)] *= rng.choice([0, 1e-12, 1e-6])
        if rng.random() < 0.3:
            v[:, rng.integers(0, 3)] = 0
        return v, f
    if kind == "fins":
        m = rng.integers(3, 40)
        v = [(0, 0, 0), (0, 0, 1)]
        f = []
        for i in range(m):
            a = 2 * np.pi * i / m
            r = rng.uniform(0.1, 1)
            v.append((r * np.cos(a), r * np.sin(a), rng.uniform(0, 1)))
            f.append((0, 1, len(v) - 1))
        return np.array(v), np.array(f)
    if kind == "sheet":
        v, f = grid(rng.integers(3, 40))
        v[:, 2] = rng.uniform(0, 0.3) * np.sin(rng.uniform(1, 20) * v[:, 0])
        parts = [(v, f)]
        if rng.random() < 0.5:
            small, sf = grid(3)
            parts.append((small * 1e-4 + [0.5, 0.5, 0.2], sf))
        return joined(parts)
    if kind == "huge":
        s = 10 ** rng.uniform(2, 7)
        return joined([(np.array([(-s, -s, 0), (s, -s, 0), (0, s, 0)]), [(0, 1, 2)]),
                       unit_box([0, 0, 0.5])])
    if kind == "crossing":
        v, f = grid(rng.integers(3, 20))
        a = rng.uniform(0.01, np.pi / 2)
        turn = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
        return joined([(v, f), ((v - 0.5) @ turn.T + 0.5, f)])
    assert kind == "scales"
    n = rng.integers(2, 200)
    v = rng.normal(size=(3 * n, 3)) * (10.0 ** rng.integers(-8, 8, size=(3 * n, 1)))
    return v, np.arange(3 * n).reshape(n, 3)


def write_off(path, v, f):
    with open(path, "w") as out:
        out.write("OFF\n%d %d 0\n" % (len(v), len(f)))
        for p in v:
            out.write("%.17g %.17g %.17g\n" % tuple(p))
        for t in f:
            out.write("3 %d %d %d\n" % tuple(t))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--count", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    os.makedirs(args.dir, exist_ok=True)
    rng = np.random.default_rng(args.seed)
    for i in range(args.count):
        kind = KINDS[i % len(KINDS)]
        v, f = make(kind, rng)
        write_off(os.path.join(args.dir, "%s_%d_%04d.off" % (kind, args.seed, i)), v, f)


if __name__ == "__main__":
    main()
