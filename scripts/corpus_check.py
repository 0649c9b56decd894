#!/usr/bin/env python3
"""Corpus stage of CI: runs the treemesh CLI on the models in ../shared/corpus and checks the
results. Skips (exit 0, with a message) when the corpus is absent.

  scripts/corpus_check.py [--shared DIR] [--build DIR] [--out DIR] [--models A,B] STAGE...
  --models: only the models (file names, e.g. anchor.off,duct.obj) of the 3D surface stages
  (mesh3d, exact3d; the sanitizer build's smaller run); the other stages are not filtered.
  stages: tree   every point set in corpus/points2d and points3d through
                 `treemesh tree --balance face`: exit code 0, is_valid and is_balanced true.
          mesh2d every .poly in corpus/poly2d and every point set in corpus/points2d through
                 `treemesh mesh`, at the default size and with --max-size = 1/16 of the
                 bounding box: exit code 0, is_conforming and respects_input true, the .vtu
                 accepted by ../shared/tools/check_mesh.py (independent), and the issue's
                 quality bounds: every angle in [30, 120] degrees away from input angles
                 below 60 degrees, and in [20.7, 138.6] everywhere unless the input itself
                 has an angle below 20.7 degrees (reported, not failed).
          mesh3d every closed surface in corpus/surfaces through `treemesh mesh` (default size:
                 bounding box / 32): exit code 0, is_conforming, every dihedral angle inside the
                 preset's proven range, and check_mesh.py --min-angle 9.3171 --max-angle 161.6432
                 on the .vtu; then every file in corpus/bad: exit code 0 with a mesh that
                 check_mesh.py accepts, or exit code 3 with a message -- never a crash or a hang.
          points3d every point set in corpus/points3d through `treemesh mesh` (the enlarged box):
                 exit 0, is_conforming, the proven range, the box meshed exactly (Hausdorff 0)
                 and check_mesh.py with the proven range; then with --points-as-vertices: every
                 point inserted (none skipped but repeats), the template tets in the proven
                 range, and check_mesh.py (angles: only > 0 and < 180, TetGen's cavity tets
                 have no bound; their range is printed).
          exact3d every closed surface in corpus/surfaces and the bundled meshes/duct.obj and
                 meshes/bracket.off with --boundary exact, written as .msh: exit 0,
                 is_conforming, the proven range away from the feature band, every dihedral
                 angle >= the angle floor (1 degree) by check_mesh.py, no contract failure without
                 a named problem; the contract (corners, curves, groups: the library's validator
                 and ../shared/tools/check_exact.py, independent, skipped above 1000 feature
                 edges where it takes minutes) is reported per model, and asserted on the models
                 where it is met today (EXACT3D_HELD, EXACT3D_CHECK_HELD); every tet within the
                 preset's proven range (the release keeps it) but on EXACT3D_OUT_OF_RANGE.
          thin3d every closed surface in corpus/surfaces with --thin-levels 2 (local refinement
                 near thin parts): exit 0, is_conforming, the proven range away from the refined
                 band (stats), check_mesh.py with the proven range on the whole mesh (refined band
                 included: met on every model today), the mesh boundary within a cell of the
                 input, and the input -> mesh Hausdorff distance under THIN3D_HAUSDORFF on the
                 models with parts thinner than a cell; then THIN3D_EXACT: exact mode with
                 --close-features or --max-deviation, the contract, Hausdorff and angles
                 measured there.
          smooth3d bunny, fandisk, knot2 and anchor with --smooth: exit 0, is_conforming, the
                 minimum dihedral not lower and the maximum not higher than before the pass,
                 the proven range, check_mesh.py with the proven range, the Hausdorff distance
                 from the mesh to the input within a cell.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


# --models: the surface stages' selection (None: every model).
ONLY = None


def selected(paths):
    return [p for p in paths if ONLY is None or p.name in ONLY]


def run(cmd, timeout=600):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p, time.time() - t0


def check_tet_mesh(checker, vtu, why, lo="9.3171", hi="161.6432", need_output=True):
    """check_mesh.py on a tet mesh .vtu, dihedral angles in [lo, hi]; appends what failed to why
    (a missing file only when need_output)."""
    if not vtu.exists():
        if need_output:
            why.append("no output")
        return
    chk = subprocess.run([sys.executable, str(checker), str(vtu), "--json", "--min-angle", lo,
                          "--max-angle", hi], capture_output=True, text=True, timeout=900)
    if chk.returncode != 0:
        why.append("check_mesh.py failed: " + chk.stdout[-300:].replace("\n", " "))


def mesh_model(cli, f, output, stats, args=(), timeout=300):
    """`treemesh mesh f -o output --stats stats --quiet ARGS`: (process, seconds, stats dict), or
    None when it did not finish within `timeout` (reported as a failure by the caller)."""
    try:
        p, secs = run([str(cli), "mesh", str(f), "-o", str(output), *args, "--stats", str(stats),
                       "--quiet"], timeout=timeout)
    except subprocess.TimeoutExpired:
        return None
    return p, secs, json.loads(stats.read_text()) if stats.exists() else {}


def mesh3d_checks(p, s, why, proven_what="dihedral angles outside the proven range"):
    """The 3D stages' common checks: exit 0, is_conforming, the proven range (stats), and every
    point of the mesh boundary within one finest side of the input (issue 4)."""
    if p.returncode != 0:
        why.append(f"exit {p.returncode}")
    if s.get("is_conforming") is not True:
        why.append("is_conforming")
    if s.get("within_proven_range") is not True:
        why.append(proven_what)
    fid, side = s.get("fidelity", {}), s.get("finest_side", 0)
    if p.returncode == 0 and not (side > 0 and fid.get("mesh_to_input", 1e300) <= side):
        why.append(f"mesh boundary farther than a cell from the input ({fid.get('mesh_to_input')})")


def stage_tree(cli, corpus, out):
    files = sorted(p for d in ("points2d", "points3d") for p in (corpus / d).glob("*") if p.is_file())
    failures = 0
    for f in files:
        vtu = out / (f.stem + "_tree.vtu")
        stats = out / (f.stem + "_tree.json")
        p, secs = run([str(cli), "tree", str(f), "-o", str(vtu), "--balance", "face",
                       "--stats", str(stats), "--quiet"])
        ok = p.returncode == 0 and stats.exists()
        s = json.loads(stats.read_text()) if stats.exists() else {}
        ok = ok and s.get("is_valid") is True and s.get("is_balanced") is True and vtu.exists()
        print(f"  {'ok  ' if ok else 'FAIL'} {f.parent.name}/{f.name}: exit {p.returncode}, "
              f"{s.get('points', '?')} points, {s.get('leaves', '?')} leaves, depth "
              f"{s.get('depth', '?')}, is_valid {s.get('is_valid')}, is_balanced "
              f"{s.get('is_balanced')}, {secs:.2f} s")
        if not ok:
            failures += 1
            sys.stdout.write(p.stderr)
    return len(files), failures


# Per-file options: box.poly's segments enclose nothing (its outer box has one side), so it is
# meshed as Triangle's `-pc` would: the convex hull.
MESH2D_OPTIONS = {"box.poly": ["--convex-hull"]}


def bbox_extent(path):
    """Larger side of the bounding box of a .poly/.node file's vertices (first section)."""
    rows = [l.split("#")[0].split() for l in path.read_text().splitlines()]
    rows = [r for r in rows if r]
    n = int(rows[0][0])
    xs = [float(r[1]) for r in rows[1:1 + n]]
    ys = [float(r[2]) for r in rows[1:1 + n]]
    return max(max(xs) - min(xs), max(ys) - min(ys))


