"""treemesh.mesh_surface: the 3D mesher from numpy arrays and from files, its guarantees, its
errors (the CLI's messages), progress, size functions and the GIL."""
import json
import subprocess
import threading
import time

import numpy as np
import pytest
import treemesh
from conftest import MESHES, ROOT, cli, cube_surface, tet_volumes


def test_cube_mesh_is_conforming_positive_and_inside_the_proven_range():
    v, f, g = cube_surface()
    m = treemesh.mesh_surface(v, f, groups=g, min_size=0.125, boundary="smooth")
    assert m.stats["boundary"] == "smooth"
    assert m.dim == 3 and m.cells.shape[1] == 4 and m.boundary.shape[1] == 3
    assert m.is_conforming() == ""
    vol = tet_volumes(m.points, m.cells)
    assert np.all(vol > 0)
    assert abs(vol.sum() - 1.0) < 0.05  # smooth boundary: the cube within a cell
    q = m.quality()
    lo, hi = treemesh.PRESETS["min_dihedral_safe"]
    assert q["min_angle"] >= lo - 1e-9 and q["max_angle"] <= hi + 1e-9
    assert q["inverted"] == 0 and q["degenerate"] == 0
    assert set(np.unique(m.boundary_tags)) <= set(range(6))
    assert np.array_equal(m.cell_data["region"], np.zeros(len(m.cells)))
    assert np.all(m.cell_data["min_angle"] >= lo - 1e-9)
    assert m.stats["finest_side"] == 0.125


def test_exact_boundary_keeps_the_cube_and_its_named_groups():
    v, f, g = cube_surface()
    names = ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"]
    m = treemesh.mesh_surface(v, f, groups=g, group_names=names, boundary="exact", min_size=0.25)
    assert abs(tet_volumes(m.points, m.cells).sum() - 1.0) < 1e-9
    assert m.tag_names == dict(enumerate(names))
    # Every boundary triangle of group xmin lies in the plane x = 0, and so on.
    for tag, (axis, value) in enumerate([(0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1)]):
        tri = m.boundary_facets(names[tag])
        assert len(tri) > 0
        assert np.allclose(m.points[tri][:, :, axis], value, atol=1e-12)


def test_the_boundary_is_exact_by_default_where_groups_meet_or_a_part_has_creases():
    # The cube's six groups meet along its edges: exact (the volume is the cube's to round-off).
    # Without groups its 12 creases are a designed part's (a corner every 4 cells or fewer,
    # mesh3d/boundary_choice.h): exact too, as the CLI chooses; with no feature angle, smooth.
    v, f, g = cube_surface()
    m = treemesh.mesh_surface(v, f, groups=g, min_size=0.25)
    assert m.stats["boundary"] == "exact"
    assert abs(tet_volumes(m.points, m.cells).sum() - 1.0) < 1e-9
    plain = treemesh.mesh_surface(v, f, min_size=0.25)
    assert plain.stats["boundary"] == "exact"
    assert abs(tet_volumes(plain.points, plain.cells).sum() - 1.0) < 1e-9
    rounded = treemesh.mesh_surface(v, f, min_size=0.25, feature_angle=0)
    assert rounded.stats["boundary"] == "smooth"


def test_thin_levels_refine_a_slab_thinner_than_a_cell():
    # A slab 0.8 cells thick: the unit cube squeezed to 0.05 in z.
    v, f, _ = cube_surface()
    v = np.asarray(v, dtype=float) * np.array([1.0, 1.0, 0.05])
    plain = treemesh.mesh_surface(v, f, min_size=0.0625)
    m = treemesh.mesh_surface(v, f, min_size=0.0625, thin_levels=3)
    assert m.stats["thin_splits"] > 0 and plain.stats["thin_splits"] == 0
    assert m.stats["smallest_side"] == 0.0625 / 4
    assert m.is_conforming() == ""
    vol = tet_volumes(m.points, m.cells)
    assert np.all(vol > 0)
    assert abs(vol.sum() - 0.05) < 0.03 * 0.05
    with pytest.raises(treemesh.ParameterError):
        treemesh.mesh_surface(v, f, thin_levels=9)
    with pytest.raises(treemesh.ParameterError):
        treemesh.mesh_surface(v, f, thin_levels=1.5)


