#!/usr/bin/env python3
"""Corpus stage of CI: runs the treemesh CLI on the models in ../shared/corpus and checks the
results. Skips (exit 0, with a message) when the corpus is absent.

  scripts/corpus_check.py [--shared DIR] [--build DIR] [--out DIR] STAGE...
  stages: tree   every point set in corpus/points2d and points3d through
                 `treemesh tree --balance face`: exit code 0, is_valid and is_balanced true.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run(cmd, timeout=600):
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    return p, time.time() - t0


def stage_tree(cli, corpus, out):
    files = sorted(p for d in ("points2d", "points3d") for p in (corpus / d).glob("*") if p.is_file())
    failures = 0
    for f in files:
        vtu = out / (f.stem + ".tree.vtu")
        stats = out / (f.stem + ".tree.json")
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


STAGES = {"tree": stage_tree}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--shared", default=str(ROOT.parent / "shared"))
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--out", default=None)
    ap.add_argument("stages", nargs="+", choices=sorted(STAGES))
    a = ap.parse_args()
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