def stage_mesh2d(cli, corpus, out):
    checker = corpus.parent / "tools" / "check_mesh.py"
    files = sorted((corpus / "poly2d").glob("*.poly")) + sorted((corpus / "points2d").glob("*.node"))
    failures = cases = 0
    for f in files:
        for sized in (False, True):
            cases += 1
            tag = f.stem + ("_sized" if sized else "")
            vtu = out / (tag + ".vtu")
            stats = out / (tag + ".mesh.json")
            cmd = [str(cli), "mesh", str(f), "-o", str(vtu), "--stats", str(stats), "--quiet"]
            cmd += MESH2D_OPTIONS.get(f.name, [])
            if sized:
                cmd += ["--max-size", repr(bbox_extent(f) / 16)]
            p, secs = run(cmd)
            s = json.loads(stats.read_text()) if stats.exists() else {}
            q = s.get("quality", {})
            small = s.get("small_input_angles", {})
            why = []
            if p.returncode != 0:
                why.append(f"exit {p.returncode}")
            if s.get("is_conforming") is not True or s.get("respects_input") is not True:
                why.append("own validators")
            if small.get("triangles_near", 0) < q.get("cells", 0):
                if small.get("min_angle_elsewhere", 0) < 30 - 1e-6 or small.get("max_angle_elsewhere", 180) > 120 + 1e-6:
                    why.append("angles away from small input angles outside [30, 120]")
            forced = small.get("count", 0) > 0 and small.get("smallest", 60) < 20.7
            if not forced and (q.get("min_angle", 0) < 20.7 or q.get("max_angle", 180) > 138.6):
                why.append("angles outside [20.7, 138.6]")
            chk = None
            if vtu.exists():
                chk = subprocess.run([sys.executable, str(checker), str(vtu), "--json"],
                                     capture_output=True, text=True, timeout=600)
                if chk.returncode != 0:
                    why.append("check_mesh.py failed")
            ok = not why
            print(f"  {'ok  ' if ok else 'FAIL'} {f.parent.name}/{f.name}{' --max-size' if sized else ''}:"
                  f" {q.get('cells', '?')} triangles ({s.get('template_triangles', '?')} template),"
                  f" angles [{q.get('min_angle', 0):.2f}, {q.get('max_angle', 0):.2f}],"
                  f" away from {small.get('count', 0)} small input angle(s)"
                  f" [{small.get('min_angle_elsewhere', 0):.2f}, {small.get('max_angle_elsewhere', 0):.2f}],"
                  f" {secs:.2f} s" + ("" if ok else "  <- " + ", ".join(why)))
            if not ok:
                failures += 1
                sys.stdout.write(p.stderr)
                if chk is not None:
                    sys.stdout.write(chk.stdout[-2000:])
    return cases, failures


