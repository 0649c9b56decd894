"""treemesh: finite-element meshes from balanced quadtrees and octrees (docs/python.md).

    mesh_surface(vertices, faces, ...)   closed triangle surface -> tetrahedral Mesh
    mesh_pslg(vertices, segments, ...)   planar straight-line graph -> triangle Mesh
    mesh_points(points, ...)             2D / 3D point set -> Mesh of its (enlarged) box
    read(path)                           any file the CLI reads: Mesh, Surface, Pslg or points
    Tree(points, ...)                    the lecture's quadtree / octree

Errors are treemesh.Error subclasses with the library's messages: ParameterError (a bad
parameter), InputError (unusable input; ParseError for a malformed file, with .file and .line),
IoError (files), CheckError (a validator rejected the library's own result: a bug).

The meshers run without the GIL. progress=callable(stage, done, total) is called from the
meshing thread as the library reports (Ctrl-C interrupts there). The library is
single-threaded: there is no threads= option.
"""
from . import _arrays, _core
from ._core import CheckError, Error, InputError, IoError, ParameterError, ParseError
from ._io import Pslg, Surface, read
from ._mesh import Mesh
from ._tree import Tree

__all__ = ["mesh_surface", "mesh_pslg", "mesh_points", "read", "Mesh", "Surface", "Pslg", "Tree",
           "PRESETS", "Error", "ParameterError", "InputError", "ParseError", "IoError",
           "CheckError"]
__version__ = "0.1.0"

#: The stuffing presets and their proven dihedral-angle ranges (degrees).
PRESETS = {
    "min_dihedral_safe": (9.3171, 161.6432),
    "max_dihedral_safe": (9.0551, 160.5331),
    "min_dihedral_unsafe": (10.7843, 164.7373),
    "max_dihedral_unsafe": (8.9716, 158.7403),
}


def _threads(threads):
    """The threads= keyword: None or 0 all cores, else at least 1."""
    if threads is None:
        return 0
    if isinstance(threads, bool) or int(threads) != threads or threads < 0:
        raise _core.ParameterError(f"threads must be None or an integer >= 0, not {threads!r}")
    return int(threads)


def _options3d(min_size, max_size, preset, boundary, feature_angle, feature_edges, smooth, check,
               nv, threads=None, thin_levels=0, max_deviation=0.0, close_features=False,
               retry_levels=2, release_rounds=3):
    o = _core._Mesh3dOptions()
    if (isinstance(release_rounds, bool) or int(release_rounds) != release_rounds
            or not 0 <= release_rounds <= 8):
        raise _core.ParameterError(
            f"release_rounds must be an integer in [0, 8], not {release_rounds!r}")
    o.release_rounds = int(release_rounds)
    o.close_features = bool(close_features)
    if (isinstance(retry_levels, bool) or int(retry_levels) != retry_levels
            or not 0 <= retry_levels <= 8):
        raise _core.ParameterError(f"retry_levels must be an integer in [0, 8], not {retry_levels!r}")
    o.retry_levels = int(retry_levels)
    o.max_deviation = float(max_deviation)
    if not (o.max_deviation >= 0 and o.max_deviation <= 100):
        raise _core.ParameterError(f"max_deviation must be in [0, 100], not {max_deviation!r}")
    if isinstance(thin_levels, bool) or int(thin_levels) != thin_levels:
        raise _core.ParameterError(f"thin_levels must be an integer in [0, 8], not {thin_levels!r}")
    o.thin_levels = int(thin_levels)
    o.min_size = 0.0 if min_size is None else float(min_size)
    o.max_size = 0.0 if max_size is None else float(max_size)
    o.preset = preset
    o.boundary = "" if boundary is None else boundary
    o.feature_angle = float(feature_angle)
    o.feature_edges = _arrays.optional(feature_edges, _arrays.indices, "feature_edges", 2)
    o.smooth = bool(smooth)
    o.check = bool(check)
    o.threads = _threads(threads)
    return o


