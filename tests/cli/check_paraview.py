#!/usr/bin/env python3
"""Every .vtu kind the CLI writes, opened by ParaView itself (pvbatch, OpenDataFile: the reader
ParaView picks for the file name): the tree and its points, a 2D mesh and its boundary, a 3D mesh
with named groups and its boundary, and the .pvd collections. Checks the reader (the XML
unstructured-grid reader, not Enzo's for "*.boundary.*"), the cell counts against --stats and
the array names (CellData region / marker, the FieldData names of the groups).
Skips (exit 77) unless ParaView is installed and usable: scripts/install-deps installs it
(without the python3-paraview that would remove libvtk9-dev; ../shared/tools/pvbatch.sh adds its
Python modules), this script does not; without ../shared a pvbatch that cannot import
paraview.simple is a skip, not a failure.
usage: check_paraview.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

SKIP = 77


def pvbatch_command(source, work):
    """The command that runs a pvbatch script headless, or None when ParaView is not usable:
    not installed, or (without ../shared/tools/pvbatch.sh, which adds ParaView's Python path)
    a pvbatch whose Python cannot import paraview.simple."""
    if not shutil.which("pvbatch"):
        return None
    shared = Path(source).parent / "shared" / "tools" / "pvbatch.sh"
    if shared.exists() and shutil.which("xvfb-run"):
        return [str(shared)]  # it finds pvbatch installed and only adds ParaView's Python path
    pv = (["xvfb-run", "-a", "pvbatch"] if shutil.which("xvfb-run")
          else ["pvbatch", "--force-offscreen-rendering"])
    work.mkdir(parents=True, exist_ok=True)
    probe = work / "probe.py"
    probe.write_text("import paraview.simple\n")
    try:
        ok = subprocess.run(pv + [str(probe)], capture_output=True, timeout=120).returncode == 0
    except subprocess.TimeoutExpired:
        ok = False
    return pv if ok else None


def main():
    cli, source, work = sys.argv[1], Path(sys.argv[2]), Path(sys.argv[3])
    pv = pvbatch_command(source, work)
    if pv is None:
        print("skipped: ParaView (pvbatch) is not installed, or its Python modules are not on "
              "the path (../shared/tools/pvbatch.sh adds them)")
        return SKIP
    work.mkdir(parents=True, exist_ok=True)
    stats = {}

    def run(kind, args, out):
        js = work / (kind + ".json")
        subprocess.run([cli, *args, "-o", str(work / out), "--stats", str(js), "--quiet"],
                       check=True)
        stats[kind] = json.loads(js.read_text())

    run("tree", ["tree", str(source / "meshes/clustered2d.xyz"), "--balance", "face"], "tree.vtu")
    run("mesh2d", ["mesh", str(source / "meshes/octilinear.poly")], "oct.vtu")
    run("mesh3d", ["mesh", str(source / "meshes/duct.obj"), "--boundary", "exact",
                   "--min-size", "0.125"], "duct.vtu")
    files = ["tree.vtu", "tree_points.vtu", "tree.pvd", "oct.vtu", "oct_boundary.vtu", "oct.pvd",
             "duct.vtu", "duct_boundary.vtu", "duct.pvd"]
    for f in files:
        assert (work / f).exists(), f
    script = Path(__file__).with_name("pv_inspect.py")
    p = subprocess.run(pv + [str(script)] + [str(work / f) for f in files],
                       capture_output=True, text=True, timeout=600)
    seen = {}
    for line in p.stdout.splitlines():
        if line.startswith("{"):
            d = json.loads(line)
            seen[Path(d["file"]).name] = d
    assert p.returncode == 0 and len(seen) == len(files), (p.returncode, p.stdout, p.stderr)

    t, m2, m3 = stats["tree"], stats["mesh2d"], stats["mesh3d"]
    expect = {  # file: (cells, cell arrays that must be there)
        "tree.vtu": (t["leaves"], {"level", "point_count"}),
        "tree_points.vtu": (t["points"], set()),
        "tree.pvd": (t["leaves"] + t["points"], {"level"}),
        "oct.vtu": (m2["triangles"], {"region", "min_angle", "quality"}),
        "oct_boundary.vtu": (m2["boundary_edges"], {"marker"}),
        "oct.pvd": (m2["triangles"] + m2["boundary_edges"], {"region", "marker"}),
        "duct.vtu": (m3["tetrahedra"], {"region", "min_angle", "quality"}),
        "duct_boundary.vtu": (m3["boundary_triangles"], {"marker"}),
        "duct.pvd": (m3["tetrahedra"] + m3["boundary_triangles"], {"region", "marker"}),
    }
    bad = []
    for f, (cells, arrays) in expect.items():
        d = seen[f]
        want_reader = "PVDReader" if f.endswith(".pvd") else "XMLUnstructuredGridReader"
        if d["reader"] != want_reader:
            bad.append(f"{f}: reader {d['reader']}, expected {want_reader}")
        if d.get("cells") != cells:
            bad.append(f"{f}: {d.get('cells')} cells, expected {cells}")
        if not arrays <= set(d.get("celldata", [])):
            bad.append(f"{f}: cell arrays {d.get('celldata')}, expected {sorted(arrays)}")
    if "leaf_level" not in seen["tree_points.vtu"].get("pointdata", []):
        bad.append(f"tree_points.vtu: point arrays {seen['tree_points.vtu'].get('pointdata')}")
    # The duct's group names (inlet, outlet, wall) as FieldData, on the mesh and its boundary.
    for f in ("duct.vtu", "duct_boundary.vtu"):
        if not {"inlet", "outlet", "wall"} <= set(seen[f].get("fielddata", [])):
            bad.append(f"{f}: field arrays {seen[f].get('fielddata')}, expected the group names")
    for f in files:
        print(f"{f}: {seen[f]}")
    if bad:
        print("\n".join(bad), file=sys.stderr)
        return 1
    print("every output opened by ParaView with the expected reader, cells and arrays: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
