#!/usr/bin/env python3
"""Independent check of `treemesh mesh` output with meshio (not our reader): meshes a .poly with
two regions and five boundary markers to .vtu, .msh, .node and .mesh, and verifies counts,
coordinates, regions and markers of every file against the --stats JSON; then runs
../shared/tools/check_mesh.py on the .vtu when that file exists.
meshio 5.3 reads .node/.ele only as TetGen (3D points; it exits on 2D ones), so Triangle's 2D
files are read by the small parser below.
usage: check_mesh_files.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import json
import subprocess
import sys
from pathlib import Path

import meshio
import numpy as np

# A 2.3 x 1.05 rectangle cut at x = 1.1 (segment marker 9) into region 1 and region 2 (area
# bounds 0.01 and 0.1); sides: bottom 1, right 2, top 3, left 4. No input angle below 90.
POLY = """# two regions, five markers
6 2 0 0
1 0 0
2 1.1 0
3 2.3 0
4 2.3 1.05
5 1.1 1.05
6 0 1.05
7 1
1 1 2 1
2 2 3 1
3 3 4 2
4 4 5 3
5 5 6 3
6 6 1 4
7 2 5 9
0
2
1 0.5 0.5 1 0.01
2 1.7 0.5 2 0.1
"""
REGIONS = {1, 2}
MARKERS = {1, 2, 3, 4, 9}


def triangle_files(base):
    """BASE.node / .ele / .edge (Triangle's formats, '#' comments): points, triangles (0-based),
    region per triangle, edges (0-based), marker per edge."""
    def rows(path):
        lines = [ln.split("#")[0].split() for ln in path.read_text().splitlines()]
        lines = [ln for ln in lines if ln]
        n = int(lines[0][0])
        assert len(lines) == n + 1, (path, n, len(lines) - 1)
        return lines[0], lines[1:]
    head, node = rows(base.with_suffix(".node"))
    assert head[1] == "2", head
    first = int(node[0][0])
    pts = np.array([[float(r[1]), float(r[2])] for r in node])
    _, ele = rows(base.with_suffix(".ele"))
    tris = np.array([[int(v) - first for v in r[1:4]] for r in ele])
    region = np.array([int(r[4]) for r in ele])
    _, edge = rows(base.with_suffix(".edge"))
    edges = np.array([[int(v) - first for v in r[1:3]] for r in edge])
    marker = np.array([int(r[3]) for r in edge])
    return pts, tris, region, edges, marker


def blocks(m, cell_type, key):
    """All cells of cell_type in m and their cell data `key`, concatenated over blocks."""
    data = [c.data for c in m.cells if c.type == cell_type]
    vals = [v for c, v in zip(m.cells, m.cell_data[key]) if c.type == cell_type]
    return np.concatenate(data), np.concatenate(vals)


def main():
    cli, src, work = sys.argv[1], Path(sys.argv[2]).resolve(), Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    poly = work / "regions.poly"
    poly.write_text(POLY)
    read = {}
    for ext in (".vtu", ".msh", ".node", ".mesh"):
        out, stats = work / ("regions" + ext), work / ("regions" + ext + ".json")
        subprocess.run([cli, "mesh", str(poly), "-o", str(out), "--stats", str(stats),
                        "--quiet"], check=True)
        s = json.loads(stats.read_text())
        assert s["is_conforming"] and s["respects_input"], s
        assert s["quality"]["min_angle"] >= 30, s["quality"]
        if ext == ".vtu":
            m = meshio.read(out)
            tris, region = blocks(m, "triangle", "region")
            b = meshio.read(str(out)[: -len(".vtu")] + "_boundary.vtu")
            assert len(b.points) == len(m.points)  # same numbering
            edges, marker = blocks(b, "line", "marker")
            pts = m.points[:, :2]
            assert np.all(m.points[:, 2] == 0)
        elif ext == ".msh":
            m = meshio.read(out)
            assert "gmsh:physical" in m.cell_data, m.cell_data.keys()
            tris, phys = blocks(m, "triangle", "gmsh:physical")
            edges, phys_e = blocks(m, "line", "gmsh:physical")
            region, marker = phys - 1, phys_e - 1  # physical tag = id + 1 (mesh_file.h)
            pts = m.points[:, :2]
        elif ext == ".node":
            pts, tris, region, edges, marker = triangle_files(out)
        else:
            m = meshio.read(out)
            tris, region = blocks(m, "triangle", "medit:ref")
            edges, marker = blocks(m, "line", "medit:ref")
            pts = m.points[:, :2]
        assert len(pts) == s["vertices"], (ext, len(pts), s["vertices"])
        assert len(tris) == s["triangles"], (ext, len(tris), s["triangles"])
        assert len(edges) == s["boundary_edges"], (ext, len(edges), s["boundary_edges"])
        assert set(region.tolist()) == REGIONS, (ext, set(region.tolist()))
        assert set(marker.tolist()) == MARKERS, (ext, set(marker.tolist()))
        # Regions by geometry: the centroid's side of x = 1.1.
        cx = pts[tris].mean(axis=1)[:, 0]
        assert np.array_equal(region, np.where(cx < 1.1, 1, 2)), ext
        # Counter-clockwise triangles covering the rectangle exactly.
        a, b_, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
        area = 0.5 * ((b_ - a)[:, 0] * (c - a)[:, 1] - (b_ - a)[:, 1] * (c - a)[:, 0])
        assert area.min() > 0 and abs(area.sum() - 2.3 * 1.05) < 1e-12, (ext, area.sum())
        read[ext] = (pts, tris)
        print(f"regions{ext}: {len(pts)} points, {len(tris)} triangles, {len(edges)} boundary "
              f"edges, regions {sorted(REGIONS)}, markers {sorted(MARKERS)}: ok")
    # Every format holds the same mesh (the text formats round-trip coordinates exactly; meshio
    # keeps the .msh element blocks, grouped by region, so triangles compare as a set).
    def rows(t):
        return t[np.lexsort(t.T[::-1])]
    for ext, (pts, tris) in read.items():
        assert np.array_equal(pts, read[".vtu"][0]), ext
        assert np.array_equal(rows(tris), rows(read[".vtu"][1])), ext

    checker = src.parent / "shared" / "tools" / "check_mesh.py"
    if not checker.exists():
        print(f"{checker} not found: independent validity check skipped")
        return 0
    s = json.loads((work / "regions.vtu.json").read_text())
    r = subprocess.run([sys.executable, str(checker), str(work / "regions.vtu"), "--json",
                        "--min-angle", "30"], capture_output=True, text=True)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    rep = json.loads(r.stdout)
    assert rep["points"] == s["vertices"] and rep["elements"] == s["triangles"], rep
    assert abs(rep["min_angle_deg"] - s["quality"]["min_angle"]) < 1e-6, rep
    print(f"check_mesh.py regions.vtu: ok (min angle {rep['min_angle_deg']:.2f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
