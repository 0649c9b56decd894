"""treemesh.mesh_points in 3D: the grown, snapped box with its six tagged sides, the points as
vertices (TetGen's cavity), a surface as the domain; and the smoothing pass of mesh_surface."""
import numpy as np
import pytest
import treemesh
from conftest import MESHES, cube_surface, tet_volumes


@pytest.fixture(scope="module")
def points():
    return np.random.default_rng(11).random((30, 3))


def test_the_box_domain_has_six_tagged_sides(points):
    m = treemesh.mesh_points(points, margin=0.1)
    assert m.dim == 3 and m.is_conforming() == ""
    assert set(np.unique(m.boundary_tags)) == set(range(6))
    lo, hi = m.points.min(axis=0), m.points.max(axis=0)
    assert np.all(lo <= points.min(axis=0) - 0.09) and np.all(hi >= points.max(axis=0) + 0.09)
    for tag in range(6):  # side `tag` is the plane axis = lo or hi
        axis, value = tag // 2, (lo if tag % 2 == 0 else hi)[tag // 2]
        assert np.all(m.points[m.boundary[m.boundary_tags == tag]][:, :, axis] == value)
    assert abs(tet_volumes(m.points, m.cells).sum() - np.prod(hi - lo)) < 1e-9 * np.prod(hi - lo)


def test_points_as_vertices_makes_every_point_a_vertex(points):
    m = treemesh.mesh_points(points, points_as_vertices=True)
    assert m.is_conforming() == ""
    assert m.stats["inserted"] == len(points)
    for p in points:
        assert np.any(np.all(m.points == p, axis=1))
    assert np.all(tet_volumes(m.points, m.cells) > 0)


def test_a_surface_domain_replaces_the_box():
    v, f, _ = cube_surface(-1.0, 2.0)
    inside = np.random.default_rng(2).random((20, 3))
    m = treemesh.mesh_points(inside, domain=treemesh.Surface(v, f), min_size=0.25)
    assert np.allclose(m.points.min(axis=0), -1, atol=0.26) and m.points.max() <= 2 + 1e-12
    with pytest.raises(treemesh.ParameterError, match="domain must be a treemesh.Surface"):
        treemesh.mesh_points(inside, domain=(v, f))
    with pytest.raises(treemesh.ParameterError, match="for 3D point sets"):
        treemesh.mesh_points(inside[:, :2], points_as_vertices=True)


def test_smoothing_raises_the_smallest_dihedral_angle():
    s = treemesh.read(MESHES / "torus.off")
    plain = treemesh.mesh_surface(s, min_size=0.1)
    smooth = treemesh.mesh_surface(s, min_size=0.1, smooth=True)
    # Smoothing moves vertices; its flips (tet_flips.h) may change the tet count a little, never
    # the vertices or the boundary.
    assert len(smooth.points) == len(plain.points)
    assert len(smooth.boundary) == len(plain.boundary)
    assert abs(len(smooth.cells) - len(plain.cells)) <= 0.01 * len(plain.cells)
    assert smooth.quality()["min_angle"] >= plain.quality()["min_angle"]
    assert smooth.quality()["max_angle"] <= plain.quality()["max_angle"] + 1e-9
