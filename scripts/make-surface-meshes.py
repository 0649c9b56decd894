#!/usr/bin/env python3
"""Generates the bundled closed surfaces in meshes/ (deterministic; standard library only).

torus.off:   a torus, major radius 1, minor radius 0.35, 64 x 24 quads split into 3072 triangles,
             outward oriented.
bracket.off: a mechanical part: a 2 x 1 x 0.5 block with a through hole of radius 0.3 (32-gon),
             built as a closed, outward-oriented triangle surface (sharp edges: fidelity test).
duct.obj:    a 2 x 1 x 1 box rotated 30 degrees about z and 20 about x, OBJ groups inlet, outlet
             and wall: the exact-boundary case (docs/mesh3d.md).
"""
import math
import sys
from pathlib import Path


def write_off(path, verts, tris, comment):
    with open(path, "w") as f:
        f.write("OFF\n# %s\n%d %d 0\n" % (comment, len(verts), len(tris)))
        for v in verts:
            f.write("%.9g %.9g %.9g\n" % v)
        for t in tris:
            f.write("3 %d %d %d\n" % t)


def torus(R=1.0, r=0.35, nu=64, nv=24):
    verts, tris = [], []
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            verts.append(((R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u),
                          r * math.sin(v)))
    idx = lambda i, j: (i % nu) * nv + (j % nv)
    for i in range(nu):
        for j in range(nv):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            tris += [(a, b, c), (a, c, d)]
    return verts, tris


def bracket(lx=2.0, ly=1.0, lz=0.5, hole=0.3, n=32):
    """A box [0,lx]x[0,ly]x[0,lz] with a vertical cylindrical hole at the centre."""
    cx, cy = lx / 2, ly / 2
    verts, tris = [], []
    # Ring of the hole at z = 0 and z = lz, and the outer square's boundary sampled with the same
    # angular parameter so that top and bottom faces triangulate as a ring of quads.
    def outer(t):  # point on the rectangle boundary in direction angle t from the centre
        dx, dy = math.cos(t), math.sin(t)
        s = min(abs(cx / dx) if dx else 1e9, abs(cy / dy) if dy else 1e9)
        return cx + s * dx, cy + s * dy
    angles = [2 * math.pi * k / n for k in range(n)]
    # Add the 4 rectangle corners to the outer ring, in angular order.
    corner_angles = [math.atan2(y - cy, x - cx) % (2 * math.pi) for x, y in ((lx, ly), (0, ly), (0, 0), (lx, 0))]
    ring = sorted(set(angles) | set(corner_angles))
    ho, hi_ = [], []
    for z in (0.0, lz):
        base = len(verts)
        for t in ring:
            verts.append((*outer(t), z))
        ho.append(base)
        base = len(verts)
        for t in ring:
            verts.append((cx + hole * math.cos(t), cy + hole * math.sin(t), z))
        hi_.append(base)
    m = len(ring)
    for k in range(m):
        k1 = (k + 1) % m
        ob, ib, ot, it = ho[0], hi_[0], ho[1], hi_[1]
        # bottom (normal -z): outer k, inner k, inner k1, outer k1 -> clockwise seen from above
        tris += [(ob + k, ib + k, ib + k1), (ob + k, ib + k1, ob + k1)]
        # top (normal +z)
        tris += [(ot + k, ot + k1, it + k1), (ot + k, it + k1, it + k)]
        # outer wall (normal outward)
        tris += [(ob + k, ob + k1, ot + k1), (ob + k, ot + k1, ot + k)]
        # hole wall (normal towards the hole axis)
        tris += [(ib + k, it + k, it + k1), (ib + k, it + k1, ib + k1)]
    return verts, tris


def duct(lx=2.0, ly=1.0, lz=1.0, about_z=30.0, about_x=20.0):
    """A lx x ly x lz box rotated about z then x, as OBJ groups inlet (x = 0), outlet (x = lx)
    and wall, two triangles per side: the exact-boundary case of docs/mesh3d.md."""
    az, ax = math.radians(about_z), math.radians(about_x)

    def rot(p):
        x, y, z = p
        x, y = x * math.cos(az) - y * math.sin(az), x * math.sin(az) + y * math.cos(az)
        y, z = y * math.cos(ax) - z * math.sin(ax), y * math.sin(ax) + z * math.cos(ax)
        return (x, y, z)

    verts = [rot((lx * (i & 1), ly * ((i >> 1) & 1), lz * (i >> 2))) for i in range(8)]
    quads = {"inlet": [(0, 4, 6, 2)], "outlet": [(1, 3, 7, 5)],
             "wall": [(0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1), (4, 5, 7, 6)]}
    groups = {g: [t for a, b, c, d in qs for t in ((a, b, c), (a, c, d))] for g, qs in quads.items()}
    return verts, groups


def write_obj(path, verts, groups, comment):
    with open(path, "w") as f:
        f.write("# %s\n" % comment)
        for v in verts:
            f.write("v %.17g %.17g %.17g\n" % v)
        for g, tris in groups.items():
            f.write("g %s\n" % g)
            for t in tris:
                f.write("f %d %d %d\n" % tuple(i + 1 for i in t))


def main():
    out = Path(__file__).resolve().parent.parent / "meshes"
    v, t = torus()
    write_off(out / "torus.off", v, t, "torus R=1 r=0.35, scripts/make-surface-meshes.py")
    v, t = bracket()
    write_off(out / "bracket.off", v, t, "block 2x1x0.5 with a hole r=0.3, scripts/make-surface-meshes.py")
    v, g = duct()
    write_obj(out / "duct.obj", v, g, "duct 2x1x1 rotated 30 deg about z and 20 about x, groups inlet/outlet/wall, "
              "scripts/make-surface-meshes.py")
    return 0


if __name__ == "__main__":
    sys.exit(main())