def test_max_deviation_refines_where_the_surface_bends_within_a_cell():
    # The cube's 90-degree edges are not creases at a feature angle of 120 degrees: with
    # max_deviation the cells along them are refined (exact mode), without it nothing is.
    v, f, _ = cube_surface()
    kw = dict(min_size=0.125, thin_levels=1, boundary="exact", feature_angle=120.0)
    plain = treemesh.mesh_surface(v, f, **kw)
    m = treemesh.mesh_surface(v, f, max_deviation=0.3, **kw)
    assert plain.stats["deviation_splits"] == 0 and m.stats["deviation_splits"] > 0
    assert m.stats["deviation_splits"] == m.stats["thin_splits"]
    assert m.is_conforming() == ""
    assert np.all(tet_volumes(m.points, m.cells) > 0)
    for bad in (-0.1, float("nan")):
        with pytest.raises(treemesh.ParameterError):
            treemesh.mesh_surface(v, f, max_deviation=bad, **kw)


def test_close_features_refine_where_feature_curves_come_close():
    # A slab 0.05 thick at cell 0.125: its long edges are 0.4 cells apart.
    v, f, _ = cube_surface()
    v = np.asarray(v, dtype=float) * np.array([1.0, 1.0, 0.05])
    kw = dict(min_size=0.125, thin_levels=1, boundary="exact")
    m = treemesh.mesh_surface(v, f, close_features=True, **kw)
    assert m.stats["close_feature_pieces"] > 0
    assert treemesh.mesh_surface(v, f, **kw).stats["close_feature_pieces"] == 0
    assert m.is_conforming() == ""


def test_a_missed_feature_is_retried_with_local_refinement():
    # A square rod 1.6 cells across: the first run misses two of its curves (tests/mesh3d,
    # ExactBoundary.a_rod_too_thin...), the refined second run none.
    v, f, _ = cube_surface()
    v = np.asarray(v, dtype=float) * np.array([1.0, 0.2, 0.2])
    kw = dict(min_size=0.125, boundary="exact")

    def missed(st):
        return (st["feature_corners"] - st["feature_corners_matched"]
                + st["feature_curves"] - st["feature_curves_matched"])
    once = treemesh.mesh_surface(v, f, retry_levels=0, **kw).stats
    assert not once["retry_tried"] and once["thin_levels"] == 0
    assert 0 < missed(once) <= 16
    again = treemesh.mesh_surface(v, f, **kw).stats
    assert again["retry_tried"] and again["retry_kept"]
    assert missed(again) == 0 and again["thin_levels"] == 2
    for bad in (-1, 9, 1.5, True):
        with pytest.raises(treemesh.ParameterError):
            treemesh.mesh_surface(v, f, retry_levels=bad, **kw)


def pipe_surface(n=40, r0=0.17, r1=0.311, half=0.5):
    """A pipe along y (like the corpus's pipe.off): inner and outer walls of n sides, two flat
    annular caps; its four rims are 90-degree feature curves."""
    a = 2 * np.pi * np.arange(n) / n
    v = np.array([(r * np.cos(t), y, r * np.sin(t))
                  for r in (r0, r1) for y in (-half, half) for t in a])

    def i(ri, yi, k):
        return (ri * 2 + yi) * n + k % n
    f = []
    for k in range(n):
        f += [(i(1, 0, k), i(1, 1, k), i(1, 1, k + 1)), (i(1, 0, k), i(1, 1, k + 1), i(1, 0, k + 1))]
        f += [(i(0, 0, k), i(0, 1, k + 1), i(0, 1, k)), (i(0, 0, k), i(0, 0, k + 1), i(0, 1, k + 1))]
        f += [(i(0, 1, k), i(0, 1, k + 1), i(1, 1, k + 1)), (i(0, 1, k), i(1, 1, k + 1), i(1, 1, k))]
        f += [(i(0, 0, k), i(1, 0, k + 1), i(0, 0, k + 1)), (i(0, 0, k), i(1, 0, k), i(1, 0, k + 1))]
    return v, np.array(f)


def test_a_pipe_keeps_its_rim_loops_within_the_proven_range():
    # The rims are loops; where a loop's anchor sat at a bend between two adjacent path
    # vertices their boundary triangle was flat and the tets under it reached [7.77, 171.03]
    # (corpus pipe.off, stop 25); the anchor is now cut as an ear (measured [20.96, 135.44]).
    v, f = pipe_surface()
    r = treemesh.mesh_surface(v, f, boundary="exact")
    st = r.stats
    assert st["feature_curves"] == 4 and st["feature_curves_matched"] == 4
    assert st["released_curves"] == 0 and st["released_corners"] == 0
    lo, hi = treemesh.PRESETS["min_dihedral_safe"]
    q = r.quality()
    assert q["min_angle"] >= 18 and q["max_angle"] <= 150
    assert q["min_angle"] >= lo and q["max_angle"] <= hi


