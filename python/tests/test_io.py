"""treemesh.read and Mesh.write: every format the CLI reads and writes, round trips with the
names, the ParaView companions of .vtu, and the file errors."""
import numpy as np
import pytest
import treemesh
from conftest import MESHES, cube_surface


@pytest.fixture(scope="module")
def duct():
    return treemesh.mesh_surface(treemesh.read(MESHES / "duct.obj"), boundary="exact",
                                 min_size=0.125)


@pytest.mark.parametrize("ext", [".vtu", ".msh", ".node", ".mesh"])
def test_every_format_reads_back_the_same_mesh(tmp_path, duct, ext):
    out = tmp_path / ("duct" + ext)
    duct.write(out)
    r = treemesh.read(out)
    assert isinstance(r, treemesh.Mesh) and r.dim == 3
    assert np.array_equal(r.points, duct.points)
    assert np.array_equal(r.cells, duct.cells)
    assert np.array_equal(r.boundary, duct.boundary)
    assert np.array_equal(r.boundary_tags, duct.boundary_tags)
    assert np.array_equal(r.cell_data["region"], duct.cell_data["region"])
    if ext in (".vtu", ".msh"):  # the formats that carry names (.node/.mesh: comments only)
        assert r.tag_names == duct.tag_names


def test_vtu_comes_with_its_boundary_and_a_paraview_collection(tmp_path, duct):
    duct.write(tmp_path / "d.vtu")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["d.pvd", "d.vtu", "d_boundary.vtu"]
    pvd = (tmp_path / "d.pvd").read_text()
    assert 'file="d.vtu"' in pvd and 'file="d_boundary.vtu"' in pvd
    duct.write(tmp_path / "e.vtu", boundary_file=False)
    assert not (tmp_path / "e_boundary.vtu").exists() and not (tmp_path / "e.pvd").exists()
    assert len(treemesh.read(tmp_path / "e.vtu").boundary) == 0


def test_a_2d_mesh_round_trips_in_2d(tmp_path, square_with_hole):
    v, s, markers, holes = square_with_hole
    m = treemesh.mesh_pslg(v, s, holes=holes, segment_markers=markers)
    for ext in (".vtu", ".msh", ".node", ".mesh"):
        m.write(tmp_path / ("sq" + ext))
        r = treemesh.read(tmp_path / ("sq" + ext))
        assert r.dim == 2 and np.array_equal(r.points, m.points) and np.array_equal(r.cells, m.cells)
        assert np.array_equal(r.boundary_tags, m.boundary_tags)


def test_read_picks_the_kind_as_the_cli_does(tmp_path):
    pts = treemesh.read(MESHES / "clustered2d.xyz")
    assert isinstance(pts, np.ndarray) and pts.shape[1] == 2 and len(pts) == 2000
    assert treemesh.read(MESHES / "clustered3d.xyz").shape[1] == 3
    assert isinstance(treemesh.read(MESHES / "torus.off"), treemesh.Surface)
    assert isinstance(treemesh.read(MESHES / "octilinear.poly"), treemesh.Pslg)
    # A .msh surface (a triangle surface in 3D) is a Surface; a .msh with tets a Mesh.
    v, f, g = cube_surface()
    m = treemesh.mesh_surface(v, f, groups=g, min_size=0.5)
    m.write(tmp_path / "cube.msh")
    assert isinstance(treemesh.read(tmp_path / "cube.msh"), treemesh.Mesh)
    surf = treemesh.Mesh(v, f.astype(np.uint32))  # a "mesh" of 3D triangles: a surface
    (tmp_path / "s.msh").write_text(
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n8\n" +
        "".join(f"{i + 1} {x} {y} {z}\n" for i, (x, y, z) in enumerate(v)) +
        f"$EndNodes\n$Elements\n{len(f)}\n" +
        "".join(f"{i + 1} 2 2 1 1 {a + 1} {b + 1} {c + 1}\n" for i, (a, b, c) in enumerate(f)) +
        "$EndElements\n")
    s = treemesh.read(tmp_path / "s.msh")
    assert isinstance(s, treemesh.Surface) and len(s.faces) == 12
    assert surf.dim == 3


def test_file_errors_have_their_types_and_the_library_messages(tmp_path):
    with pytest.raises(treemesh.IoError, match="no such file|cannot open") as e:
        treemesh.read(tmp_path / "missing.off")
    assert isinstance(e.value, OSError)
    bad = tmp_path / "bad.off"
    bad.write_text("OFF\n3 1 0\n0 0 0\n1 0 0\nzero 1 0\n3 0 1 2\n")
    with pytest.raises(treemesh.ParseError) as e:
        treemesh.read(bad)
    assert e.value.file == str(bad) and e.value.line == 5
    assert str(e.value).startswith(f"{bad}:5: ")
    with pytest.raises(treemesh.ParameterError, match="unknown mesh extension '.xyz'"):
        treemesh.Mesh(np.zeros((3, 2)), [[0, 1, 2]]).write(tmp_path / "m.xyz")
    with pytest.raises(treemesh.IoError, match="does not exist"):
        treemesh.Mesh(np.zeros((3, 2)), [[0, 1, 2]]).write(tmp_path / "nowhere" / "m.vtu")
    with pytest.raises(treemesh.ParameterError, match="kind must be"):
        treemesh.read(MESHES / "torus.off", kind="volume")


def test_a_mesh_built_in_python_is_checked_before_it_is_written(tmp_path):
    m = treemesh.Mesh(np.array([[0.0, 0], [1, 0], [0, 1]]), [[0, 1, 3]])
    with pytest.raises(treemesh.InputError, match=r"cells\[0\] refers to vertex 3"):
        m.write(tmp_path / "m.vtu")
    assert list(tmp_path.iterdir()) == []
    inverted = treemesh.Mesh(np.array([[0.0, 0], [1, 0], [0, 1]]), [[0, 2, 1]])
    assert inverted.quality()["inverted"] == 1
    assert "orient" in inverted.is_conforming() or inverted.is_conforming() != ""


def test_order_2_writes_the_edge_midpoints(tmp_path, square_with_hole):
    v, s, markers, holes = square_with_hole
    m = treemesh.mesh_pslg(v, s, holes=holes)
    m.write(tmp_path / "p2.msh", order=2)
    meshio = pytest.importorskip("meshio")
    r = meshio.read(tmp_path / "p2.msh")
    tri6 = r.cells_dict["triangle6"]
    assert len(tri6) == len(m.cells)
    corners, mids = r.points[tri6[:, :3], :2], r.points[tri6[:, 3:], :2]
    # Gmsh order: midpoints of edges 01, 12, 20.
    for k, (a, b) in enumerate([(0, 1), (1, 2), (2, 0)]):
        assert np.allclose(mids[:, k], (corners[:, a] + corners[:, b]) / 2, atol=1e-15)
    with pytest.raises(treemesh.ParameterError, match="order must be 1 or 2"):
        m.write(tmp_path / "p3.msh", order=3)
    with pytest.raises(treemesh.ParameterError):
        m.write(tmp_path / "p2.mesh", order=2)  # Medit has no second-order cells here
