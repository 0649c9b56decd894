#!/usr/bin/env python3
"""Mesh a planar straight-line graph (a plate with a hole and two materials) and plot it with
matplotlib: triangles coloured by region, boundary edges drawn by marker.

usage: pslg_plot.py [OUT.png]      (needs matplotlib)"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import treemesh  # noqa: E402

# A 4 x 2 plate split at x = 2 into two regions, a square hole in the left one.
vertices = np.array([[0, 0], [2, 0], [4, 0], [4, 2], [2, 2], [0, 2],
                     [0.6, 0.6], [1.4, 0.6], [1.4, 1.4], [0.6, 1.4]], dtype=float)
segments = np.array([[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4],
                     [6, 7], [7, 8], [8, 9], [9, 6]])
markers = np.array([1, 1, 2, 3, 3, 4, 5, 6, 6, 6, 6])
regions = np.array([[0.3, 0.3, 1, -1], [3, 1, 2, 0.02]])  # region 2 with area bound 0.02
mesh = treemesh.mesh_pslg(vertices, segments, holes=[[1, 1]], regions=regions,
                          segment_markers=markers)
q = mesh.quality()
print(mesh)
print(f"angles {q['min_angle']:.2f} .. {q['max_angle']:.2f} degrees")

fig, ax = plt.subplots(figsize=(8, 4.5))
ax.tripcolor(mesh.points[:, 0], mesh.points[:, 1], mesh.cells, facecolors=mesh.cell_data["region"],
             edgecolors="k", linewidth=0.2, cmap="Pastel1")
for tag in np.unique(mesh.boundary_tags):
    for a, b in mesh.boundary[mesh.boundary_tags == tag]:
        ax.plot(*mesh.points[[a, b]].T, color=plt.cm.tab10(tag % 10), linewidth=2)
ax.set_aspect("equal")
ax.set_title(f"{len(mesh.cells)} triangles, smallest angle {q['min_angle']:.1f} degrees")
out = sys.argv[1] if len(sys.argv) > 1 else "pslg.png"
fig.savefig(out, dpi=100)
print("wrote", out)
