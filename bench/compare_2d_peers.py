#!/usr/bin/env python3
"""Compares `treemesh mesh` with Triangle (the `triangle` Python module, pip) and Gmsh (the
`gmsh` CLI, Debian package) on the same .poly at about the same triangle count, in one run.

  bench/compare_2d_peers.py [--cli build/apps/treemesh] [--poly ../shared/corpus/poly2d/A.poly]
                            [--sizes H1,H2,...] [--peers triangle,gmsh]

Ours: `treemesh mesh POLY -s H --no-check --stats`, time = the library's mesh stage (seconds.mesh:
refinement, templates, strip, assembly). Triangle: triangulate(..., "pq30a<A>") with the area
bound A calibrated (untimed) so its count matches ours, time = the call. Gmsh: a .geo of the same
PSLG (curve loops from the segments), `gmsh -2 -clmax S` with S calibrated likewise, time = the
process wall time (includes its start-up, about 0.05 s). Angles of every mesh by the same formula.
Prints one JSON object per peer and size; peers that are not installed are skipped with a note.

  bench/compare_2d_peers.py --whole [--triangle-bin PATH] [--poly ...] [--sizes ...]

The whole command as a user times it (issue 12): ours = `treemesh mesh POLY -s H -o OUT.vtu`
with its default checks and output, Triangle = the `triangle -pq30a<A> -Q POLY` C program
(writes .node/.ele/.poly; `--triangle-bin`, default `triangle` on PATH), A calibrated (untimed)
to our count; both child processes, best of `--repeat` wall times, peak RSS from wait4. Without
the C program the wheel's triangulate() call is timed instead (no process start, no output:
flattering to Triangle). rate_ratio = (our triangles / our s) / (Triangle's / its s): >= 1 meets
the issue's 2D target.
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def read_poly(path):
    rows = [l.split("#")[0].split() for l in Path(path).read_text().splitlines()]
    rows = [r for r in rows if r]
    nv, _, na, nm = (int(x) for x in (rows[0] + ["0", "0", "0"])[:4])
    verts = np.array([[float(r[1]), float(r[2])] for r in rows[1:1 + nv]])
    first = int(rows[1][0])
    k = 1 + nv
    ns = int(rows[k][0])
    segs = np.array([[int(r[1]) - first, int(r[2]) - first] for r in rows[k + 1:k + 1 + ns]])
    k += 1 + ns
    nh = int(rows[k][0])
    holes = np.array([[float(r[1]), float(r[2])] for r in rows[k + 1:k + 1 + nh]]).reshape(-1, 2)
    return verts, segs, holes


def angles(points, tris):
    p = points[tris]
    out = []
    for i in range(3):
        a, b, c = p[:, i], p[:, (i + 1) % 3], p[:, (i + 2) % 3]
        u, v = b - a, c - a
        cross = np.abs(u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0])
        out.append(np.degrees(np.arctan2(cross, (u * v).sum(axis=1))))
    a = np.stack(out, axis=1)
    return float(a.min()), float(a.max())


def ours(cli, poly, h, tmp):
    stats = tmp / "ours.json"
    out = tmp / "ours.vtu"
    subprocess.run([cli, "mesh", poly, "-s", repr(h), "-o", str(out), "--no-check", "-q",
                    "--stats", str(stats)], check=True)
    s = json.loads(stats.read_text())
    return s["seconds"]["mesh"], s["triangles"], s["quality"]["min_angle"], s["quality"]["max_angle"]


def timed_child(cmd, cwd=None, tmp=None):
    """Wall seconds and peak RSS (MB) of one child process. The peak comes from /usr/bin/time
    when it is there (wait4 in this process would count the forked copy of the Python process
    before exec), else None."""
    gnu_time = shutil.which("time") or ("/usr/bin/time" if os.path.exists("/usr/bin/time") else None)
    rss_file = None
    if gnu_time and tmp is not None:
        rss_file = Path(tmp) / "rss.txt"
        cmd = [gnu_time, "-f", "%M", "-o", str(rss_file)] + list(cmd)
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, stdout=subprocess.DEVNULL, check=True)
    dt = time.perf_counter() - t0
    mb = float(rss_file.read_text().split()[-1]) / 1024.0 if rss_file else None
    return dt, mb


def whole_ours(cli, poly, h, tmp, repeat):
    out, stats = tmp / "whole.vtu", tmp / "whole.json"
    cmd = [cli, "mesh", poly, "-s", repr(h), "-o", str(out), "-q", "--stats", str(stats)]
    runs = [timed_child(cmd, tmp=tmp) for _ in range(repeat)]
    s = json.loads(stats.read_text())
    best = min(runs)
    return best[0], best[1], s["triangles"], s["quality"]["min_angle"], s["seconds"]


def whole_triangle(binary, poly, area, tmp, repeat):
    """(seconds, MB, triangles, min angle) of `triangle -pq30a<area> -Q`, best of repeat."""
    work = tmp / "tri"
    work.mkdir(exist_ok=True)
    shutil.copy(poly, work / "in.poly")
    cmd = [binary, "-pq30a%.15f" % area, "-Q", "in.poly"]
    runs = [timed_child(cmd, cwd=work, tmp=tmp) for _ in range(repeat)]
    pts = np.loadtxt(work / "in.1.node", comments="#", skiprows=1, usecols=(0, 1, 2))
    tris = np.loadtxt(work / "in.1.ele", comments="#", skiprows=1, usecols=(1, 2, 3), dtype=np.int64)
    order = np.argsort(pts[:, 0])  # node numbers (0- or 1-based) -> rows
    index = np.empty(int(pts[:, 0].max()) + 1, dtype=np.int64)
    index[pts[order, 0].astype(np.int64)] = order
    tris = index[tris]
    pts = pts[:, 1:]
    best = min(runs)
    return best[0], best[1], len(tris), angles(pts, tris)[0]


def whole_mode(a):
    binary = a.triangle_bin or shutil.which("triangle")
    verts, segs, holes = read_poly(a.poly)
    tmp = Path(tempfile.mkdtemp(prefix="treemesh-whole-"))
    for h in (float(x) for x in a.sizes.split(",")):
        o_s, o_mb, o_n, o_min, o_sec = whole_ours(a.cli, a.poly, h, tmp, a.repeat)
        row = {"case": f"whole2d/{Path(a.poly).stem}/h={h}", "max_size": h, "ours_s": o_s,
               "ours_mb": o_mb, "ours_triangles": o_n, "ours_min_angle": o_min,
               "ours_stages_s": {k: o_sec[k] for k in ("mesh", "check", "quality", "write")}}
        area = h * h / 2
        if binary:
            for _ in range(3):  # calibrate the count (untimed)
                _, _, n, _ = whole_triangle(binary, a.poly, area, tmp, 1)
                area *= n / o_n
            t_s, t_mb, t_n, t_min = whole_triangle(binary, a.poly, area, tmp, a.repeat)
            row.update({"peer": "triangle -pq30a (C program, whole process)", "peer_s": t_s,
                        "peer_mb": t_mb})
        else:
            for _ in range(3):
                _, n, _, _ = run_triangle(verts, segs, holes, area)
                area *= n / o_n
            t_s, t_n, t_min, _ = min((run_triangle(verts, segs, holes, area)
                                      for _ in range(a.repeat)), key=lambda r: r[0])
            row.update({"peer": "triangle wheel triangulate() call only", "peer_s": t_s})
        row.update({"peer_triangles": t_n, "peer_min_angle": t_min,
                    "rate_ratio": (o_n / o_s) / (t_n / t_s)})
        print(json.dumps(row), flush=True)
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


def run_triangle(verts, segs, holes, area):
    import triangle
    data = {"vertices": verts, "segments": segs}
    if len(holes):
        data["holes"] = holes
    t0 = time.perf_counter()
    m = triangle.triangulate(data, "pq30a%.15f" % area)  # Triangle's switches take no exponent
    dt = time.perf_counter() - t0
    mn, mx = angles(m["vertices"], m["triangles"])
    return dt, len(m["triangles"]), mn, mx


def loops(segs):
    """Closed loops of a PSLG whose vertices all have degree 2."""
    adj = {}
    for i, (a, b) in enumerate(segs):
        adj.setdefault(a, []).append((b, i))
        adj.setdefault(b, []).append((a, i))
    used, out = set(), []
    for start in range(len(segs)):
        if start in used:
            continue
        loop, (a, b) = [], segs[start]
        loop.append((a, b)); used.add(start)
        cur = b
        while cur != a:
            nxt = [(w, i) for (w, i) in adj[cur] if i not in used]
            if not nxt:
                return None
            w, i = nxt[0]
            loop.append((cur, w)); used.add(i)
            cur = w
        out.append(loop)
    return out


def run_gmsh(gmsh, verts, segs, size, tmp):
    ls = loops(segs)
    if ls is None:
        return None
    geo = [f"Point({i + 1}) = {{{float(x)!r}, {float(y)!r}, 0}};" for i, (x, y) in enumerate(verts)]
    lid = 0
    loop_ids = []
    for k, loop in enumerate(ls):
        ids = []
        for a, b in loop:
            lid += 1
            geo.append(f"Line({lid}) = {{{int(a) + 1}, {int(b) + 1}}};")
            ids.append(lid)
        geo.append(f"Curve Loop({k + 1}) = {{{', '.join(map(str, ids))}}};")
        loop_ids.append(k + 1)
    # The loop with the largest area is the outline, the others holes (A.poly-like inputs).
    def area(loop):
        pts = verts[[a for a, _ in loop]]
        return abs(np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])) / 2
    order = sorted(range(len(ls)), key=lambda k: -area(ls[k]))
    geo.append(f"Plane Surface(1) = {{{', '.join(str(loop_ids[k]) for k in order)}}};")
    (tmp / "in.geo").write_text("\n".join(geo) + "\n")
    t0 = time.perf_counter()
    subprocess.run([gmsh, "-2", str(tmp / "in.geo"), "-clmax", repr(size), "-format", "msh4",
                    "-o", str(tmp / "g.msh")], check=True, capture_output=True)
    dt = time.perf_counter() - t0
    import meshio
    m = meshio.read(str(tmp / "g.msh"))
    tris = np.concatenate([c.data for c in m.cells if c.type == "triangle"])
    mn, mx = angles(m.points[:, :2], tris)
    return dt, len(tris), mn, mx


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=str(ROOT / "build" / "apps" / "treemesh"))
    ap.add_argument("--poly", default=str(ROOT.parent / "shared" / "corpus" / "poly2d" / "A.poly"))
    ap.add_argument("--sizes", default="0.003,0.0012")
    ap.add_argument("--peers", default="triangle,gmsh", help="comma list of triangle, gmsh")
    ap.add_argument("--whole", action="store_true",
                    help="whole processes: treemesh mesh -o OUT.vtu (default checks) vs triangle")
    ap.add_argument("--triangle-bin", default=None, help="--whole: Triangle's C program")
    ap.add_argument("--repeat", type=int, default=3, help="--whole: best of this many runs")
    a = ap.parse_args()
    if a.whole:
        return whole_mode(a)
    verts, segs, holes = read_poly(a.poly)
    peers = set(a.peers.split(","))
    gmsh = shutil.which("gmsh") if "gmsh" in peers else None
    try:
        import triangle  # noqa: F401
        have_triangle = "triangle" in peers
    except ImportError:
        have_triangle = False
        print("note: Triangle skipped (pip install triangle)", file=sys.stderr)
    if not gmsh:
        print("note: Gmsh skipped (apt-get install gmsh)", file=sys.stderr)
    tmp = Path(tempfile.mkdtemp(prefix="treemesh-peers-"))
    for h in (float(x) for x in a.sizes.split(",")):
        o_s, o_n, o_min, o_max = ours(a.cli, a.poly, h, tmp)
        base = {"input": Path(a.poly).name, "max_size": h, "ours_s": o_s, "ours_triangles": o_n,
                "ours_min_angle": o_min, "ours_max_angle": o_max}
        if have_triangle:
            area = h * h / 2
            for _ in range(2):  # calibrate the count (untimed)
                _, n, _, _ = run_triangle(verts, segs, holes, area)
                area *= n / o_n
            best = min((run_triangle(verts, segs, holes, area) for _ in range(3)), key=lambda r: r[0])
            print(json.dumps({**base, "case": f"peers2d/{Path(a.poly).stem}/h={h}", "peer": "Triangle -pq30",
                              "peer_s": best[0], "ratio": best[0] / o_s, "peer_triangles": best[1],
                              "peer_min_angle": best[2], "peer_max_angle": best[3]}), flush=True)
        if gmsh:
            size = h * 1.3
            for _ in range(2):
                r = run_gmsh(gmsh, verts, segs, size, tmp)
                if r is None:
                    break
                size *= math.sqrt(r[1] / o_n)
            if r is not None:
                r = run_gmsh(gmsh, verts, segs, size, tmp)
                print(json.dumps({**base, "case": f"peers2d/{Path(a.poly).stem}/h={h}", "peer": "Gmsh -2",
                                  "peer_s": r[0], "ratio": r[0] / o_s, "peer_triangles": r[1],
                                  "peer_min_angle": r[2], "peer_max_angle": r[3]}), flush=True)
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
