#!/usr/bin/env python3
"""End-to-end finite-element check of the exact boundary (docs/fem.md): `treemesh mesh
meshes/duct.obj --boundary exact -o duct.msh`, read by meshio into scikit-fem, -Laplace(u) = 0
with u = 1 on the physical group `inlet`, u = 0 on `outlet` and the natural condition on `wall`.
The exact solution is linear along the duct's axis, which P1 elements hold exactly: the error
is round-off only when the inlet and outlet faces are exactly flat and exactly tagged (with the
default boundary it is 2.5e-2 on this rotated duct). Exit 0 when max |u - u_exact| <= 1e-9;
77 (skipped) without meshio or scikit-fem.

  check_duct_fem.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import math
import subprocess
import sys
from pathlib import Path

try:
    import meshio
    import numpy as np
    import skfem
    from skfem.helpers import dot, grad
except ImportError as e:
    print(f"skipped: {e}")
    sys.exit(77)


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
    # The duct's axis: x rotated 30 degrees about z, then 20 about x (scripts/make-surface-meshes.py).
    az, ax = math.radians(30), math.radians(20)
    axis = np.array([math.cos(az), math.sin(az) * math.cos(ax), math.sin(az) * math.sin(ax)])
    exact = 1.0 - (m.points @ axis) / 2.0
    err = float(np.max(np.abs(u - exact)))
    print(f"duct: {len(tets)} tets, groups {sorted(nodes)}, max |u - u_exact| = {err:.3e}")
    return 0 if err <= 1e-9 else 1


if __name__ == "__main__":
    sys.exit(main())
