"""The Mesh class: a triangle (2D) or tetrahedral (3D) mesh as numpy arrays, as the meshers
return it and the mesh files hold it."""
import numpy as np

from . import _arrays, _core

_FORMATS = (".vtu", ".msh", ".node", ".ele", ".mesh")


class Mesh:
    """A simplex mesh.

    points         (n, dim) float64 vertex coordinates
    cells          (c, dim + 1) uint32: triangles (counter-clockwise) / tetrahedra (positive)
    boundary       (b, dim) uint32: boundary edges / triangles (outward; plus interior
                   constrained segments in 2D)
    boundary_tags  (b,) int32: the segment marker (2D) or the surface group (3D) of each facet
    tag_names      {tag: name} of the named boundary groups (OBJ groups, STL solids, ...)
    cell_data      {"region": (c,) int32, "min_angle", "max_angle", "quality": (c,) float64}
                   (angles in degrees: interior in 2D, dihedral in 3D; quality = radius ratio)
    region_names   {region: name}
    stats          what the mesher reported (empty for a mesh read from a file)
    """

    def __init__(self, points, cells, *, cell_region=None, boundary=None, boundary_tags=None,
                 region_names=None, tag_names=None, stats=None):
        self.points = np.asarray(points, dtype=np.float64)
        if self.points.ndim != 2 or self.points.shape[1] not in (2, 3):
            raise _core.InputError(f"points must be an (n, 2) or (n, 3) array, not of shape "
                                   f"{self.points.shape}")
        d = self.points.shape[1]
        self.cells = np.asarray(cells if cells is not None else np.zeros((0, d + 1)), dtype=np.uint32)
        self.boundary = np.asarray(boundary if boundary is not None else np.zeros((0, d)),
                                   dtype=np.uint32)
        self.boundary_tags = np.asarray(
            boundary_tags if boundary_tags is not None else np.zeros(len(self.boundary)),
            dtype=np.int32)
        region = np.asarray(cell_region if cell_region is not None else np.zeros(len(self.cells)),
                            dtype=np.int32)
        self.region_names = dict(region_names or {})
        self.tag_names = dict(tag_names or {})
        self.stats = dict(stats or {})
        self._region = region
        self._quality = None

    @classmethod
    def _from_core(cls, d, stats=None):
        return cls(d["points"], d["cells"], cell_region=d["region"], boundary=d["boundary"],
                   boundary_tags=d["markers"], region_names=d["region_names"],
                   tag_names=d["marker_names"], stats=stats if stats is not None else d.get("stats"))

    @property
    def dim(self):
        return self.points.shape[1]

    @property
    def cell_type(self):
        """meshio's name of the cells: "triangle" or "tetra"."""
        return "triangle" if self.dim == 2 else "tetra"

    @property
    def facet_type(self):
        return "line" if self.dim == 2 else "triangle"

    def __repr__(self):
        kind = "triangles" if self.dim == 2 else "tetrahedra"
        return (f"<treemesh.Mesh {self.dim}D: {len(self.points)} points, {len(self.cells)} {kind}, "
                f"{len(self.boundary)} boundary facets>")

    def _arrays(self):
        a = _core._MeshArrays()
        a.points = _arrays.coords(self.points, "points", (self.dim,))
        a.cells = _arrays.indices(self.cells, "cells", self.dim + 1)
        a.region = _arrays.ints(self._region, "cell region", len(self.cells))
        a.boundary = _arrays.indices(self.boundary, "boundary", self.dim)
        a.markers = _arrays.ints(self.boundary_tags, "boundary tags", len(self.boundary))
        a.region_names = {int(k): str(v) for k, v in self.region_names.items()}
        a.marker_names = {int(k): str(v) for k, v in self.tag_names.items()}
        return a

    def _cell_quality(self):
        if self._quality is None:
            self._quality = _core.quality(self._arrays())
        return self._quality

    @property
    def cell_data(self):
        q = self._cell_quality()
        return {"region": self._region, "min_angle": q["cell_min_angle"],
                "max_angle": q["cell_max_angle"], "quality": q["cell_radius_ratio"]}

    def quality(self):
        """The quality report (as `treemesh quality`): cells, degenerate, inverted, min_angle,
        max_angle, mean_min_angle (degrees; dihedral in 3D), min_radius_ratio,
        mean_radius_ratio, max_aspect_ratio, histogram_edges / histogram_counts (per-cell
        smallest angle, 5-degree bins)."""
        q = self._cell_quality()
        return {k: v for k, v in q.items() if not k.startswith("cell_")}

    def is_conforming(self):
        """The library's validator (check/conformity.h): "" when conforming, else why not."""
        return _core.conformity(self._arrays())

    def write(self, path, *, boundary_file=True, quality_data=True, order=1):
        """Writes the mesh in the format of the extension, as the CLI does: .vtu (+ OUT_boundary.vtu
        and OUT.pvd), .msh (Gmsh 4.1), .node (+ .ele, .edge / .face), .mesh (Medit); all or
        nothing. Group names go to every format. order=2: 6-node triangles / 10-node tets
        (.vtu, .msh, .node/.ele; straight edge midpoints, cells only)."""
        path = str(path)
        _core.write_mesh(path, self._arrays(), boundary_file, quality_data, int(order))

    def to_meshio(self):
        """A meshio.Mesh as meshio reads the .msh we write: cells and boundary facets as two
        blocks, cell_data "gmsh:physical" / "gmsh:geometrical" = region + 1 / tag + 1, and
        field_data {name: [tag + 1, dim]} for the named regions and groups (so scikit-fem's
        from_meshio names the boundaries). Needs meshio."""
        import meshio

        cells = [(self.cell_type, self.cells.astype(np.int64))]
        phys = [self._region.astype(np.int64) + 1]
        if len(self.boundary):
            cells.append((self.facet_type, self.boundary.astype(np.int64)))
            phys.append(self.boundary_tags.astype(np.int64) + 1)
        field = {}
        for tag, name in self.region_names.items():
            field[name] = np.array([tag + 1, self.dim])
        for tag, name in self.tag_names.items():
            field[name if name not in field else name + " (marker)"] = np.array([tag + 1, self.dim - 1])
        pts = self.points if self.dim == 3 else np.column_stack([self.points, np.zeros(len(self.points))])
        return meshio.Mesh(pts, cells, cell_data={"gmsh:physical": phys, "gmsh:geometrical": phys},
                           field_data=field)

    def to_pyvista(self):
        """A pyvista.UnstructuredGrid of the cells with CellData region, min_angle, max_angle,
        quality; FieldData names the groups as in .vtu. Needs pyvista."""
        import pyvista

        n = self.dim + 1
        conn = np.hstack([np.full((len(self.cells), 1), n, dtype=np.int64),
                          self.cells.astype(np.int64)]).ravel()
        vtk_type = 5 if self.dim == 2 else 10  # VTK_TRIANGLE, VTK_TETRA
        types = np.full(len(self.cells), vtk_type, dtype=np.uint8)
        pts = self.points if self.dim == 3 else np.column_stack([self.points, np.zeros(len(self.points))])
        g = pyvista.UnstructuredGrid(conn, types, pts)
        for k, v in self.cell_data.items():
            g.cell_data[k] = v
        for tag, name in self.tag_names.items():
            g.field_data[name] = np.array([tag, self.dim - 1], dtype=np.int32)
        return g

    def boundary_facets(self, tag_or_name):
        """The boundary facets (rows of `boundary`) of one group, by tag or by name."""
        tag = tag_or_name
        if isinstance(tag_or_name, str):
            tags = [t for t, n in self.tag_names.items() if n == tag_or_name]
            if not tags:
                raise _core.ParameterError(f"no boundary group named '{tag_or_name}' (named: "
                                           f"{', '.join(sorted(self.tag_names.values())) or 'none'})")
            tag = tags[0]
        return self.boundary[self.boundary_tags == tag]
