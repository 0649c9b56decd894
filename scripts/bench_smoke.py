#!/usr/bin/env python3
"""Runs `treemesh-bench SUB --quick` for each SUB and checks the output is one JSON object per
case with the keys every benchmark line must have. Timings are printed, never asserted."""
import json
import subprocess
import sys

KEYS = {"case", "ours_s", "peer", "peer_s", "ratio"}


def main():
    exe, subs = sys.argv[1], sys.argv[2:]
    for sub in subs:
        out = subprocess.run([exe, sub, "--quick"], check=True, capture_output=True, text=True).stdout
        rows = [json.loads(line) for line in out.splitlines() if line.strip()]
        if not rows or not all(KEYS <= r.keys() for r in rows):
            print(f"bench {sub}: malformed output:\n{out}")
            return 1
        for r in rows:
            print(f"  bench {r['case']}: ours {r['ours_s']:.4f} s, {r['peer']} {r['peer_s']:.4f} s,"
                  f" ratio {r['ratio']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