def mesh_surface(vertices, faces=None, *, min_size=None, max_size=None,
                 preset="min_dihedral_safe", groups=None, group_names=None, boundary=None,
                 feature_angle=30.0, feature_edges=None, smooth=False, size_function=None,
                 progress=None, check=True, threads=None, thin_levels=0, max_deviation=0.0,
                 close_features=False, retry_levels=2, release_rounds=3):
    """Tetrahedral mesh of the inside of a closed triangle surface (the CLI's `treemesh mesh
    SURFACE`; docs/mesh3d.md).

    vertices       (n, 3) coordinates, or a treemesh.Surface (then faces, groups and
                   group_names come from it)
    faces          (m, 3) vertex indices (0-based)
    min_size       bound on the finest cell side (a power of two is used); None: bounding box
                   / 32, halved up to twice while the boundary comes out non-manifold
    max_size       largest cell side anywhere (None: no bound)
    preset         stuffing parameters: one of treemesh.PRESETS; every dihedral angle lies in
                   its proven range (boundary="smooth")
    groups         (m,) integer group of each face (default: connected components); they become
                   the mesh's boundary_tags
    group_names    names of the groups (list: group g -> group_names[g]; or dict)
    boundary       "exact" (corners, creases and group borders kept;
                   docs/mesh3d.md#exact-boundaries) or "smooth" (stuffing's boundary); None
                   (default): as the CLI chooses: exact when groups meet along an edge,
                   feature_edges are given or the creases have a corner every 4 cells or
                   fewer (a designed part's), else smooth (a scan's noise creases);
                   stats["boundary"] says which ran
    feature_angle  exact: crease threshold in degrees (0: off)
    feature_edges  exact: (k, 2) extra feature edges (vertex index pairs)
    smooth         run the optional smoothing pass
    size_function  callable(point (3,) array) -> local size bound (called under the GIL: slow
                   on big meshes)
    progress       callable(stage, done, total)
    check          run the validator is_conforming (a failure raises CheckError)
    threads        threads of the parallel stages (None or 0: all cores); the mesh is the same,
                   bit for bit, for every count
    thin_levels    local refinement: up to this many levels (0-8) below the finest side where
                   the surface comes closer to itself than two cells (the CLI's --thin-levels;
                   docs/mesh3d.md#local-refinement-near-thin-parts---thin-levels-n)
    max_deviation  with thin_levels: also refine where the surface near a cell deviates from
                   flat by more than this fraction of the cell's side (fillets, soft creases;
                   the CLI's --max-deviation; 0: off)
    close_features with thin_levels and boundary="exact": also refine where feature curves come
                   closer to each other than two cells (the CLI's --close-features)
    retry_levels   exact boundary, thin_levels 0: where 1-16 corners and curves are missed (in a
                   first run of at most 1M tets), mesh
                   again with thin_levels=retry_levels, close_features=True and keep the run that
                   misses fewer (the CLI's --retry-levels; 0: off); stats "retry_tried",
                   "retry_kept"
    release_rounds exact boundary: where a tet stays outside the preset's proven dihedral range,
                   free a corner or curve vertex of it (that feature counts as missed) and
                   optimise again, up to this many times (the CLI's --release-rounds; 0: keep
                   every matched feature); stats "released_corners", "released_curves"
    Raises InputError for a surface that is not closed (the defect and where), ParameterError
    for bad parameters."""
    source = ""
    if isinstance(vertices, Surface):
        s = vertices
        source = s.source
        vertices, faces = s.vertices, s.faces
        groups = s.groups if groups is None else groups
        group_names = s.group_names if group_names is None else group_names
    if faces is None:
        raise _core.ParameterError("mesh_surface needs faces (or a treemesh.Surface)")
    v = _arrays.coords(vertices, "vertices", (3,))
    f = _arrays.indices(faces, "faces", 3)
    g = _arrays.optional(groups, _arrays.ints, "groups", len(f))
    names = _group_name_list(group_names)
    o = _options3d(min_size, max_size, preset, boundary, feature_angle, feature_edges, smooth,
                   check, len(v), threads, thin_levels, max_deviation, close_features,
                   retry_levels, release_rounds)
    return Mesh._from_core(_core.mesh_surface(v, f, g, names, source, o, size_function, progress))


def _group_name_list(names):
    if names is None:
        return []
    if isinstance(names, dict):
        if not names:
            return []
        out = [""] * (max(int(k) for k in names) + 1)
        for k, n in names.items():
            if int(k) < 0:
                raise _core.ParameterError(f"group_names: group {k} is negative")
            out[int(k)] = str(n)
        return out
    return [str(n) for n in names]


