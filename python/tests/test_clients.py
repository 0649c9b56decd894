"""Two real clients: scikit-fem solving Poisson on a treemesh mesh through to_meshio() with
Dirichlet data on named groups, and PyVista rendering a clipped tet mesh off-screen."""
import math

import numpy as np
import pytest
import treemesh
from conftest import MESHES


@pytest.fixture(scope="module")
def duct():
    return treemesh.mesh_surface(treemesh.read(MESHES / "duct.obj"), boundary="exact",
                                 min_size=0.0625)


def test_scikit_fem_solves_laplace_with_dirichlet_data_on_the_named_groups(duct):
    skfem = pytest.importorskip("skfem")
    pytest.importorskip("meshio")
    from skfem.helpers import dot, grad

    from skfem.io.meshio import from_meshio

    mesh = from_meshio(duct.to_meshio())
    assert {"inlet", "outlet", "wall"} <= set(mesh.boundaries)
    basis = skfem.Basis(mesh, skfem.ElementTetP1())

    @skfem.BilinearForm
    def laplace(u, v, _):
        return dot(grad(u), grad(v))

    A = laplace.assemble(basis)
    inlet, outlet = basis.get_dofs("inlet"), basis.get_dofs("outlet")
    u = basis.zeros()
    u[inlet] = 1.0
    u = skfem.solve(*skfem.condense(A, basis.zeros(), x=u, D=np.concatenate([inlet, outlet])))
    # u = 1 on the inlet, 0 on the outlet, natural on the wall: linear along the duct's axis
    # (x rotated 30 degrees about z, then 20 about x: scripts/make-surface-meshes.py), which P1
    # holds exactly when the end faces are flat and exactly tagged (boundary="exact").
    az, ax = math.radians(30), math.radians(20)
    axis = np.array([math.cos(az), math.sin(az) * math.cos(ax), math.sin(az) * math.sin(ax)])
    exact = 1.0 - (duct.points @ axis) / 2.0
    assert np.max(np.abs(u - exact)) < 1e-9


def test_pyvista_renders_a_clipped_mesh_off_screen(duct, tmp_path):
    pv = pytest.importorskip("pyvista")
    grid = duct.to_pyvista()
    assert grid.n_cells == len(duct.cells)
    assert np.allclose(grid.cell_data["min_angle"], duct.cell_data["min_angle"])
    clipped = grid.clip(normal="y", origin=grid.center, crinkle=True)
    assert 0 < clipped.n_cells < grid.n_cells
    png = tmp_path / "clip.png"
    p = pv.Plotter(off_screen=True, window_size=(400, 300))
    p.add_mesh(clipped, scalars="min_angle", show_edges=True)
    p.screenshot(str(png))
    p.close()
    img = pv.read(str(png))
    assert img.dimensions[:2] == (400, 300)
    rgb = np.asarray(img.point_data[img.point_data.keys()[0]])[:, :3].astype(int)
    assert len(np.unique(rgb, axis=0)) > 20  # coloured cells, not a blank picture
