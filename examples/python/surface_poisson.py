#!/usr/bin/env python3
"""Mesh a closed surface with named groups and solve Poisson on it with scikit-fem.

The duct (meshes/duct.obj: groups inlet, outlet, wall) with exact boundaries, then
-Laplace(u) = 1 with u = 0 on the inlet and the outlet and the natural condition on the wall.
Prints the mesh, its quality and the solution's range; writes OUT.vtu (+ _boundary.vtu, .pvd)
with the mesh for ParaView.

usage: surface_poisson.py [OUT.vtu]      (needs scikit-fem and meshio)"""
import sys
from pathlib import Path

import numpy as np
import skfem
import treemesh
from skfem.helpers import dot, grad
from skfem.io.meshio import from_meshio

here = Path(__file__).resolve().parent
surface = treemesh.read(here.parents[1] / "meshes" / "duct.obj")
mesh = treemesh.mesh_surface(surface, boundary="exact", min_size=0.0625)
q = mesh.quality()
print(mesh)
print(f"dihedral angles {q['min_angle']:.2f} .. {q['max_angle']:.2f} degrees, groups "
      f"{sorted(mesh.tag_names.values())}")

m = from_meshio(mesh.to_meshio())  # the named groups become m.boundaries
basis = skfem.Basis(m, skfem.ElementTetP1())


@skfem.BilinearForm
def laplace(u, v, _):
    return dot(grad(u), grad(v))


@skfem.LinearForm
def one(v, _):
    return v


ends = np.concatenate([basis.get_dofs("inlet"), basis.get_dofs("outlet")])
u = skfem.solve(*skfem.condense(laplace.assemble(basis), one.assemble(basis), D=ends))
print(f"u in [{u.min():.4f}, {u.max():.4f}], 0 on {len(ends)} inlet/outlet nodes")
assert abs(u[ends]).max() == 0 and u.max() > 0
if len(sys.argv) > 1:
    mesh.write(sys.argv[1])
    print("wrote", sys.argv[1])
