"""treemesh.Tree: the lecture's point quadtree (2D) / octree (3D) (docs/tree.md)."""
import numpy as np

from . import _arrays, _core

BALANCE_KINDS = ("face", "face_edge", "corner")


class Tree:
    """A point quadtree / octree with bucket capacity and depth limit.

    Tree(points, capacity=1, max_depth=32)       root: the smallest aligned power-of-two cube
                                                 around the points
    Tree(points, origin=..., side=..., ...)      a given root cube (side a power of two)

    Nodes are integer ids (root: tree.root); points keep their input index as id (inserts
    append). Child slot s of a node covers the half of axis a given by bit a of s."""

    def __init__(self, points, *, capacity=1, max_depth=32, origin=None, side=None, progress=None):
        x = _arrays.coords(points, "points", (2, 3))
        cls = _core.Quadtree if x.shape[1] == 2 else _core.Octree
        if capacity < 0 or max_depth < 0:
            raise _core.ParameterError(f"capacity and max_depth must not be negative "
                                       f"({capacity}, {max_depth})")
        if (origin is None) != (side is None):
            raise _core.ParameterError("give both origin and side, or neither")
        if origin is None:
            self._t = cls.build(x, int(capacity), int(max_depth), progress)
        else:
            self._t = cls.build_in_cube(x, [float(c) for c in origin], float(side), int(capacity),
                                        int(max_depth))
        self.dim = x.shape[1]

    # ---- structure ----
    root = property(lambda self: self._t.root)
    node_count = property(lambda self: self._t.node_count)
    leaf_count = property(lambda self: self._t.leaf_count)
    depth = property(lambda self: self._t.depth)
    size = property(lambda self: self._t.size, doc="number of live points")
    capacity = property(lambda self: self._t.capacity)
    max_depth = property(lambda self: self._t.max_depth)
    origin = property(lambda self: np.array(self._t.origin))
    side = property(lambda self: self._t.side, doc="side of the root cube")

    def __repr__(self):
        return (f"<treemesh.Tree {self.dim}D: {self.size} points, {self.node_count} nodes, "
                f"{self.leaf_count} leaves, depth {self.depth}>")

    def leaves(self):
        """The leaves as arrays: {"ids", "lo" (lower corners, (L, dim)), "side", "level",
        "count" (points in the leaf)}; hi = lo + side."""
        return self._t.leaves()

    def node(self, node_id):
        """One node: {"id", "level", "count", "leaf", "parent", "children", "lo", "hi",
        "points" (ids, for a leaf)}."""
        return self._t.node(int(node_id))

    @property
    def points(self):
        """(n, dim) coordinates of every point id (removed ones included: see live)."""
        return self._t.points()

    @property
    def live(self):
        return self._t.live().astype(bool)

    # ---- balance and validators ----
    def balance(self, kind="face", *, algorithm="ripple", progress=None):
        """2:1 balance for `kind` in BALANCE_KINDS (face: the lecture's definition; face_edge;
        corner); algorithm "ripple" (default) or "worklist" (the lecture's, same tree).
        Returns {"splits", "nodes_before", "nodes_after"}."""
        return self._t.balance(kind, algorithm, progress)

    def is_valid(self):
        """"" when the invariants hold (points in their leaves, capacity, partition), else why."""
        return self._t.is_valid()

    def is_balanced(self, kind="face"):
        """"" when 2:1 balanced for `kind`, else the first offending pair."""
        return self._t.is_balanced(kind)

    # ---- neighbours ----
    def neighbour(self, node_id, direction):
        """The lecture's neighbour finding: the deepest node no deeper than `node_id` covering
        the cell next to it in `direction` (dim components in {-1, 0, 1}, e.g. (0, 1) north),
        or None outside the root."""
        return self._t.neighbour(int(node_id), [int(d) for d in direction])

    def neighbours(self, node_id, kind="face"):
        """{direction tuple: node id} over the directions of `kind` that stay inside the root."""
        return {tuple(d): n for d, n in self._t.neighbours(int(node_id), kind)}

    # ---- queries and updates ----
    def locate(self, point):
        """The leaf whose cell holds `point` (None outside the root)."""
        return self._t.locate([float(c) for c in point])

    def points_in_box(self, lo, hi):
        """Ids of the live points in the closed box [lo, hi]."""
        return self._t.points_in_box([float(c) for c in lo], [float(c) for c in hi])

    def nearest(self, query):
        """Id of the live point nearest to `query` (None for an empty tree)."""
        return self._t.nearest([float(c) for c in query])

    def insert(self, point):
        """Inserts a point inside the root cube, splitting as needed; returns its id."""
        return self._t.insert([float(c) for c in point])

    def remove(self, point_id):
        """Removes a point, merging leaves that become small enough."""
        self._t.remove(int(point_id))

    def leaf_of(self, point_id):
        return self._t.leaf_of(int(point_id))