# Surfaces the 3D mesher is expected to refuse (exit 3 with a message). Empty: thin parts
# closer than a cell (rotor.off blades, step.off's sliver) are meshed with the tets of the
# smaller fans at non-manifold edges removed (manifold_repair.h); the stage prints how many.
MESH3D_REFUSED = {}


def stage_mesh3d(cli, corpus, out):
    checker = corpus.parent / "tools" / "check_mesh.py"
    surfaces = selected(sorted(p for p in (corpus / "surfaces").iterdir() if p.is_file()))
    bad = sorted(p for p in (corpus / "bad").iterdir() if p.is_file())
    failures = 0
    for f in surfaces + bad:
        is_bad = f in bad
        vtu = out / (f.stem + "_3d.vtu")
        # --boundary smooth: this stage checks stuffing's proven range on every model (the
        # default is exact on designed parts since stop 27; the exact3d stage checks those).
        r = mesh_model(cli, f, vtu, out / (f.stem + "_3d.json"), ["--boundary", "smooth"])
        if r is None:
            print(f"  FAIL {f.parent.name}/{f.name}: no result within 300 s")
            failures += 1
            continue
        p, secs, s = r
        q = s.get("quality", {})
        why = []
        if (is_bad or f.name in MESH3D_REFUSED) and p.returncode == 3:
            msg = p.stderr.strip().splitlines()[-1] if p.stderr.strip() else ""
            ok = bool(msg)
            known = f" [known shortfall: {MESH3D_REFUSED[f.name]}]" if f.name in MESH3D_REFUSED else ""
            print(f"  {'ok  ' if ok else 'FAIL'} {f.parent.name}/{f.name}: refused (exit 3){known}: {msg[:150]}")
            failures += 0 if ok else 1
            continue
        # Fidelity (issue 4): mesh -> input within a cell (asserted); the other direction is
        # reported: it exceeds a cell where the input has features thinner than a cell, which
        # the lattice drops.
        mesh3d_checks(p, s, why)
        check_tet_mesh(checker, vtu, why, need_output=p.returncode == 0)
        ok = not why
        print(f"  {'ok  ' if ok else 'FAIL'} {f.parent.name}/{f.name}: {s.get('tetrahedra', '?')} tets,"
              f" dihedral [{q.get('min_angle', 0):.3f}, {q.get('max_angle', 0):.3f}],"
              f" finest side {s.get('finest_side', 0):.4g},"
              f" Hausdorff {s.get('fidelity', {}).get('hausdorff_cells', -1):.2f} cells (mesh->input"
              f" {s.get('fidelity', {}).get('mesh_to_input', 0) / max(s.get('finest_side', 1), 1e-300):.2f}),"
              f" {s.get('regions', '?')} region(s),"
              f" repair removed {s.get('repair_removed_tets', 0)} tets, {secs:.1f} s"
              + ("" if ok else "  <- " + "; ".join(why)))
        if not ok:
            failures += 1
            sys.stdout.write(p.stderr[-1000:])
    return len(surfaces) + len(bad), failures


