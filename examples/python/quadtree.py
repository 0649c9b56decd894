#!/usr/bin/env python3
"""Build the quadtree of a clustered point set, balance it (2:1, face contacts: the lecture's
definition), walk a leaf's neighbours and draw the tree with matplotlib.

usage: quadtree.py [OUT.png]      (needs matplotlib)"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402
import treemesh  # noqa: E402

rng = np.random.default_rng(7)
points = np.vstack([rng.normal((0.3, 0.7), 0.01, (150, 2)), rng.random((50, 2))])
tree = treemesh.Tree(points, capacity=1)
before = tree.leaf_count
stats = tree.balance("face")
assert tree.is_valid() == "" and tree.is_balanced("face") == ""
print(f"{tree}: {before} leaves before balancing, {stats['splits']} splits")

leaves = tree.leaves()
leaf = tree.locate(points[0])
print(f"leaf {leaf} at level {tree.node(leaf)['level']}: face neighbours",
      {d: tree.node(n)["level"] for d, n in tree.neighbours(leaf).items()})

fig, ax = plt.subplots(figsize=(6, 6))
cells = [Rectangle(lo, s, s) for lo, s in zip(leaves["lo"], leaves["side"])]
pc = PatchCollection(cells, cmap="viridis", edgecolor="k", linewidth=0.3)
pc.set_array(leaves["level"])
ax.add_collection(pc)
ax.plot(points[:, 0], points[:, 1], ".", color="crimson", markersize=2)
ax.set_xlim(tree.origin[0], tree.origin[0] + tree.side)
ax.set_ylim(tree.origin[1], tree.origin[1] + tree.side)
ax.set_aspect("equal")
fig.colorbar(pc, ax=ax, label="level")
out = sys.argv[1] if len(sys.argv) > 1 else "quadtree.png"
fig.savefig(out, dpi=100)
print("wrote", out)
