"""treemesh.Tree against brute force: the leaves partition the root and hold the points, the
balance holds for every kind, neighbours touch, queries agree, updates keep the invariants."""
import itertools

import numpy as np
import pytest
import treemesh


def clustered(n, dim, seed=1):
    rng = np.random.default_rng(seed)
    return np.vstack([rng.normal(0.3, 0.02, (n // 2, dim)), rng.random((n - n // 2, dim))])


@pytest.mark.parametrize("dim", [2, 3])
def test_leaves_partition_the_root_and_hold_every_point(dim):
    pts = clustered(500, dim)
    t = treemesh.Tree(pts, capacity=2)
    assert t.is_valid() == "" and t.size == 500 and t.dim == dim
    L = t.leaves()
    assert len(L["ids"]) == t.leaf_count
    assert abs(np.sum(L["side"] ** dim) - t.side ** dim) < 1e-9 * t.side ** dim
    assert L["count"].sum() == 500 and L["count"].max() <= 2
    assert np.all(L["level"] <= t.depth)
    for i in range(0, 500, 37):  # each point lies in its leaf's cell
        node = t.node(t.leaf_of(i))
        assert node["leaf"] and i in node["points"]
        assert np.all(np.array(node["lo"]) <= pts[i]) and np.all(pts[i] <= np.array(node["hi"]))


@pytest.mark.parametrize("dim,kind", [(2, "face"), (2, "corner"), (3, "face"), (3, "face_edge"),
                                      (3, "corner")])
def test_balance_makes_every_touching_pair_of_leaves_differ_by_one_level(dim, kind):
    t = treemesh.Tree(clustered(300, dim), capacity=1)
    assert t.is_balanced(kind) != ""  # clustered points: unbalanced before
    st = t.balance(kind)
    assert st["splits"] > 0 and st["nodes_after"] > st["nodes_before"]
    assert t.is_balanced(kind) == "" and t.is_valid() == ""
    # Brute force: leaves whose closed cells touch with contact of the kind's codimension.
    L = t.leaves()
    lo, side, level = L["lo"], L["side"], L["level"]
    hi = lo + side[:, None]
    max_codim = {"face": 1, "face_edge": 2, "corner": dim}[kind]
    for a in range(len(lo)):
        touch = np.all((lo <= hi[a] + 1e-12) & (lo[a] <= hi + 1e-12), axis=1)
        overlap = np.sum(np.minimum(hi, hi[a]) - np.maximum(lo, lo[a]) > 1e-12, axis=1)
        codim = dim - overlap
        near = touch & (codim >= 1) & (codim <= max_codim)
        assert np.all(np.abs(level[near] - level[a]) <= 1), a
    assert t.balance(kind)["splits"] == 0  # idempotent


def test_worklist_and_ripple_give_the_same_tree():
    pts = clustered(200, 2)
    a, b = treemesh.Tree(pts), treemesh.Tree(pts)
    a.balance("corner", algorithm="ripple")
    b.balance("corner", algorithm="worklist")
    assert np.array_equal(np.sort(a.leaves()["lo"], axis=0), np.sort(b.leaves()["lo"], axis=0))


def test_neighbours_share_a_face_and_are_not_finer():
    t = treemesh.Tree(clustered(200, 2))
    t.balance("face")
    for leaf in t.leaves()["ids"][::7]:
        me = t.node(leaf)
        lo, hi = np.array(me["lo"]), np.array(me["hi"])
        for (dx, dy), n in t.neighbours(leaf, "face").items():
            nb = t.node(n)
            assert nb["level"] <= me["level"]
            nlo, nhi = np.array(nb["lo"]), np.array(nb["hi"])
            axis, sign = (0, dx) if dx else (1, dy)
            assert (nlo[axis] == hi[axis]) if sign > 0 else (nhi[axis] == lo[axis])
            other = 1 - axis
            assert nlo[other] <= lo[other] and hi[other] <= nhi[other]
        north = t.neighbour(leaf, (0, 1))
        assert north == t.neighbours(leaf).get((0, 1))
    assert t.neighbour(t.root, (1, 0)) is None
    with pytest.raises(treemesh.ParameterError, match="direction"):
        t.neighbour(t.root, (2, 0))


@pytest.mark.parametrize("dim", [2, 3])
def test_box_and_nearest_queries_agree_with_brute_force(dim):
    pts = clustered(400, dim, seed=5)
    t = treemesh.Tree(pts, capacity=3)
    rng = np.random.default_rng(9)
    for _ in range(20):
        a, b = rng.random(dim), rng.random(dim)
        lo, hi = np.minimum(a, b), np.maximum(a, b)
        want = np.nonzero(np.all((pts >= lo) & (pts <= hi), axis=1))[0]
        assert np.array_equal(np.sort(t.points_in_box(lo, hi)), want)
        q = rng.random(dim) * 1.2 - 0.1
        d = np.linalg.norm(pts - q, axis=1)
        assert d[t.nearest(q)] == d.min()
    assert t.locate(pts[0]) == t.leaf_of(0)


def test_insert_and_remove_keep_the_tree_valid():
    pts = clustered(100, 2)
    t = treemesh.Tree(pts, origin=(-1.0, -1.0), side=4.0)
    assert t.side == 4.0 and np.array_equal(t.origin, [-1, -1])
    i = t.insert((0.5, 0.25))
    assert i == 100 and t.size == 101 and t.is_valid() == ""
    assert t.nearest((0.5, 0.25)) == i
    for k in range(0, 100, 3):
        t.remove(k)
    assert t.is_valid() == "" and t.size == 101 - 34
    assert not t.live[0] and t.live[1]
    with pytest.raises(treemesh.ParameterError, match="point 0 is not in the tree"):
        t.remove(0)
    with pytest.raises(treemesh.InputError):
        t.insert((10.0, 10.0))  # outside the root cube


def test_bad_trees_raise_with_the_library_messages():
    with pytest.raises(treemesh.InputError, match="identical"):
        treemesh.Tree(np.ones((3, 2)))
    with pytest.raises(treemesh.InputError, match="non-finite|NaN|not finite"):
        treemesh.Tree(np.array([[0, 0], [np.nan, 1.0]]))
    with pytest.raises(treemesh.ParameterError, match="capacity"):
        treemesh.Tree(np.random.default_rng(0).random((5, 2)), capacity=0)
    with pytest.raises(treemesh.ParameterError, match="cannot be represented"):
        treemesh.Tree(np.random.default_rng(0).random((5, 2)), max_depth=60)
    with pytest.raises(treemesh.ParameterError):
        treemesh.Tree(np.random.default_rng(0).random((5, 2))).balance("edgy")
    with pytest.raises(treemesh.InputError, match="\\(n, 2 or 3\\)"):
        treemesh.Tree(np.zeros((4, 4)))
