"""treemesh.mesh_pslg and the 2D side of mesh_points: the domain exactly, the input kept, the
angle targets, markers and regions, and the errors."""
import subprocess

import numpy as np
import pytest
import treemesh
from conftest import MESHES, cli, tri_areas


def test_square_with_hole_covers_the_domain_and_keeps_the_markers(square_with_hole):
    v, s, markers, holes = square_with_hole
    m = treemesh.mesh_pslg(v, s, holes=holes, segment_markers=markers)
    assert m.dim == 2 and m.cells.shape[1] == 3
    a = tri_areas(m.points, m.cells)
    assert np.all(a > 0)
    assert abs(a.sum() - 15.0) < 1e-12
    assert m.is_conforming() == ""
    assert set(np.unique(m.boundary_tags)) == {1, 2, 3, 4, 5}
    # Every input vertex is a mesh vertex.
    for p in v:
        assert np.any(np.all(m.points == p, axis=1))
    assert m.quality()["min_angle"] >= 30 - 1e-9  # right angles only in the input


def test_max_size_bounds_every_edge(square_with_hole):
    v, s, markers, holes = square_with_hole
    m = treemesh.mesh_pslg(v, s, holes=holes, max_size=0.25)
    e = np.concatenate([m.cells[:, [0, 1]], m.cells[:, [1, 2]], m.cells[:, [2, 0]]])
    lengths = np.linalg.norm(m.points[e[:, 0]] - m.points[e[:, 1]], axis=1)
    assert lengths.max() <= 0.25 * np.sqrt(2) + 1e-12  # a cell's diagonal at most


def test_regions_get_their_attribute_and_area_bound():
    v = np.array([[0, 0], [2, 0], [2, 1], [0, 1], [1, 0], [1, 1]], dtype=float)
    s = np.array([[0, 4], [4, 1], [1, 2], [2, 5], [5, 3], [3, 0], [4, 5]])
    regions = np.array([[0.5, 0.5, 7, 0.01], [1.5, 0.5, 9, -1]])
    m = treemesh.mesh_pslg(v, s, regions=regions)
    centres = m.points[m.cells].mean(axis=1)
    region = m.cell_data["region"]
    assert np.all(region[centres[:, 0] < 1] == 7) and np.all(region[centres[:, 0] > 1] == 9)
    a = tri_areas(m.points, m.cells)
    assert a[region == 7].max() <= 0.01 + 1e-12
    assert a[region == 9].max() > 0.01


def test_octilinear_integer_input_is_meshed_exactly_with_45_and_90_degrees():
    p = treemesh.read(MESHES / "octilinear.poly")
    assert isinstance(p, treemesh.Pslg)
    m = treemesh.mesh_pslg(p)
    assert m.stats["exact"]
    q = m.quality()
    assert abs(q["min_angle"] - 45) < 1e-9 and abs(q["max_angle"] - 90) < 1e-9


def test_convex_hull_meshes_the_hull_of_loose_segments():
    v = np.array([[0, 0], [3, 0], [1, 2], [1, 0.5], [2, 0.5]], dtype=float)
    m = treemesh.mesh_pslg(v, np.array([[3, 4]]), convex_hull=True)
    assert abs(tri_areas(m.points, m.cells).sum() - 3.0) < 1e-12


def test_points_2d_are_vertices_inside_the_grown_box():
    rng = np.random.default_rng(3)
    pts = rng.random((40, 2))
    m = treemesh.mesh_points(pts, margin=0.1)
    assert m.dim == 2
    for p in pts:
        assert np.any(np.all(m.points == p, axis=1))
    lo, hi = m.points.min(axis=0), m.points.max(axis=0)
    span = (pts.max(axis=0) - pts.min(axis=0)).max()
    assert np.allclose(lo, pts.min(axis=0) - 0.1 * span) and np.allclose(hi, pts.max(axis=0) + 0.1 * span)


def test_bad_pslgs_and_parameters_raise_with_the_library_message(square_with_hole):
    v, s, markers, holes = square_with_hole
    with pytest.raises(treemesh.InputError, match=r"segments\[8\] refers to vertex 9"):
        treemesh.mesh_pslg(v, np.vstack([s, [[0, 9]]]))
    crossing = np.array([[0, 0], [1, 1], [0, 1], [1, 0]], dtype=float)
    with pytest.raises(treemesh.InputError, match=r"^mesh_pslg: segment 0 crosses segment 1 at \(0.5, 0.5\)"):
        treemesh.mesh_pslg(crossing, np.array([[0, 1], [2, 3], [0, 2], [1, 3]]))
    with pytest.raises(treemesh.ParameterError, match="min_angle"):
        treemesh.mesh_pslg(v, s, holes=holes, min_angle=40)
    with pytest.raises(treemesh.InputError, match="must be an \\(n, 2\\) array"):
        treemesh.mesh_pslg(np.zeros((3, 3)), s[:2])
    with pytest.raises(treemesh.InputError, match="markers has 2 entries, expected 8"):
        treemesh.mesh_pslg(v, s, segment_markers=[1, 2])


def test_a_bad_poly_file_gives_the_cli_message(tmp_path):
    poly = tmp_path / "cross.poly"
    poly.write_text("4 2 0 0\n1 0 0\n2 1 1\n3 0 1\n4 1 0\n"
                    "4 0\n1 1 2\n2 3 4\n3 1 3\n4 2 4\n0\n")
    with pytest.raises(treemesh.InputError) as e:
        treemesh.mesh_pslg(treemesh.read(poly))
    assert str(e.value).startswith(f"{poly}:7: segment 1 crosses segment 2 (line 8)")  # file numbers
    if cli():
        p = subprocess.run([cli(), "mesh", str(poly), "-o", str(tmp_path / "o.vtu")],
                           capture_output=True, text=True)
        assert p.returncode == 3
        assert p.stderr.strip() == "treemesh: error: invalid input: " + str(e.value)