def mesh_pslg(vertices, segments=None, *, holes=None, regions=None, segment_markers=None,
              max_size=None, min_angle=30.0, convex_hull=False, size_function=None,
              progress=None, check=True, threads=None):
    """Triangle mesh of a planar straight-line graph (the CLI's `treemesh mesh IN.poly`;
    docs/mesh2d.md): quadtree templates (45-45-90 degrees) away from the input, constrained
    Delaunay refinement next to it; octilinear integer input is meshed exactly (45/90 only).

    vertices         (n, 2) coordinates, or a treemesh.Pslg (then the rest comes from it)
    segments         (s, 2) vertex index pairs (0-based); they bound the domain
    holes            (h, 2) seed points of holes
    regions          (r, 4) rows (x, y, region, max_area): region seeds with their attribute
                     (the cells' region) and area bound (negative: none)
    segment_markers  (s,) integer markers -> the mesh's boundary_tags
    max_size         largest cell side and strip edge length (None: no bound)
    min_angle        angle target of the strip refinement, degrees, in (0, 35)
    convex_hull      mesh the convex hull (Triangle's -c); hull edges get marker 1
    size_function    callable(point (2,) array) -> local size bound
    progress, check, threads  as mesh_surface (check: is_conforming and respects_input)"""
    source = _core._PslgSource()
    if isinstance(vertices, Pslg):
        p = vertices
        if p.source is not None:
            source = p.source
        vertices, segments = p.vertices, p.segments
        holes = p.holes if holes is None else holes
        regions = p.regions if regions is None else regions
        segment_markers = p.segment_markers if segment_markers is None else segment_markers
    if segments is None:
        raise _core.ParameterError("mesh_pslg needs segments (or a treemesh.Pslg)")
    v = _arrays.coords(vertices, "vertices", (2,))
    s = _arrays.indices(segments, "segments", 2)
    o = _options2d(max_size, min_angle, convex_hull, check, threads)
    h = None if holes is None or len(holes) == 0 else _arrays.coords(holes, "holes", (2,))
    r = None if regions is None or len(regions) == 0 else _arrays.coords(regions, "regions", (4,))
    m = _arrays.optional(segment_markers, _arrays.ints, "segment_markers", len(s))
    return Mesh._from_core(_core.mesh_pslg(v, s, m, h, r, source, o, size_function, progress))


def _options2d(max_size, min_angle, convex_hull, check, threads=None):
    o = _core._Mesh2dOptions()
    o.max_size = 0.0 if max_size is None else float(max_size)
    o.min_angle = float(min_angle)
    o.convex_hull = bool(convex_hull)
    o.check = bool(check)
    o.threads = _threads(threads)
    return o


def mesh_points(points, *, margin=0.1, domain=None, points_as_vertices=False,
                cavity_tetgen="pq1.414", min_size=None, max_size=None, min_angle=30.0,
                preset="min_dihedral_safe", smooth=False, progress=None, check=True,
                threads=None):
    """Mesh of a point set's domain, graded by the points (the CLI's `treemesh mesh POINTS`).

    points              (n, 2) or (n, 3): the dimension picks the mesher
    margin              the domain is the bounding box grown by margin * its larger side (3D:
                        its sides snapped to the finest grid; boundary tags 0..5 = xmin, xmax,
                        ymin, ymax, zmin, zmax)
    2D: every point is a mesh vertex; max_size, min_angle as mesh_pslg.
    3D: domain           a treemesh.Surface to mesh inside instead of the box
        points_as_vertices  make every point inside a mesh vertex (TetGen meshes a cavity
                        around them, cavity_tetgen = its switches)
        min_size, max_size, preset, smooth as mesh_surface.
    progress, check, threads  as mesh_surface."""
    x = _arrays.coords(points, "points", (2, 3))
    if x.shape[1] == 2:
        if domain is not None or points_as_vertices:
            raise _core.ParameterError("domain and points_as_vertices are for 3D point sets")
        return Mesh._from_core(_core.mesh_points2(x, float(margin),
                                                  _options2d(max_size, min_angle, False, check,
                                                             threads),
                                                  progress))
    dv = df = None
    if domain is not None:
        if not isinstance(domain, Surface):
            raise _core.ParameterError("domain must be a treemesh.Surface")
        dv = _arrays.coords(domain.vertices, "domain vertices", (3,))
        df = _arrays.indices(domain.faces, "domain faces", 3)
    o = _options3d(min_size, max_size, preset, "smooth", 30.0, None, smooth, check, len(x),
                   threads)
    return Mesh._from_core(_core.mesh_points3(x, dv, df, float(margin), bool(points_as_vertices),
                                              str(cavity_tetgen), o, progress))
