#!/usr/bin/env python3
"""Independent check of `treemesh tree` output with meshio (not VTK): runs the CLI on a 2D and a
3D input and verifies cell types, counts and CellData against the --stats JSON.
usage: check_tree_vtu.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import json
import subprocess
import sys
from pathlib import Path

import meshio


def main():
    cli, src, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    for name, cell_type, balance in (("clustered2d.xyz", "quad", "face"),
                                     ("clustered3d.xyz", "hexahedron", "face_edge")):
        out, stats = work / (name + ".vtu"), work / (name + ".json")
        subprocess.run([cli, "tree", str(src / "meshes" / name), "-o", str(out), "--balance",
                        balance, "--stats", str(stats), "--quiet"], check=True)
        s = json.loads(stats.read_text())
        m = meshio.read(out)
        assert [c.type for c in m.cells] == [cell_type], m.cells
        cells = m.cells[0].data
        assert len(cells) == s["leaves"], (len(cells), s["leaves"])
        level = m.cell_data["level"][0]
        count = m.cell_data["point_count"][0]
        assert int(level.max()) == s["depth"] and int(count.sum()) == s["points"]
        # Every cell is an axis-aligned square/cube of side root_side / 2^level.
        pts = m.points[:, : s["dim"]]
        for c, lv in zip(cells, level):
            ext = pts[c].max(axis=0) - pts[c].min(axis=0)
            side = s["root_side"] / 2.0 ** int(lv)
            assert all(abs(e - side) <= 1e-12 * s["root_side"] for e in ext), (ext, side)
        p = meshio.read(str(out)[: -len(".vtu")] + "_points.vtu")
        assert len(p.points) == s["points"], (len(p.points), s["points"])
        print(f"{name}: {len(cells)} {cell_type} cells, {len(p.points)} points: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
