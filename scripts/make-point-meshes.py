#!/usr/bin/env python3
"""Generates the bundled point sets in meshes/ (deterministic; standard library only).

clustered2d.xyz: 2000 points, a Gaussian mixture of 4 clusters (sigma 0.002 to 0.05) plus 200
                 uniform points in the unit square: deep, unbalanced quadtrees.
clustered3d.xyz: 5000 points, the same idea in the unit cube (3 clusters + 500 uniform).
"""
import random
import sys
from pathlib import Path


def mixture(rng, dim, n_uniform, clusters):
    pts = [[rng.random() for _ in range(dim)] for _ in range(n_uniform)]
    for centre, sigma, n in clusters:
        for _ in range(n):
            pts.append([min(1.0, max(0.0, c + rng.gauss(0.0, sigma))) for c in centre])
    return pts


def write(path, pts, header):
    with open(path, "w") as f:
        f.write(header)
        for p in pts:
            f.write(" ".join(f"{c:.9f}" for c in p) + "\n")


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent / "meshes")
    rng = random.Random(20261213)
    p2 = mixture(rng, 2, 200, [((0.3, 0.7), 0.05, 600), ((0.72, 0.3), 0.01, 600),
                               ((0.8, 0.8), 0.002, 300), ((0.25, 0.2), 0.03, 300)])
    write(out / "clustered2d.xyz", p2, "# treemesh bundled input: 2000 clustered points in 2D\n"
          "# made by scripts/make-point-meshes.py\n")
    p3 = mixture(rng, 3, 500, [((0.3, 0.6, 0.4), 0.05, 2000), ((0.7, 0.3, 0.7), 0.01, 1500),
                               ((0.8, 0.8, 0.2), 0.003, 1000)])
    write(out / "clustered3d.xyz", p3, "# treemesh bundled input: 5000 clustered points in 3D\n"
          "# made by scripts/make-point-meshes.py\n")


if __name__ == "__main__":
    main()
