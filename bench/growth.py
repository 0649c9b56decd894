#!/usr/bin/env python3
"""Growth of the whole `treemesh mesh` command with the mesh size, against TetGen's command
(issue 12: seconds per tet flat within 1.5x from 1e5 to 3e7 tets, a plot ours against TetGen).

  bench/growth.py [--cli build/apps/treemesh] [--surface ../shared/corpus/surfaces/fandisk.off]
                  [--sizes 0.03125,0.015625,...] [--tetgen-max-tets 7e6] [--threads 1]
                  [--repeat R]
                  [--json OUT.jsonl [--append]] [--plot docs/img/bench-growth.png]

For each --min-size H: ours = `treemesh mesh SURFACE --min-size H -o OUT.vtu --threads T
--stats` with its default checks and output; TetGen = `tetgen -pq1.414 -a<V> -Q` on a copy of
SURFACE, with V = 2.2 x (enclosed volume) / (our tet count), the first guess of `treemesh-bench
whole` (TetGen's count lands within about 25 % of ours; both counts are reported, and seconds
per tet divide each program's own time by its own count). TetGen runs only while our count is
below --tetgen-max-tets. Both are child processes; wall time and peak RSS from wait4, best of R
runs each for meshes below 1e7 tets, one run above. One JSON
line per size; the plot shows microseconds per tet against tets for both, for every model in
the JSON file (--append adds this run's lines to it, e.g. one run per model).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(argv, log):
    """Wall seconds and peak RSS (bytes) of one child process."""
    with open(log, "wb") as out:
        t0 = time.monotonic()
        p = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT)
        _, status, ru = os.wait4(p.pid, 0)
        secs = time.monotonic() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"growth.py: {' '.join(map(str, argv))} failed ({p.returncode}):\n" +
                 Path(log).read_text(errors="replace")[-2000:])
    return secs, ru.ru_maxrss * 1024


def enclosed_volume(off):
    """Volume inside a closed, outward OFF surface (divergence theorem)."""
    toks = [t for line in Path(off).read_text().splitlines()
            for t in line.split("#")[0].split()]
    assert toks[0] == "OFF", f"{off}: not an OFF file"
    nv, nf = int(toks[1]), int(toks[2])
    v = [tuple(map(float, toks[4 + 3 * i:7 + 3 * i])) for i in range(nv)]
    k, vol = 4 + 3 * nv, 0.0
    for _ in range(nf):
        n = int(toks[k])
        f = [int(x) for x in toks[k + 1:k + 1 + n]]
        k += 1 + n
        a = v[f[0]]
        for i in range(1, n - 1):
            b, c = v[f[i]], v[f[i + 1]]
            vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                    a[2] * (b[0] * c[1] - b[1] * c[0])) / 6
    return abs(vol)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default=str(ROOT / "build/apps/treemesh"))
    ap.add_argument("--surface", default=str(ROOT.parent / "shared/corpus/surfaces/fandisk.off"))
    ap.add_argument("--sizes", default="0.03125,0.015625,0.0078125,0.00390625,0.001953125")
    ap.add_argument("--tetgen", default="tetgen")
    ap.add_argument("--tetgen-max-tets", type=float, default=7e6)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=1, help="best of R below 1e7 tets")
    ap.add_argument("--json", default="")
    ap.add_argument("--append", action="store_true", help="add to --json instead of replacing it")
    ap.add_argument("--plot", default="")
    a = ap.parse_args()
    vol = enclosed_volume(a.surface)
    rows = []
    with tempfile.TemporaryDirectory(prefix="treemesh-growth-") as tmp:
        tmp = Path(tmp)
        # TetGen's own copy, without comments (its OFF reader aborts on a '#' line).
        surf = tmp / Path(a.surface).name
        text = Path(a.surface).read_text()
        if surf.suffix.lower() == ".off":
            text = "".join(line.split("#")[0].rstrip() + "\n" for line in text.splitlines()
                           if line.split("#")[0].strip())
        surf.write_text(text)
        for h in [float(x) for x in a.sizes.split(",")]:
            stats = tmp / "stats.json"
            best = None
            for rep in range(max(1, a.repeat)):
                s, peak = run([a.cli, "mesh", a.surface, "--min-size", repr(h), "-o",
                               str(tmp / "out.vtu"), "--threads", str(a.threads), "--stats",
                               str(stats), "--quiet"], tmp / "ours.log")
                st = json.loads(stats.read_text())
                n = st["tetrahedra"]
                for f in tmp.glob("out*"):
                    f.unlink()
                if best is None or s < best[0]:
                    best = (s, peak, st)
                if n > 1e7:
                    break
            s, peak, st = best
            row = {"case": f"growth/{Path(a.surface).stem}@{h}", "min_size": h,
                   "threads": a.threads, "ours_tets": n, "ours_s": round(s, 3),
                   "ours_us_per_tet": round(1e6 * s / n, 4), "ours_peak_bytes": peak,
                   "ours_bytes_per_tet": round(peak / n, 1),
                   "ours_stage_s": {k: round(v, 3) for k, v in st["seconds"].items()}}
            if n <= a.tetgen_max_tets and shutil.which(a.tetgen):
                vmax = 2.2 * vol / n
                tbest = None
                for rep in range(max(1, a.repeat) if n <= 1e7 else 1):
                    ts, tpeak = run([a.tetgen, "-pq1.414", f"-a{vmax:.4g}", "-Q", str(surf)],
                                    tmp / "tetgen.log")
                    ele = surf.with_suffix(".1.ele")
                    tn = int(ele.open().readline().split()[0])
                    for f in tmp.glob(surf.stem + ".1.*"):
                        f.unlink()
                    if tbest is None or ts < tbest[0]:
                        tbest = (ts, tpeak)
                ts, tpeak = tbest
                row.update({"peer": f"tetgen -pq1.414 -a{vmax:.4g}", "peer_tets": tn,
                            "peer_s": round(ts, 3), "peer_us_per_tet": round(1e6 * ts / tn, 4),
                            "peer_peak_bytes": tpeak, "peer_bytes_per_tet": round(tpeak / tn, 1),
                            "ratio": round((n / s) / (tn / ts), 2)})
            rows.append(row)
            print(json.dumps(row), flush=True)
    if a.json:
        with open(a.json, "a" if a.append else "w") as out:
            out.write("".join(json.dumps(r) + "\n" for r in rows))
        rows = [json.loads(line) for line in Path(a.json).read_text().splitlines() if line]
    if a.plot:
        plot(rows, a.plot)


def plot(rows, path):
    """Microseconds per tet against tets, ours and TetGen's, one colour per model."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import ScalarFormatter
    fig, ax = plt.subplots(figsize=(6.8, 4.2), dpi=110)
    models = sorted({r["case"].split("/")[1].split("@")[0] for r in rows})
    for i, model in enumerate(models):
        mine = sorted((r for r in rows if r["case"].startswith(f"growth/{model}@")),
                      key=lambda r: r["ours_tets"])
        colour = f"C{i}"
        threads = mine[0]["threads"]
        ax.plot([r["ours_tets"] for r in mine], [r["ours_us_per_tet"] for r in mine], "o-",
                color=colour, label=f"{model}: treemesh mesh --threads {threads}")
        peer = [r for r in mine if "peer_tets" in r]
        if peer:
            ax.plot([r["peer_tets"] for r in peer], [r["peer_us_per_tet"] for r in peer], "s--",
                    color=colour, label=f"{model}: tetgen -pq1.414 -a<V>")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(ScalarFormatter())
    ax.yaxis.set_minor_formatter(ScalarFormatter())
    ax.set_xlabel("tetrahedra")
    ax.set_ylabel("microseconds per tet (whole command)")
    ax.set_title("Whole command: time per tet against mesh size")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    print(f"wrote {path}")

if __name__ == "__main__":
    main()
