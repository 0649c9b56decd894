"""examples/python: each script runs to the end and writes what it says."""
import subprocess
import sys

import pytest
from conftest import ROOT

EXAMPLES = ROOT / "examples" / "python"


def run(script, *args, cwd):
    p = subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=cwd,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    return p.stdout


def png_size(path):
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def test_surface_poisson(tmp_path):
    pytest.importorskip("skfem")
    pytest.importorskip("meshio")
    out = run("surface_poisson.py", str(tmp_path / "duct.vtu"), cwd=tmp_path)
    assert "groups ['inlet', 'outlet', 'wall']" in out
    assert (tmp_path / "duct_boundary.vtu").exists() and (tmp_path / "duct.pvd").exists()


def test_pslg_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out = run("pslg_plot.py", str(tmp_path / "p.png"), cwd=tmp_path)
    assert "triangles" in out and png_size(tmp_path / "p.png") == (800, 450)


def test_quadtree(tmp_path):
    pytest.importorskip("matplotlib")
    out = run("quadtree.py", str(tmp_path / "q.png"), cwd=tmp_path)
    assert "splits" in out and "face neighbours" in out
    assert png_size(tmp_path / "q.png") == (600, 600)