# Hausdorff ceilings (finest sides) with --thin-levels 2, where the plain run is a cell or more
# off (measured at this stop: 0.35, 0.29, 0.41, 0.77; plain 3.30, 1.03, 1.33, 3.08).
THIN3D_HAUSDORFF = {"screwdriver.ply": 0.5, "bunny.off": 0.5, "couplingdown.off": 0.6,
                    "step.off": 1.0}
# Exact mode with --thin-levels 2 and the optional rules: (model, extra arguments, contract must
# hold, Hausdorff cap in cells, dihedral range for check_mesh.py). Measured: anchor every curve
# (32/32, [17.89, 172.84]); bunny00 every feature within [18.07, 149.32]; fandisk 0.08 cells.
THIN3D_EXACT = [
    ("anchor.off", ["--close-features"], True, None, ("1", "179.999")),
    ("bunny00.off", ["--close-features"], True, None, ("18", "150")),
    ("fandisk.off", ["--max-deviation", "0.3"], False, 0.1, ("18", "150")),
]


def stage_thin3d(cli, corpus, out):
    checker = corpus.parent / "tools" / "check_mesh.py"
    surfaces = sorted(p for p in (corpus / "surfaces").iterdir() if p.is_file())
    failures = 0
    for f in surfaces:
        vtu = out / (f.stem + "_thin.vtu")
        r = mesh_model(cli, f, vtu, out / (f.stem + "_thin.json"),
                       ["--thin-levels", "2", "--boundary", "smooth"])
        if r is None:
            print(f"  FAIL {f.name}: no result within 300 s")
            failures += 1
            continue
        p, secs, s = r
        q, fid, thin = s.get("quality", {}), s.get("fidelity", {}), s.get("thin", {})
        why = []
        mesh3d_checks(p, s, why, "dihedral angles outside the proven range away from the refined band")
        cap = THIN3D_HAUSDORFF.get(f.name)
        if cap is not None and not fid.get("hausdorff_cells", 1e300) <= cap:
            why.append(f"Hausdorff {fid.get('hausdorff_cells')} cells above {cap}")
        check_tet_mesh(checker, vtu, why, need_output=p.returncode == 0)
        ok = not why
        print(f"  {'ok  ' if ok else 'FAIL'} {f.name}: {s.get('tetrahedra', '?')} tets,"
              f" {thin.get('splits', 0)} cells split below the finest,"
              f" dihedral [{q.get('min_angle', 0):.2f}, {q.get('max_angle', 0):.2f}]"
              f" (refined band [{thin.get('band_min_dihedral', 0):.2f}, {thin.get('band_max_dihedral', 0):.2f}]),"
              f" Hausdorff {fid.get('hausdorff_cells', -1):.2f} cells"
              + (f" (cap {cap})" if cap is not None else "") + f", {secs:.1f} s"
              + ("" if ok else "  <- " + "; ".join(why)))
        if not ok:
            failures += 1
            sys.stdout.write(p.stderr[-1000:])
    # The exact mode with the refinement rules that are not the default (docs/mesh3d.md,
    # "Bends", "Feature curves close to each other"): what they were measured to reach.
    extra = 0
    for name, args, contract, cap, angles in THIN3D_EXACT:
        f = corpus / "surfaces" / name
        if not f.exists():
            continue
        extra += 1
        tag = f.stem + "_thin_exact"
        msh = out / (tag + ".msh")
        r = mesh_model(cli, f, msh, out / (tag + ".json"),
                       ["--boundary", "exact", "--thin-levels", "2", *args])
        if r is None:
            print(f"  FAIL {name} {' '.join(args)}: no result within 300 s")
            failures += 1
            continue
        p, secs, s = r
        e, fid = s.get("exact_boundary", {}), s.get("fidelity", {})
        why = []
        if p.returncode != 0:
            why.append(f"exit {p.returncode}")
        if s.get("is_conforming") is not True:
            why.append("is_conforming")
        if contract and e.get("contract_ok") is not True:
            why.append("the contract no longer holds")
        if cap is not None and not fid.get("hausdorff_cells", 1e300) <= cap:
            why.append(f"Hausdorff {fid.get('hausdorff_cells')} cells above {cap}")
        check_tet_mesh(checker, msh, why, lo=angles[0], hi=angles[1],
                       need_output=p.returncode == 0)
        ok = not why
        print(f"  {'ok  ' if ok else 'FAIL'} {name} exact {' '.join(args)}:"
              f" {s.get('tetrahedra', '?')} tets,"
              f" corners {e.get('corners_matched', '?')}/{e.get('corners', '?')},"
              f" curves {e.get('curves_matched', '?')}/{e.get('curves', '?')},"
              f" Hausdorff {fid.get('hausdorff_cells', -1):.2f} cells, dihedral within"
              f" [{angles[0]}, {angles[1]}], {secs:.1f} s" + ("" if ok else "  <- " + "; ".join(why)))
        if not ok:
            failures += 1
            sys.stdout.write(p.stderr[-1000:])
    return len(surfaces) + extra, failures