def test_features_are_released_where_tets_leave_the_proven_range():
    # A scan (the corpus's elephant; skipped without ../shared): the release frees a corner or
    # curve vertex of each tet outside the proven range (measured [8.06, 170.97] -> [11.32,
    # 158.41]); release_rounds=0 keeps every matched feature.
    path = ROOT.parent / "shared" / "corpus" / "surfaces" / "elephant.off"
    if not path.exists():
        pytest.skip(f"no corpus file {path}")
    s = treemesh.read(str(path))
    lo, hi = treemesh.PRESETS["min_dihedral_safe"]
    kept = treemesh.mesh_surface(s, boundary="exact", release_rounds=0)
    assert kept.stats["released_corners"] == 0 and kept.stats["released_curves"] == 0
    assert kept.quality()["min_angle"] < lo
    r = treemesh.mesh_surface(s, boundary="exact")
    st = r.stats
    assert st["released_corners"] + st["released_curves"] >= 1
    assert (st["feature_curves_matched"] + st["released_curves"]
            == kept.stats["feature_curves_matched"])
    assert (st["feature_corners_matched"] + st["released_corners"]
            == kept.stats["feature_corners_matched"])
    q = r.quality()
    assert q["min_angle"] >= lo and q["max_angle"] <= hi
    for bad in (-1, 9, 1.5, True):
        with pytest.raises(treemesh.ParameterError):
            treemesh.mesh_surface(s, boundary="exact", release_rounds=bad)


def test_a_surface_read_from_a_file_meshes_as_the_cli_meshes_it(tmp_path):
    s = treemesh.read(MESHES / "duct.obj")
    assert isinstance(s, treemesh.Surface)
    assert sorted(n for n in s.group_names if n) == ["inlet", "outlet", "wall"]
    m = treemesh.mesh_surface(s, boundary="exact", min_size=0.125)
    assert sorted(m.tag_names.values()) == ["inlet", "outlet", "wall"]
    assert m.is_conforming() == ""
    if cli():
        out = tmp_path / "duct.msh"
        subprocess.run([cli(), "mesh", str(MESHES / "duct.obj"), "--boundary", "exact",
                        "--min-size", "0.125", "-o", str(out), "-q"], check=True)
        c = treemesh.read(out)
        assert len(c.cells) == len(m.cells) and np.array_equal(c.points, m.points)


def test_the_cli_vtu_marks_the_tets_the_proof_covers(tmp_path):
    # CellData "proven": 1 for the stuffing tets away from the feature band (they keep the
    # preset's range), 0 for the band; as many 0 as the summary's band tets.
    meshio = pytest.importorskip("meshio")
    if not cli():
        pytest.skip("no treemesh CLI")
    out, js = tmp_path / "duct.vtu", tmp_path / "duct.json"
    subprocess.run([cli(), "mesh", str(MESHES / "duct.obj"), "--boundary", "exact",
                    "--min-size", "0.125", "-o", str(out), "--stats", str(js), "-q"], check=True)
    cd = {k: v[0] for k, v in meshio.read(out).cell_data.items()}
    proven = cd["proven"]
    assert set(np.unique(proven)) == {0, 1}
    assert (proven == 0).sum() == json.loads(js.read_text())["thin"]["band_tets"]
    lo, hi = treemesh.PRESETS["min_dihedral_safe"]
    assert cd["min_angle"][proven == 1].min() >= lo - 1e-9
    assert cd["max_angle"][proven == 1].max() <= hi + 1e-9


def test_presets_set_the_range_and_an_unknown_one_is_a_parameter_error():
    v, f, _ = cube_surface()
    m = treemesh.mesh_surface(v, f, min_size=0.25, preset="max_dihedral_safe")
    lo, hi = treemesh.PRESETS["max_dihedral_safe"]
    assert m.quality()["max_angle"] <= hi + 1e-9 and m.quality()["min_angle"] >= lo - 1e-9
    with pytest.raises(treemesh.ParameterError, match="unknown preset 'nope'"):
        treemesh.mesh_surface(v, f, preset="nope")
    with pytest.raises(treemesh.ParameterError, match="boundary must be"):
        treemesh.mesh_surface(v, f, boundary="round")


def test_bad_arrays_are_input_errors_naming_the_problem():
    v, f, _ = cube_surface()
    with pytest.raises(treemesh.InputError, match=r"faces\[3\] refers to vertex 8, but there are 8"):
        treemesh.mesh_surface(v, np.vstack([f[:3], [[0, 1, 8]], f[4:]]))
    with pytest.raises(treemesh.InputError, match="must be an \\(n, 3\\) array"):
        treemesh.mesh_surface(v[:, :2], f)
    with pytest.raises(treemesh.InputError, match="integer vertex indices"):
        treemesh.mesh_surface(v, f + 0.5)
    assert issubclass(treemesh.InputError, ValueError) and issubclass(treemesh.InputError, treemesh.Error)
    bad = v.copy()
    bad[3, 1] = np.nan
    with pytest.raises(treemesh.InputError, match="vertex 3"):
        treemesh.mesh_surface(bad, f)


