"""Shared fixtures: where the repository, the CLI and the corpus are, and mesh checks."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

SOURCE = pathlib.Path(os.environ.get("PMTOK_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
DATA = SOURCE / "data"
CORPUS = SOURCE.parent / "shared" / "corpus"
CLI = os.environ.get("PMTOK_CLI", str(SOURCE / "build" / "pmtok"))


@pytest.fixture(scope="session")
def cli():
    if not os.path.exists(CLI):
        pytest.skip(f"the pmtok command is not built ({CLI})")
    return CLI


def run_cli(*args, check=True):
    return subprocess.run([CLI, *map(str, args)], capture_output=True, check=check)


def corpus_meshes():
    folder = CORPUS / "dev"
    if not folder.is_dir():
        pytest.skip("../shared/corpus/dev is absent")
    return sorted(folder.rglob("*.obj"))


def faces_over_positions(vertices, faces):
    """The mesh as a set of oriented faces over positions, each rotated to start at its least corner."""
    out = set()
    for f in np.asarray(faces):
        corners = [tuple(int(c) for c in vertices[i]) for i in f]
        k = corners.index(min(corners))
        out.add(tuple(corners[k:] + corners[:k]))
    return out


def is_oriented_manifold(vertices, faces):
    """Unique positions, no degenerate face, every directed edge once, at most two faces per edge, and
    the faces around every vertex one fan (connected through shared edges)."""
    vertices, faces = np.asarray(vertices), np.asarray(faces)
    if len({tuple(v) for v in vertices.tolist()}) != len(vertices):
        return False
    directed = set()
    around = {}
    for fi, (a, b, c) in enumerate(faces.tolist()):
        if len({a, b, c}) != 3:
            return False
        for x, y in ((a, b), (b, c), (c, a)):
            if (x, y) in directed:
                return False
            directed.add((x, y))
        for v in (a, b, c):
            around.setdefault(v, []).append(fi)
    for v, fs in around.items():
        # Faces around v are joined when they share an edge at v.
        others = {fi: {u for u in faces[fi].tolist() if u != v} for fi in fs}
        seen, stack = {fs[0]}, [fs[0]]
        while stack:
            fi = stack.pop()
            for fj in fs:
                if fj not in seen and others[fi] & others[fj]:
                    seen.add(fj)
                    stack.append(fj)
        if len(seen) != len(fs):
            return False
    return True


def grid_mesh(n):
    """An n x n grid of squares, two triangles each: many equal costs."""
    xs, ys = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    vertices = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1).astype(float)
    faces = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = i * (n + 1) + j, (i + 1) * (n + 1) + j, (i + 1) * (n + 1) + j + 1, i * (n + 1) + j + 1
            faces += [(a, b, c), (a, c, d)]
    return vertices, np.array(faces)


def torus(major, minor, R=1.0, r=0.35):
    u, v = np.meshgrid(np.arange(major), np.arange(minor), indexing="ij")
    th, ph = 2 * np.pi * u.ravel() / major, 2 * np.pi * v.ravel() / minor
    vertices = np.stack([(R + r * np.cos(ph)) * np.cos(th), r * np.sin(ph), (R + r * np.cos(ph)) * np.sin(th)], 1)
    faces = []
    for i in range(major):
        for j in range(minor):
            a, b = i * minor + j, ((i + 1) % major) * minor + j
            c, d = ((i + 1) % major) * minor + (j + 1) % minor, i * minor + (j + 1) % minor
            faces += [(a, b, c), (a, c, d)]
    return vertices, np.array(faces)