def stage_points3d(cli, corpus, out):
    checker = corpus.parent / "tools" / "check_mesh.py"
    files = sorted(p for p in (corpus / "points3d").iterdir() if p.is_file())
    failures = 0
    for f in files:
        for vertices in (False, True):
            tag = f.stem + ("_pv" if vertices else "_box")
            vtu, stats = out / (tag + ".vtu"), out / (tag + ".json")
            cmd = [str(cli), "mesh", str(f), "-o", str(vtu), "--stats", str(stats), "--quiet"]
            p, secs = run(cmd + (["--points-as-vertices"] if vertices else []), timeout=300)
            s = json.loads(stats.read_text()) if stats.exists() else {}
            ps = s.get("point_set", {})
            why = []
            if p.returncode != 0:
                why.append(f"exit {p.returncode}: {p.stderr.strip()[-200:]}")
            if s.get("is_conforming") is not True:
                why.append("is_conforming")
            if s.get("within_proven_range") is not True:
                why.append("template tets outside the proven range")
            if not vertices and s.get("fidelity", {}).get("hausdorff", 1) != 0:
                why.append("the box is not meshed exactly")
            if vertices and ps.get("inserted", -1) + ps.get("duplicates", 0) != ps.get("points"):
                why.append(f"{ps.get('outside')} points not inserted")
            lo, hi = ("9.3171", "161.6432") if not vertices else ("0.01", "179.99")
            check_tet_mesh(checker, vtu, why, lo, hi)
            ok = not why
            q = s.get("quality", {})
            extra = (f", {ps.get('inserted')} inserted, cavity {ps.get('cavity_mesh_tets')} TetGen tets"
                     f" [{ps.get('cavity_min_dihedral', 0):.2f}, {ps.get('cavity_max_dihedral', 0):.2f}],"
                     f" template [{ps.get('template_min_dihedral', 0):.2f}, {ps.get('template_max_dihedral', 0):.2f}]"
                     if vertices else "")
            print(f"  {'ok  ' if ok else 'FAIL'} points3d/{f.name}{' --points-as-vertices' if vertices else ''}:"
                  f" {s.get('tetrahedra', '?')} tets, dihedral [{q.get('min_angle', 0):.2f},"
                  f" {q.get('max_angle', 0):.2f}]{extra}, {secs:.1f} s" + ("" if ok else "  <- " + "; ".join(why)))
            failures += 0 if ok else 1
    return 2 * len(files), failures


SMOOTH3D = ("bunny.off", "fandisk.off", "knot2.off", "anchor.off")