def test_an_open_surface_gives_the_cli_message(tmp_path):
    v, f, _ = cube_surface()
    off = tmp_path / "open.off"
    off.write_text("OFF\n8 11 0\n" + "".join(f"{x} {y} {z}\n" for x, y, z in v) +
                   "".join(f"3 {a} {b} {c}\n" for a, b, c in f[1:]))
    with pytest.raises(treemesh.InputError) as e:
        treemesh.mesh_surface(treemesh.read(off))
    assert "belongs to one triangle only" in str(e.value) and str(off) in str(e.value)
    if cli():
        p = subprocess.run([cli(), "mesh", str(off), "-o", str(tmp_path / "o.vtu")],
                           capture_output=True, text=True)
        assert p.returncode == 3
        assert p.stderr.strip() == "treemesh: error: invalid input: " + str(e.value)


def test_progress_reports_the_stages_and_its_exceptions_come_through():
    v, f, _ = cube_surface()
    seen = []
    treemesh.mesh_surface(v, f, min_size=0.0625,
                          progress=lambda stage, done, total: seen.append((stage, done, total)))
    stages = {s for s, _, _ in seen}
    assert {"tree", "stuffing"} <= stages
    assert all(total == 0 or done <= total for _, done, total in seen)

    def stop(stage, done, total):
        raise KeyError("stop here")

    with pytest.raises(KeyError, match="stop here"):
        treemesh.mesh_surface(v, f, min_size=0.0625, progress=stop)


def test_a_size_function_refines_where_it_is_small():
    v, f, _ = cube_surface(0.0, 32.0)  # 32 finest cells across, graded inside
    plain = treemesh.mesh_surface(v, f, min_size=1)
    m = treemesh.mesh_surface(v, f, min_size=1, size_function=lambda p: 1 if p[0] < 16 else np.inf)
    assert m.is_conforming() == ""

    def halves(mesh):
        x = mesh.points[mesh.cells].mean(axis=1)[:, 0]
        return np.sum(x < 16), np.sum(x >= 16)

    (left, right), (plain_left, plain_right) = halves(m), halves(plain)
    assert left > 1.4 * plain_left  # finer where the function asks
    assert abs(right - plain_right) < 0.05 * plain_right  # as before elsewhere
    with pytest.raises(TypeError, match="size_function must return a number"):
        treemesh.mesh_surface(v, f, min_size=0.25, size_function=lambda p: "small")


def test_the_gil_is_released_while_meshing():
    v, f, _ = cube_surface()
    done = threading.Event()
    result = {}

    def work():
        t0 = time.perf_counter()
        result["mesh"] = treemesh.mesh_surface(v, f, min_size=1 / 32)
        result["seconds"] = time.perf_counter() - t0
        done.set()

    t = threading.Thread(target=work)
    ticks = 0
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    # With the GIL held by the mesher the loop would not run at all while it works.
    assert result["seconds"] > 0.05
    assert ticks >= 0.3 * result["seconds"] / 0.0011, (ticks, result["seconds"])
    assert len(result["mesh"].cells) > 10000


def test_ctrl_c_interrupts_a_run_at_its_next_progress_report():
    import os
    import signal

    v, f, _ = cube_surface()
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        treemesh.mesh_surface(v, f, min_size=1 / 128)  # no Python callback: the library's own
    timer.join()
    # The signal came while the library worked (the Python part takes milliseconds), and the
    # run stopped at its next report instead of finishing (which takes far longer).
    assert 0.3 <= time.perf_counter() - t0 < 5


def test_the_mesh_is_the_same_for_every_thread_count():
    s = treemesh.read(str(MESHES / "torus.off"))
    one = treemesh.mesh_surface(s, min_size=0.125, threads=1)
    for threads in (2, 3, None):
        other = treemesh.mesh_surface(s, min_size=0.125, threads=threads)
        assert np.array_equal(one.points, other.points)
        assert np.array_equal(one.cells, other.cells)
        assert np.array_equal(one.boundary, other.boundary)
        assert np.array_equal(one.boundary_tags, other.boundary_tags)
    for bad in (-1, 1.5, True):
        with pytest.raises(treemesh.ParameterError, match="threads"):
            treemesh.mesh_surface(s, min_size=0.125, threads=bad)
