"""treemesh.read and the input types it returns besides Mesh: Surface and Pslg."""
import os
from dataclasses import dataclass, field

import numpy as np

from . import _core
from ._mesh import Mesh

_SURFACES = (".off", ".obj", ".stl", ".smesh")
_POINTS = (".xyz", ".txt", ".csv")
_MESHES = (".vtu", ".ele", ".mesh")


@dataclass
class Surface:
    """A closed triangle surface: the 3D mesher's input. groups: the face group of each
    triangle (OBJ g/o/usemtl, STL solids, PLY face tags, .smesh markers, .msh physical groups;
    connected components when the file has none); group_names[g] names group g ("" unnamed)."""
    vertices: np.ndarray
    faces: np.ndarray
    groups: np.ndarray = None
    group_names: list = field(default_factory=list)
    source: str = ""  # the file it came from: messages then start "FILE: "


@dataclass
class Pslg:
    """A planar straight-line graph (Triangle's .poly): the 2D mesher's input. regions rows are
    (x, y, region, max_area)."""
    vertices: np.ndarray
    segments: np.ndarray
    segment_markers: np.ndarray = None
    holes: np.ndarray = None
    regions: np.ndarray = None
    source: object = None  # the file it came from (messages then say "FILE:LINE: ...")


def _surface(path):
    d = _core.read_surface(path)
    return Surface(d["vertices"], d["faces"], d["groups"], list(d["tag_names"]), path)


def _ply_has_faces(path):
    with open(path, "rb") as f:
        for raw in f:
            words = raw.decode("latin-1").split()
            if words[:1] == ["end_header"]:
                return False
            if len(words) >= 3 and words[0] == "element" and words[1] in ("face", "tristrips"):
                return int(words[2]) > 0
    return False


def _poly_is_3d(path):
    with open(path, "rb") as f:
        for raw in f:
            words = raw.decode("latin-1").split("#")[0].split()
            if words:
                return len(words) > 1 and words[1] == "3"
    return False


def read(path, kind=None):
    """Reads any file the CLI reads, by its extension (as the CLI decides):

    Mesh     .vtu, .msh with tetrahedra or 2D triangles, .ele, .node with a .ele beside, .mesh
    Surface  .off .obj .stl .smesh, .ply with faces, 3D .poly, .msh holding a triangle surface
    Pslg     2D .poly
    points   .xyz .txt .csv, .node without .ele, .ply without faces: an (n, 2|3) float64 array

    kind = "mesh" | "surface" | "pslg" | "points" overrides the guess. Raises ParseError
    ("FILE:LINE: what") for malformed files, IoError when a file cannot be read,
    ParameterError for an unknown extension."""
    path = os.fspath(path)
    if kind is None:
        kind = _guess(path)
    if kind == "mesh":
        return Mesh._from_core(_core.read_mesh(path), stats={})
    if kind == "surface":
        return _surface(path)
    if kind == "pslg":
        d = _core.read_poly(path)
        return Pslg(d["vertices"], d["segments"], d["segment_markers"], d["holes"], d["regions"],
                    d["source"])
    if kind == "points":
        d = _core.read_points(path)
        return d["points"][:, : d["dim"]]
    raise _core.ParameterError(f"kind must be 'mesh', 'surface', 'pslg' or 'points', not {kind!r}")


def _guess(path):
    ext = os.path.splitext(path)[1].lower()
    if ext in _MESHES:
        return "mesh"
    if ext in _SURFACES:
        return "surface"
    if ext in _POINTS:
        return "points"
    if not os.path.exists(path):
        return "mesh" if ext == ".msh" else "points" if ext in (".node", ".ply") else "pslg"
    if ext == ".msh":
        try:
            _core.mesh_file_dimension(path)
            return "mesh"
        except _core.InputError as e:
            if "triangle surface in 3D" in str(e):
                return "surface"
            raise
    if ext == ".node":
        return "mesh" if os.path.exists(path[: -len(ext)] + ".ele") else "points"
    if ext == ".ply":
        return "surface" if _ply_has_faces(path) else "points"
    if ext == ".poly":
        return "surface" if _poly_is_3d(path) else "pslg"
    return "mesh"  # the library names the unknown extension
