#!/usr/bin/env python3
"""No pipeline stage reaches up (docs/architecture.md, "Module map"): every
`#include "treemesh/MODULE/..."` in lib/treemesh/FOLDER/ must name FOLDER itself or a module
below it in the order

    core < geometry < tree < surface, pslg < lattice < stuffing < check < mesh2d, mesh3d < peers

with `fem` on core and geometry alone, and `io` (both ends of the pipeline: readers and writers)
on core, geometry, tree (leaves), check (quality arrays) and fem (fields), and `distributed`
(the MPI mesher) on the 3D chain and io. Prints each violation (file, line, include) and exits 1; a folder the table does not
know is a violation too, so a new module has to be placed in it.
usage: check_module_layers.py SOURCE_DIR"""
import re
import sys
from pathlib import Path

RANK = {"core": 0, "geometry": 1, "tree": 2, "surface": 3, "pslg": 3, "lattice": 4,
        "stuffing": 5, "check": 6, "mesh2d": 7, "mesh3d": 7, "peers": 8}
# Modules outside the chain: the modules each may include.
OWN = {"fem": {"core", "geometry"},
       "io": {"core", "geometry", "tree", "check", "fem"},
       # the MPI mesher (its own library, TREEMESH_MPI): the 3D chain and the file writers
       "distributed": {"core", "geometry", "tree", "surface", "lattice", "stuffing", "check",
                       "mesh3d", "io"}}


def allowed(folder, module):
    if module == folder:
        return True
    if folder in OWN:
        return module in OWN[folder]
    if folder not in RANK or module not in RANK:
        return False
    return RANK[module] < RANK[folder]


def main():
    lib = Path(sys.argv[1]) / "lib" / "treemesh"
    include = re.compile(r'^\s*#\s*include\s+"treemesh/([a-z0-9_]+)/')
    bad = []
    files = 0
    for path in sorted(lib.glob("*/**/*")):
        if path.suffix not in (".h", ".cpp") or not path.is_file():
            continue
        files += 1
        folder = path.relative_to(lib).parts[0]
        if folder not in RANK and folder not in OWN:
            bad.append(f"{path.relative_to(lib.parent.parent)}: folder '{folder}' is in no layer")
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = include.match(line)
            if m and not allowed(folder, m.group(1)):
                bad.append(f"{path.relative_to(lib.parent.parent)}:{n}: {folder} includes "
                           f"{m.group(1)} ({line.strip()})")
    for b in bad:
        print(b)
    print(f"{files} files, {len(bad)} includes that reach up")
    return 1 if bad or files == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
