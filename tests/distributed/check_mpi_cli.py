#!/usr/bin/env python3
"""treemesh-mpi end to end (ctest mpi_cli, label mpi): `mpirun -n 2 treemesh-mpi mesh` on the
torus with --gather writes a .pvtu naming one binary piece per rank (and a boundary .pvtu and a
.pvd); the pieces read back (meshio) hold the --stats tet and vertex counts, the serial .vtu's
CellData (region, min_angle, max_angle, quality), CellData rank = the piece's rank, PointData gid
consistent across the pieces (one point per id, ids 0 .. V - 1), boundary pieces with CellData
marker; the gathered .msh holds the pieces' tets (as sorted coordinates) and boundary facets and
passes ../shared/tools/check_mesh.py within the default preset's dihedral bounds (when
present); bad options exit 2, a missing input 4, and nothing is written then. Skips (77) without meshio.
usage: check_mpi_cli.py MPIRUN TREEMESH_MPI SOURCE_DIR WORK_DIR"""
import json
import os
import re
import shutil
import subprocess
import sys

try:
    import meshio
    import numpy as np
except ImportError:
    print("meshio not installed: skipped")
    sys.exit(77)


def run(mpirun, args, ranks=2):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    return subprocess.run([mpirun, "-n", str(ranks), "--oversubscribe", *args], env=env,
                          capture_output=True, text=True, timeout=300)


def main():
    mpirun, cli, src, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    out = os.path.join(work, "torus.pvtu")
    gathered = os.path.join(work, "whole.msh")
    r = run(mpirun, [cli, "mesh", os.path.join(src, "meshes", "torus.off"), "-o", out, "--stats",
                     "--gather", gathered])
    assert r.returncode == 0, r.stderr
    stats = json.loads(r.stdout.strip().splitlines()[-1])
    assert stats["ranks"] == 2 and len(stats["tets"]) == 2, stats
    pieces = re.findall(r'<Piece Source="([^"]+)"/>', open(out).read())
    assert pieces == ["torus_0000.vtu", "torus_0001.vtu"], pieces
    head = open(os.path.join(work, pieces[0]), "rb").read(4096)
    assert b'format="appended"' in head and b'format="ascii"' not in head, "not binary"
    bpieces = re.findall(r'<Piece Source="([^"]+)"/>',
                         open(os.path.join(work, "torus_boundary.pvtu")).read())
    assert bpieces == ["torus_0000_boundary.vtu", "torus_0001_boundary.vtu"], bpieces
    assert os.path.exists(os.path.join(work, "torus.pvd"))

    def rows(pts, cells):  # each cell as its sorted vertex coordinates, rows sorted
        c = np.sort(pts[cells].reshape(len(cells), -1, 3).view([("", float)] * 3), axis=1)
        c = c.view(float).reshape(len(cells), -1)
        return c[np.lexsort(c.T[::-1])]

    tets, by_gid, all_tets, all_facets, markers = 0, {}, [], [], 0
    for rank, piece in enumerate(pieces):
        m = meshio.read(os.path.join(work, piece))
        cells = m.cells_dict["tetra"]
        assert len(cells) == stats["tets"][rank], (piece, len(cells))
        assert set(m.cell_data["rank"][0].tolist()) == {rank}, piece
        for name in ("region", "min_angle", "max_angle", "quality"):
            assert len(m.cell_data[name][0]) == len(cells), (piece, name)
        all_tets.append(rows(m.points, cells))
        b = meshio.read(os.path.join(work, bpieces[rank]))
        all_facets.append(rows(b.points, b.cells_dict["triangle"]))
        markers += len(b.cell_data["marker"][0])
        tets += len(cells)
        for g, p in zip(m.point_data["gid"].tolist(), m.points.tolist()):
            assert by_gid.setdefault(g, p) == p, f"gid {g} names two points"
    assert tets == stats["global_tets"], (tets, stats["global_tets"])
    assert sorted(by_gid) == list(range(stats["global_vertices"])), "gids not 0 .. V - 1"
    assert markers == stats["global_boundary_facets"], (markers, stats["global_boundary_facets"])
    # The gathered mesh: the pieces' tets and facets, one vertex per global id, valid.
    g = meshio.read(gathered)
    assert len(g.points) == stats["global_vertices"], len(g.points)
    union = np.concatenate(all_tets)
    assert np.array_equal(rows(g.points, g.cells_dict["tetra"]), union[np.lexsort(union.T[::-1])])
    union = np.concatenate(all_facets)
    assert np.array_equal(rows(g.points, g.cells_dict["triangle"]),
                          union[np.lexsort(union.T[::-1])])
    checker = os.path.join(src, "..", "shared", "tools", "check_mesh.py")
    if os.path.exists(checker):
        # The bounds of the default preset (stuffing.h kMinDihedralSafe), as for the serial mesh.
        c = subprocess.run([sys.executable, checker, gathered, "--json", "--min-angle", "9.3171",
                            "--max-angle", "161.6432"], capture_output=True, text=True)
        assert c.returncode == 0, (c.stdout, c.stderr)
        rep = json.loads(c.stdout)
        assert rep["elements"] == stats["global_tets"], rep
    else:
        print(f"{checker} not found: independent validity check skipped")
    # Errors: every rank returns the code, rank 0 alone prints, nothing is written.
    bad = os.path.join(work, "bad.pvtu")
    r = run(mpirun, [cli, "mesh", os.path.join(src, "meshes", "torus.off"), "-o", bad,
                     "--min-size", "-1"])
    assert r.returncode == 2, (r.returncode, r.stderr)
    r = run(mpirun, [cli, "mesh", os.path.join(src, "meshes", "torus.off")])
    assert r.returncode == 2 and "nothing to write" in r.stderr, (r.returncode, r.stderr)
    r = run(mpirun, [cli, "mesh", os.path.join(src, "meshes", "torus.off"), "-o", bad,
                     "--gather", os.path.join(work, "bad.vtu")])  # both would write bad.pvd
    assert r.returncode == 2 and "bad.pvd" in r.stderr, (r.returncode, r.stderr)
    r = run(mpirun, [cli, "mesh", os.path.join(work, "missing.off"), "-o", bad])
    assert r.returncode == 4, (r.returncode, r.stderr)
    assert r.stderr.count("cannot open") == 1, r.stderr
    assert not any(f.startswith("bad") for f in os.listdir(work)), os.listdir(work)
    print(f"ok: {tets} tets in 2 pieces, {len(by_gid)} global ids, {markers} boundary facets, "
          "gathered .msh the same")


if __name__ == "__main__":
    main()