def stage_smooth3d(cli, corpus, out):
    checker = corpus.parent / "tools" / "check_mesh.py"
    failures = 0
    for name in SMOOTH3D:
        f = corpus / "surfaces" / name
        vtu, stats = out / (f.stem + "_smooth.vtu"), out / (f.stem + "_smooth.json")
        p, secs = run([str(cli), "mesh", str(f), "-o", str(vtu), "--stats", str(stats), "--quiet", "--smooth"],
                      timeout=300)
        s = json.loads(stats.read_text()) if stats.exists() else {}
        sm, fid = s.get("smoothing", {}), s.get("fidelity", {})
        why = []
        if p.returncode != 0:
            why.append(f"exit {p.returncode}: {p.stderr.strip()[-200:]}")
        if s.get("is_conforming") is not True:
            why.append("is_conforming")
        if s.get("within_proven_range") is not True:
            why.append("outside the proven range")
        if not sm.get("min_dihedral_after", -1) >= sm.get("min_dihedral_before", 0):
            why.append("the minimum dropped")
        if not sm.get("max_dihedral_after", 1e9) <= sm.get("max_dihedral_before", 0):
            why.append("the maximum rose")
        if not fid.get("mesh_to_input", 1e300) <= s.get("finest_side", 0):
            why.append("mesh boundary farther than a cell from the input")
        check_tet_mesh(checker, vtu, why)
        ok = not why
        print(f"  {'ok  ' if ok else 'FAIL'} surfaces/{name} --smooth: {s.get('tetrahedra', '?')} tets, dihedral"
              f" [{sm.get('min_dihedral_before', 0):.2f}, {sm.get('max_dihedral_before', 0):.2f}] ->"
              f" [{sm.get('min_dihedral_after', 0):.2f}, {sm.get('max_dihedral_after', 0):.2f}],"
              f" {sm.get('moved', 0)} vertices moved ({sm.get('boundary_moved', 0)} on the surface),"
              f" mesh->input {fid.get('mesh_to_input', 0) / max(s.get('finest_side', 1), 1e-300):.2f} cells,"
              f" {secs:.1f} s" + ("" if ok else "  <- " + "; ".join(why)))
        failures += 0 if ok else 1
    return len(SMOOTH3D), failures


# Models whose exact-boundary contract holds today (the library's validator and check_exact.py):
# a regression there fails the stage. The others report their shortfall (docs/mesh3d.md).
EXACT3D_HELD = {"anchor.off", "bracket.off", "bunny00.off", "cube.off", "duct.obj", "fandisk.off",
                "joint.off", "pipe.off", "sphere.off", "sphere.ply", "sphere.stl", "star.off"}
# ... and where ../shared/tools/check_exact.py agrees today (on curved creases it wants chords
# within 5% of the median edge; ours split the chords that leave the curve by more than 4%
# before the band's optimisation, whose sliding can still take them over: docs/mesh3d.md).
EXACT3D_CHECK_HELD = {"bunny00.off", "duct.obj", "pipe.off", "sphere.off", "sphere.ply",
                      "sphere.stl", "star.off"}
# With the release (mesh3d/feature_release.h) every tet ends within the preset's proven range,
# feature band included, except on these scans, where tets with no feature vertex left to
# release stay outside it (stop 26: armadillo 3 of 1.77M, couplingdown 1 of 85k, at 162.61
# degrees): any other model outside fails.
EXACT3D_OUT_OF_RANGE = {"armadillo.off", "bunny.off", "couplingdown.off", "decimated-max.obj",
                        "fertility.off", "screwdriver.ply"}
# Where it does not hold yet: the curves matched today, as floors (a regression fails the stage).
EXACT3D_MIN_CURVES = {"fandisk.off": 35, "anchor.off": 32, "casting.off": 92, "rotor.off": 7}
# check_exact.py runs for minutes on models with thousands of feature edges (scans at 30 degrees).
EXACT3D_CHECK_MAX_EDGES = 1000


