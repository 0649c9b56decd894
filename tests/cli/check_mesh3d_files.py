#!/usr/bin/env python3
"""Independent check of the binary 3D outputs of `treemesh mesh` with meshio (not our reader):
meshes/torus.off to .vtu (raw appended binary, the default), .vtu --compress (zlib through VTK),
.msh (binary MSH 4.1, the default) and .msh --msh-ascii. Each file must say what it is in its
header, hold the --stats counts, and give the same points and tetrahedra as the others; our own
reader (`treemesh quality`) must read it back as a conforming mesh, and
../shared/tools/check_mesh.py must pass it when that file exists.
usage: check_mesh3d_files.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import json
import subprocess
import sys
from pathlib import Path

import meshio
import numpy as np

CASES = [  # output name, extra flags, bytes its header must hold, bytes it must not
    ("raw.vtu", [], [b'header_type="UInt64"', b'encoding="raw"'], [b"compressor"]),
    ("zlib.vtu", ["--compress"], [b'compressor="vtkZLibDataCompressor"'], []),
    ("bin.msh", [], [b"$MeshFormat\n4.1 1 8\n\x01\x00\x00\x00\n$EndMeshFormat"], []),
    ("text.msh", ["--msh-ascii"], [b"$MeshFormat\n4.1 0 8\n$EndMeshFormat"], []),
]


def tets_and_boundary(path):
    m = meshio.read(path)
    tets = np.concatenate([c.data for c in m.cells if c.type == "tetra"])
    if path.suffix == ".vtu":
        b = meshio.read(str(path)[: -len(".vtu")] + "_boundary.vtu")
        assert len(b.points) == len(m.points), path  # the same numbering
        tris = np.concatenate([c.data for c in b.cells if c.type == "triangle"])
    else:
        tris = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
    return m.points, tets, tris


def main():
    cli, src, work = sys.argv[1], Path(sys.argv[2]).resolve(), Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    checker = src.parent / "shared" / "tools" / "check_mesh.py"
    read = {}
    for name, flags, must, must_not in CASES:
        out, stats = work / name, work / (name + ".json")
        subprocess.run([cli, "mesh", str(src / "meshes" / "torus.off"), "-o", str(out),
                        "--stats", str(stats), "--quiet"] + flags, check=True)
        s = json.loads(stats.read_text())
        assert s["is_conforming"], s
        head = out.read_bytes()[:4096]
        for b in must:
            assert b in head, (name, b, head[:300])
        for b in must_not:
            assert b not in head, (name, b)
        pts, tets, tris = tets_and_boundary(out)
        assert len(pts) == s["vertices"] and len(tets) == s["tetrahedra"], (name, s)
        assert len(tris) == s["boundary_triangles"], (name, len(tris), s["boundary_triangles"])
        # Positive tetrahedra filling the volume the boundary encloses.
        a, b_, c, d = (pts[tets[:, k]] for k in range(4))
        vol = np.einsum("ij,ij->i", b_ - a, np.cross(c - a, d - a)) / 6
        p, q, r = (pts[tris[:, k]] for k in range(3))
        enclosed = np.einsum("ij,ij->i", p, np.cross(q, r)).sum() / 6
        assert vol.min() > 0 and abs(vol.sum() - enclosed) < 1e-9 * abs(enclosed), name
        read[name] = (pts, tets)
        # Our reader reads it back.
        q_json = work / (name + ".quality.json")
        subprocess.run([cli, "quality", str(out), "--json", str(q_json)], check=True,
                       capture_output=True)
        qj = json.loads(q_json.read_text())
        assert qj["is_conforming"] and qj["boundary_facets"] == s["boundary_triangles"], qj
        if checker.exists():
            res = subprocess.run([sys.executable, str(checker), str(out), "--json"],
                                 capture_output=True, text=True)
            assert res.returncode == 0, (name, res.returncode, res.stdout, res.stderr)
            rep = json.loads(res.stdout)
            assert rep["points"] == s["vertices"] and rep["elements"] == s["tetrahedra"], rep
        print(f"{name}: {len(pts)} points, {len(tets)} tets, {len(tris)} boundary triangles: ok")
    # The same mesh in every file (meshio keeps the .msh blocks, grouped by region).
    def rows(t):
        return t[np.lexsort(t.T[::-1])]
    first = read["raw.vtu"]
    for name, (pts, tets) in read.items():
        assert np.array_equal(pts, first[0]), name
        assert np.array_equal(rows(tets), rows(first[1])), name
    if not checker.exists():
        print(f"{checker} not found: independent validity check skipped")
    return 0


if __name__ == "__main__":
    sys.exit(main())
