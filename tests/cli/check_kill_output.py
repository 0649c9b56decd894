#!/usr/bin/env python3
"""Outputs are never half-written: `treemesh mesh` is killed with SIGKILL (no clean-up can run)
at times spread over its output stage, and after every kill the output directory holds either
nothing or the complete set of files, which then reads back. The output stage is found from the
CLI's own progress line ("[output] ..."), shown on a terminal, so the kills land in it however
loaded the machine is. Usage: check_kill_output.py TREEMESH_CLI SOURCE_DIR WORK_DIR"""
import json
import os
import pty
import shutil
import signal
import subprocess
import sys
import time

cli, src, work = sys.argv[1:4]
surface = os.path.join(src, "meshes", "torus.off")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
STATS = os.path.join(work, "stats.json")


def start(out_path, extra):
    """The CLI with its stderr on a pseudo-terminal (so it draws its progress line)."""
    master, slave = pty.openpty()
    p = subprocess.Popen([cli, "mesh", surface, "-o", out_path, "--min-size", "0.05",
                          "--stats", STATS] + extra,
                         stdout=subprocess.DEVNULL, stderr=slave, stdin=subprocess.DEVNULL)
    os.close(slave)
    return p, master


def wait_for_output_stage(p, master):
    """Reads the progress line until the output stage starts; False if the run ended first."""
    seen = b""
    while b"[output]" not in seen:
        try:
            chunk = os.read(master, 4096)
        except OSError:
            return False
        if not chunk:
            return False
        seen = seen[-64:] + chunk
    return True


failures = []
cases = (("m.vtu", [], {"m.vtu", "m_boundary.vtu", "m.pvd"}),
         ("m.vtu", ["--compress"], {"m.vtu", "m_boundary.vtu", "m.pvd"}),
         ("m.msh", [], {"m.msh"}))
for out_name, extra, complete in cases:
    full = os.path.join(work, "full")
    os.makedirs(full, exist_ok=True)
    p, master = start(os.path.join(full, out_name), extra)
    reached = wait_for_output_stage(p, master)
    rc = p.wait()
    os.close(master)
    if rc != 0 or not reached:
        sys.exit(f"the uninterrupted run failed (exit {rc}, output stage seen: {reached})")
    with open(STATS) as f:
        write_s = json.load(f)["seconds"]["write"]
    killed_in_output = 0
    delays = [write_s * k / 7 for k in range(8)]
    for k, delay in enumerate(delays):
        d = os.path.join(work, f"kill-{k}")
        os.makedirs(d)
        p, master = start(os.path.join(d, out_name), extra)
        if wait_for_output_stage(p, master):
            time.sleep(delay)
            if p.poll() is None:
                p.send_signal(signal.SIGKILL)
                killed_in_output += 1
        rc = p.wait()
        os.close(master)
        names = set(os.listdir(d))
        if names and names != complete:
            # Killed during the commit: its renaming child (io/atomic_file.h) outlives the CLI by
            # a few system calls and completes the set; look again once it has.
            time.sleep(0.5)
            names = set(os.listdir(d))
        if names and names != complete:
            failures.append(f"{out_name} {extra} killed {delay:.4f} s into its output (exit "
                            f"{rc}): left {sorted(names)}")
        elif names:
            q = subprocess.run([cli, "quality", os.path.join(d, out_name), "--json"],
                               capture_output=True, text=True)
            if q.returncode != 0:
                failures.append(f"{out_name} {extra}: the complete files do not read back: "
                                f"{q.stderr.strip()}")
        shutil.rmtree(d)
    print(f"{out_name} {' '.join(extra)}: output stage {write_s:.3f} s; {len(delays)} runs, "
          f"{killed_in_output} killed during it")
    if killed_in_output < len(delays) // 2:
        failures.append(f"{out_name} {extra}: only {killed_in_output} of {len(delays)} runs were "
                        "killed during the output stage; the test did not exercise interruption")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("no killed run left a partial output")