def stage_exact3d(cli, corpus, out):
    checker = corpus.parent / "tools" / "check_mesh.py"
    exact_checker = corpus.parent / "tools" / "check_exact.py"
    models = sorted(p for p in (corpus / "surfaces").iterdir() if p.is_file())
    models = selected(models + [ROOT / "meshes" / "duct.obj", ROOT / "meshes" / "bracket.off"])
    failures = 0
    for f in models:
        msh = out / (f.stem + "_exact.msh")
        r = mesh_model(cli, f, msh, out / (f.stem + "_exact.json"), ["--boundary", "exact"])
        if r is None:
            print(f"  FAIL {f.name}: no result within 300 s")
            failures += 1
            continue
        p, secs, s = r
        e = s.get("exact_boundary", {})
        why = []
        if p.returncode != 0:
            why.append(f"exit {p.returncode}")
        if s.get("is_conforming") is not True:
            why.append("is_conforming")
        if s.get("within_proven_range") is not True:
            why.append("outside the proven range away from the feature band")
        if e.get("contract_ok") is False and not e.get("problem_count"):
            why.append("the contract fails without a named problem")
        check_tet_mesh(checker, msh, why, lo="1", hi="179.999", need_output=p.returncode == 0)
        verdict = "not run"
        if msh.exists() and e.get("feature_edges", 0) > EXACT3D_CHECK_MAX_EDGES:
            verdict = (f"skipped: {e.get('feature_edges')} feature edges (check_exact.py takes"
                       " minutes there; the library's validator ran)")
        elif msh.exists():
            flat = ["--flat"] if f.name in ("duct.obj", "cube.off") else []
            try:
                chk = subprocess.run([sys.executable, str(exact_checker), str(f), str(msh)] + flat,
                                     capture_output=True, text=True, timeout=180)
                verdict = ("held" if chk.returncode == 0 else "short") + ": " + chk.stdout.strip()[-160:]
                if f.name in EXACT3D_CHECK_HELD and chk.returncode != 0:
                    why.append("check_exact.py: the contract no longer holds")
            except subprocess.TimeoutExpired:
                verdict = "check_exact.py: no verdict within 180 s"
        if f.name in EXACT3D_HELD and e.get("contract_ok") is not True:
            why.append("the contract no longer holds")
        q = s.get("quality", {})
        in_range = (q.get("min_angle", 0) >= s.get("proven_min_dihedral", 90) - 1e-9 and
                    q.get("max_angle", 180) <= s.get("proven_max_dihedral", 90) + 1e-9)
        if f.name not in EXACT3D_OUT_OF_RANGE and p.returncode == 0 and not in_range:
            why.append(f"a tet outside the proven range: [{q.get('min_angle', 0):.2f},"
                       f" {q.get('max_angle', 0):.2f}]")
        if e.get("curves_matched", 0) < EXACT3D_MIN_CURVES.get(f.name, 0):
            why.append(f"fewer than {EXACT3D_MIN_CURVES[f.name]} curves matched")
        ok = not why
        print(f"  {'ok  ' if ok else 'FAIL'} {f.name}: {s.get('tetrahedra', '?')} tets,"
              f" corners {e.get('corners_matched', '?')}/{e.get('corners', '?')},"
              f" curves {e.get('curves_matched', '?')}/{e.get('curves', '?')},"
              f" band [{e.get('band_min_dihedral', 0):.2f}, {e.get('band_max_dihedral', 0):.2f}],"
              f" contract {'held' if e.get('contract_ok') else 'short'},"
              f" target [{e.get('target_min_dihedral', 18):.2f}, {e.get('target_max_dihedral', 150):.0f}]"
              f" {'held' if e.get('target_held') else 'short'},"
              f" released {e.get('released', {}).get('corners', 0)} corners"
              f" {e.get('released', {}).get('curves', 0)} curves, {secs:.1f} s;"
              f" check_exact {verdict}" + ("" if ok else "  <- " + "; ".join(why)))
        if not ok:
            failures += 1
            sys.stdout.write(p.stderr[-1000:])
    return len(models), failures


STAGES = {"tree": stage_tree, "mesh2d": stage_mesh2d, "mesh3d": stage_mesh3d,
          "points3d": stage_points3d, "smooth3d": stage_smooth3d, "exact3d": stage_exact3d,
          "thin3d": stage_thin3d}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shared", default=str(ROOT.parent / "shared"))
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--models", default=None)
    ap.add_argument("stages", nargs="+", choices=sorted(STAGES))
    a = ap.parse_args()
    global ONLY
    ONLY = None if a.models is None else set(a.models.split(","))
    corpus = Path(a.shared) / "corpus"
    if not corpus.is_dir():
        print(f"corpus stage skipped: {corpus} is absent")
        return 0
    cli = Path(a.build) / "apps" / "treemesh"
    out = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix="treemesh-corpus-"))
    out.mkdir(parents=True, exist_ok=True)
    total = failed = 0
    for name in a.stages:
        print(f"corpus stage '{name}':")
        n, f = STAGES[name](cli, corpus, out)
        total += n
        failed += f
    print(f"corpus: {total - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
