#!/usr/bin/env python3
"""Writes OBJ meshes full of equal collapse costs (flat grids, subdivided cubes, symmetric solids),
for comparing token sequences across builds (scripts/check_determinism.sh). Independent of pmtok;
pure integer or short decimal coordinates, so every reader sees the same numbers.

    scripts/tie_meshes.py OUTDIR
"""
import math
import os
import sys


def write(path, verts, faces):
    with open(path, "w") as f:
        for v in verts:
            f.write("v %s %s %s\n" % tuple(repr(float(c)) if isinstance(c, float) else str(c) for c in v))
        for t in faces:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def grid(n, height=lambda i, j: 0, alternate=False):
    """An n x n open grid of quads split into triangles (all one diagonal, or alternating)."""
    verts = [(i, height(i, j), j) for j in range(n + 1) for i in range(n + 1)]
    idx = lambda i, j: j * (n + 1) + i
    faces = []
    for j in range(n):
        for i in range(n):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            if alternate and (i + j) % 2:
                faces += [(a, b, d), (b, c, d)]
            else:
                faces += [(a, b, c), (a, c, d)]
    return verts, faces


def cube(n):
    """The surface of an n x n x n cube, each side an n x n grid: closed, 48-fold symmetric."""
    verts, faces, index = [], [], {}

    def vid(p):
        if p not in index:
            index[p] = len(verts)
            verts.append(p)
        return index[p]

    for axis in range(3):
        for side in (0, n):
            for j in range(n):
                for i in range(n):
                    def pt(u, v):
                        p = [0, 0, 0]
                        p[axis], p[(axis + 1) % 3], p[(axis + 2) % 3] = side, u, v
                        return tuple(p)
                    q = [vid(pt(i, j)), vid(pt(i + 1, j)), vid(pt(i + 1, j + 1)), vid(pt(i, j + 1))]
                    if side == 0:
                        q.reverse()
                    faces += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
    return verts, faces


def octahedron(n):
    """A regular octahedron with each face split into n^2 triangles (closed, symmetric)."""
    verts, faces, index = [], [], {}

    def vid(p):
        if p not in index:
            index[p] = len(verts)
            verts.append(p)
        return index[p]

    for sx in (1, -1):
        for sy in (1, -1):
            for sz in (1, -1):
                corners = [(sx * n, 0, 0), (0, sy * n, 0), (0, 0, sz * n)]
                def at(i, j):  # barycentric (n - i - j, i, j) on this face
                    return tuple(((n - i - j) * corners[0][k] + i * corners[1][k] + j * corners[2][k]) // n
                                 for k in range(3))
                flip = sx * sy * sz < 0
                for i in range(n):
                    for j in range(n - i):
                        tris = [(at(i, j), at(i + 1, j), at(i, j + 1))]
                        if i + j < n - 1:
                            tris.append((at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)))
                        for a, b, c in tris:
                            t = (vid(a), vid(b), vid(c))
                            faces.append((t[0], t[2], t[1]) if flip else t)
    return verts, faces


def cylinder(k, rings):
    """An open cylinder: k-fold rotational symmetry, two border loops."""
    verts = [(round(math.cos(2 * math.pi * i / k), 6), h, round(math.sin(2 * math.pi * i / k), 6))
             for h in range(rings + 1) for i in range(k)]
    faces = []
    for h in range(rings):
        for i in range(k):
            a, b = h * k + i, h * k + (i + 1) % k
            c, d = b + k, a + k
            faces += [(a, d, c), (a, c, b)]
    return verts, faces


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    meshes = {
        "grid_flat_32": grid(32),
        "grid_alternate_24": grid(24, alternate=True),
        "grid_steps_20": grid(20, height=lambda i, j: (i // 4 + j // 4) % 2),
        "grid_pyramid_21": grid(21, height=lambda i, j: 10 - max(abs(i - 10), abs(j - 10))),
        "cube_8": cube(8),
        "cube_5": cube(5),
        "octahedron_9": octahedron(9),
        "cylinder_16x6": cylinder(16, 6),
    }
    for name, (verts, faces) in meshes.items():
        write(os.path.join(out, name + ".obj"), verts, faces)


if __name__ == "__main__":
    main()
