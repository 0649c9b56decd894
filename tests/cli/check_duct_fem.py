#!/usr/bin/env python3
"""End-to-end finite-element check of the exact boundary (docs/fem.md): `treemesh mesh
meshes/duct.obj --boundary exact -o duct.msh`, then -Laplace(u) = 0 with u = 1 on the physical
group `inlet`, u = 0 on `outlet` and the natural condition on `wall`, solved twice: by
`treemesh solve duct.msh --dirichlet inlet=1 --dirichlet outlet=0 -o u.vtu` (u read back by
meshio) and by scikit-fem on the mesh read by meshio. The exact solution is linear along the
duct's axis, which P1 elements hold exactly: the error is round-off only when the inlet and
outlet faces are exactly flat and exactly tagged (with the default boundary it is 2.5e-2 on this
rotated duct). Exit 0 when max |u - u_exact| <= 1e-9 for both; 77 (skipped) without meshio;
the scikit-fem half is skipped (said on stdout) without scikit-fem.

  check_duct_fem.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import math
import subprocess
import sys
from pathlib import Path

try:
    import meshio
    import numpy as np
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)
try:
    import skfem
    from skfem.helpers import dot, grad
except ImportError:
    skfem = None


def exact_solution(points):
    """u_exact: the duct's axis is x rotated 30 degrees about z, then 20 about x
    (scripts/make-surface-meshes.py)."""
    az, ax = math.radians(30), math.radians(20)
    axis = np.array([math.cos(az), math.sin(az) * math.cos(ax), math.sin(az) * math.sin(ax)])
    return 1.0 - (points @ axis) / 2.0


def solve_with_treemesh(cli, msh, work):
    out = work / "duct_u.vtu"
    p = subprocess.run([cli, "solve", str(msh), "--dirichlet", "inlet=1", "--dirichlet",
                        "outlet=0", "-o", str(out), "-q"], capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        return math.inf
    m = meshio.read(out)
    return float(np.max(np.abs(m.point_data["u"] - exact_solution(m.points))))


def solve_with_skfem(m):
    tets = m.cells_dict["tetra"]
    tris = m.cells_dict["triangle"]
    phys = m.cell_data_dict["gmsh:physical"]["triangle"]
    names = {int(v[0]): k for k, v in m.field_data.items() if int(v[1]) == 2}
    mesh = skfem.MeshTet(m.points.T.copy(), tets.T.copy())
    basis = skfem.Basis(mesh, skfem.ElementTetP1())

    @skfem.BilinearForm
    def laplace(u, v, _):
        return dot(grad(u), grad(v))

    A = laplace.assemble(basis)
    nodes = {name: np.unique(tris[phys == tag]) for tag, name in names.items()}
    u = np.zeros(basis.N)
    u[nodes["inlet"]] = 1.0
    fixed = np.concatenate([nodes["inlet"], nodes["outlet"]])
    u = skfem.solve(*skfem.condense(A, np.zeros(basis.N), x=u, D=fixed))
    return float(np.max(np.abs(u - exact_solution(m.points)))), sorted(nodes)


def main():
    cli, src, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    work.mkdir(parents=True, exist_ok=True)
    out = work / "duct.msh"
    p = subprocess.run([cli, "mesh", str(src / "meshes" / "duct.obj"), "--boundary", "exact",
                        "--min-size", "0.0625", "-o", str(out), "-q"], capture_output=True, text=True)
    if p.returncode != 0:
        print(p.stdout, p.stderr)
        return 1
    m = meshio.read(out)
    err = solve_with_treemesh(cli, out, work)
    print(f"duct: {len(m.cells_dict['tetra'])} tets; treemesh solve: max |u - u_exact| = {err:.3e}")
    ok = err <= 1e-9
    if skfem is None:
        print("duct: scikit-fem half skipped (no scikit-fem)")
    else:
        err, groups = solve_with_skfem(m)
        print(f"duct: scikit-fem, groups {groups}: max |u - u_exact| = {err:.3e}")
        ok = ok and err <= 1e-9
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
