"""Shared fixtures of the Python tests: the checkout, the bundled meshes, small inputs made in
code, and the CLI (TREEMESH_CLI, else build/apps/treemesh) for comparing messages."""
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
MESHES = ROOT / "meshes"


def cube_surface(lo=0.0, hi=1.0):
    """The closed, outward-oriented surface of the cube [lo, hi]^3: 8 vertices, 12 triangles,
    faces grouped by side (0 xmin, 1 xmax, 2 ymin, 3 ymax, 4 zmin, 5 zmax)."""
    v = np.array([[x, y, z] for z in (lo, hi) for y in (lo, hi) for x in (lo, hi)], dtype=float)
    quads = [((0, 4, 6, 2), 0), ((1, 3, 7, 5), 1), ((0, 1, 5, 4), 2), ((2, 6, 7, 3), 3),
             ((0, 2, 3, 1), 4), ((4, 5, 7, 6), 5)]
    faces, groups = [], []
    for (a, b, c, d), g in quads:
        faces += [(a, b, c), (a, c, d)]
        groups += [g, g]
    return v, np.array(faces), np.array(groups)


def tet_volumes(points, cells):
    p = points[cells]
    return np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0]) / 6


def tri_areas(points, cells):
    p = points[cells]
    a, b = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    return (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]) / 2


def cli():
    """The treemesh CLI, or None."""
    c = os.environ.get("TREEMESH_CLI") or str(ROOT / "build" / "apps" / "treemesh")
    return c if os.access(c, os.X_OK) else shutil.which("treemesh")


@pytest.fixture
def square_with_hole():
    """The square [0, 4]^2 (markers 1..4 on its sides) with the hole [1, 2]^2 (marker 5)."""
    v = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [1, 1], [2, 1], [2, 2], [1, 2]], dtype=float)
    s = np.array([[0, 1], [1, 2], [2, 3], [3, 0], [4, 5], [5, 6], [6, 7], [7, 4]])
    markers = np.array([1, 2, 3, 4, 5, 5, 5, 5])
    return v, s, markers, np.array([[1.5, 1.5]])
