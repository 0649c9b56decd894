#!/usr/bin/env python3
"""treemesh-mpi end to end (ctest mpi_cli, label mpi): `mpirun -n 2 treemesh-mpi mesh` on the
torus writes a .pvtu naming one piece per rank; the pieces read back (meshio) hold the --stats
tet and vertex counts, CellData rank = the piece's rank, PointData gid consistent across the
pieces (one point per id, ids 0 .. V - 1); bad options exit 2, a missing input 4, and nothing is
written then. Skips (77) without meshio.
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
    r = run(mpirun, [cli, "mesh", os.path.join(src, "meshes", "torus.off"), "-o", out, "--stats"])
    assert r.returncode == 0, r.stderr
    stats = json.loads(r.stdout.strip().splitlines()[-1])
    assert stats["ranks"] == 2 and len(stats["tets"]) == 2, stats
    pieces = re.findall(r'<Piece Source="([^"]+)"/>', open(out).read())
    assert pieces == ["torus_0000.vtu", "torus_0001.vtu"], pieces
    tets, by_gid = 0, {}
    for rank, piece in enumerate(pieces):
        m = meshio.read(os.path.join(work, piece))
        cells = m.cells_dict["tetra"]
        assert len(cells) == stats["tets"][rank], (piece, len(cells))
        assert set(m.cell_data["rank"][0].tolist()) == {rank}, piece
        tets += len(cells)
        for g, p in zip(m.point_data["gid"].tolist(), m.points.tolist()):
            assert by_gid.setdefault(g, p) == p, f"gid {g} names two points"
    assert tets == stats["global_tets"], (tets, stats["global_tets"])
    assert sorted(by_gid) == list(range(stats["global_vertices"])), "gids not 0 .. V - 1"
    # Errors: every rank returns the code, rank 0 alone prints, nothing is written.
    bad = os.path.join(work, "bad.pvtu")
    r = run(mpirun, [cli, "mesh", os.path.join(src, "meshes", "torus.off"), "-o", bad,
                     "--min-size", "-1"])
    assert r.returncode == 2, (r.returncode, r.stderr)
    r = run(mpirun, [cli, "mesh", os.path.join(work, "missing.off"), "-o", bad])
    assert r.returncode == 4, (r.returncode, r.stderr)
    assert r.stderr.count("cannot open") == 1, r.stderr
    assert not any(f.startswith("bad") for f in os.listdir(work)), os.listdir(work)
    print(f"ok: {tets} tets in 2 pieces, {len(by_gid)} global ids")


if __name__ == "__main__":
    main()
