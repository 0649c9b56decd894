// The lecture's point quadtree / octree for Python (treemesh._core.Quadtree / Octree; the
// Python class treemesh.Tree picks one by the points' dimension): build, balance, validators,
// neighbour finding, point queries, the leaves as arrays.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/pair.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "common.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/neighbour.h"
#include "treemesh/tree/orthtree.h"
#include "treemesh/tree/query.h"
#include "treemesh/tree/validate.h"

namespace treemesh::python {

namespace {

template <int Dim>
using Tree = tree::Orthtree<Dim>;

template <int Dim>
Vec<Dim> point_arg(const std::vector<double>& p, const char* what) {
  if (p.size() != static_cast<std::size_t>(Dim))
    throw ParameterError(std::string(what) + " must have " + std::to_string(Dim) +
                         " coordinates, not " + std::to_string(p.size()));
  Vec<Dim> v;
  for (int k = 0; k < Dim; ++k) v[k] = p[k];
  return v;
}

template <int Dim>
void check_node(const Tree<Dim>& t, tree::NodeId n) {
  if (n >= t.node_capacity())
    throw ParameterError("node " + std::to_string(n) + " does not exist (the tree has " +
                         std::to_string(t.node_capacity()) + " node slots)");
}

template <int Dim>
tree::OrthtreeParams tree_params(std::uint32_t capacity, int max_depth, nb::handle progress) {
  tree::OrthtreeParams p;
  p.capacity = capacity;
  p.max_depth = max_depth;
  p.progress = progress_bridge(progress);
  return p;
}

/// The leaves in leaf order: node id, lower corner, side, level, point count.
template <int Dim>
nb::dict leaves_dict(const Tree<Dim>& t) {
  std::vector<tree::NodeId> ids;
  std::vector<Vec<Dim>> lo;
  std::vector<double> side;
  std::vector<std::int32_t> level, count;
  t.for_each_leaf([&](tree::NodeId n) {
    const Box<Dim> b = t.cell(n);
    ids.push_back(n);
    lo.push_back(b.lo);
    side.push_back(b.hi[0] - b.lo[0]);
    level.push_back(t.node(n).level);
    count.push_back(static_cast<std::int32_t>(t.node(n).count));
  });
  nb::dict d;
  d["ids"] = to_numpy(std::move(ids));
  d["lo"] = to_numpy(std::move(lo));
  d["side"] = to_numpy(std::move(side));
  d["level"] = to_numpy(std::move(level));
  d["count"] = to_numpy(std::move(count));
  return d;
}

template <int Dim>
nb::dict node_dict(const Tree<Dim>& t, tree::NodeId n) {
  check_node(t, n);
  const auto& node = t.node(n);
  const Box<Dim> b = t.cell(n);
  nb::dict d;
  d["id"] = n;
  d["level"] = static_cast<int>(node.level);
  d["count"] = node.count;
  d["leaf"] = node.is_leaf();
  d["parent"] = node.parent == tree::kNoNode ? nb::none() : nb::cast(node.parent);
  std::vector<tree::NodeId> children;
  if (!node.is_leaf())
    for (int s = 0; s < Tree<Dim>::kChildren; ++s) children.push_back(t.child(n, s));
  d["children"] = children;
  d["lo"] = std::vector<double>(b.lo.begin(), b.lo.end());
  d["hi"] = std::vector<double>(b.hi.begin(), b.hi.end());
  std::vector<tree::PointId> pts;
  if (node.is_leaf()) t.for_each_point(n, [&](tree::PointId i) { pts.push_back(i); });
  d["points"] = pts;
  return d;
}

template <int Dim>
std::optional<tree::NodeId> neighbour_py(const Tree<Dim>& t, tree::NodeId n,
                                         const std::vector<int>& direction) {
  check_node(t, n);
  if (direction.size() != static_cast<std::size_t>(Dim))
    throw ParameterError("direction must have " + std::to_string(Dim) + " components");
  tree::Direction<Dim> d{};
  bool any = false;
  for (int k = 0; k < Dim; ++k) {
    if (direction[k] < -1 || direction[k] > 1)
      throw ParameterError("direction components must be -1, 0 or 1");
    d[k] = static_cast<std::int8_t>(direction[k]);
    any = any || direction[k] != 0;
  }
  if (!any) throw ParameterError("direction must not be zero");
  return tree::neighbour<Dim>(t, n, d);
}

/// (direction, neighbour node) for every direction of `kind` with a neighbour inside the root.
template <int Dim>
std::vector<std::pair<std::vector<int>, tree::NodeId>> neighbours_py(const Tree<Dim>& t,
                                                                     tree::NodeId n,
                                                                     const std::string& kind) {
  check_node(t, n);
  std::vector<std::pair<std::vector<int>, tree::NodeId>> out;
  for (const auto& d : tree::directions<Dim>(tree::parse_balance_kind(kind)))
    if (auto v = tree::neighbour<Dim>(t, n, d))
      out.emplace_back(std::vector<int>(d.begin(), d.end()), *v);
  return out;
}

template <int Dim>
void bind_orthtree(nb::module_& m, const char* name) {
  using T = Tree<Dim>;
  nb::class_<T>(m, name)
      .def_static(
          "build",
          [](const DoubleMatrix& pts, std::uint32_t capacity, int max_depth, nb::handle progress) {
            const auto p = points_from<Dim>(pts, "points");
            const auto params = tree_params<Dim>(capacity, max_depth, progress);
            return without_gil([&] { return T::build(p, params); });
          },
          nb::arg("points"), nb::arg("capacity"), nb::arg("max_depth"), nb::arg("progress").none())
      .def_static(
          "build_in_cube",
          [](const DoubleMatrix& pts, const std::vector<double>& origin, double side,
             std::uint32_t capacity, int max_depth) {
            const auto p = points_from<Dim>(pts, "points");
            const auto o = point_arg<Dim>(origin, "origin");
            const auto params = tree_params<Dim>(capacity, max_depth, nb::none());
            return without_gil([&] { return T::build(p, o, side, params); });
          },
          nb::arg("points"), nb::arg("origin"), nb::arg("side"), nb::arg("capacity"),
          nb::arg("max_depth"))
      .def(
          "balance",
          [](T& t, const std::string& kind, const std::string& algorithm, nb::handle progress) {
            tree::BalanceParams p;
            p.kind = tree::parse_balance_kind(kind);
            if (algorithm == "worklist")
              p.algorithm = tree::BalanceAlgorithm::worklist;
            else if (algorithm != "ripple")
              throw ParameterError("algorithm must be 'ripple' or 'worklist', not '" + algorithm +
                                   "'");
            p.progress = progress_bridge(progress);
            const tree::BalanceStats s = without_gil([&] { return tree::balance(t, p); });
            nb::dict d;
            d["splits"] = s.splits;
            d["nodes_before"] = s.nodes_before;
            d["nodes_after"] = s.nodes_after;
            return d;
          },
          nb::arg("kind"), nb::arg("algorithm"), nb::arg("progress").none())
      .def("is_valid", [](const T& t) { return tree::is_valid(t).message; })
      .def(
          "is_balanced",
          [](const T& t, const std::string& kind) {
            return tree::is_balanced(t, tree::parse_balance_kind(kind)).message;
          },
          nb::arg("kind"))
      .def("leaves", &leaves_dict<Dim>)
      .def("node", &node_dict<Dim>, nb::arg("id"))
      .def("neighbour", &neighbour_py<Dim>, nb::arg("id"), nb::arg("direction"))
      .def("neighbours", &neighbours_py<Dim>, nb::arg("id"), nb::arg("kind"))
      .def(
          "locate",
          [](const T& t, const std::vector<double>& p) -> std::optional<tree::NodeId> {
            const tree::NodeId n = t.locate(point_arg<Dim>(p, "point"));
            if (n == tree::kNoNode) return std::nullopt;
            return n;
          },
          nb::arg("point"))
      .def(
          "points_in_box",
          [](const T& t, const std::vector<double>& lo, const std::vector<double>& hi) {
            const Box<Dim> b{point_arg<Dim>(lo, "lo"), point_arg<Dim>(hi, "hi")};
            return to_numpy(tree::points_in_box(t, b));
          },
          nb::arg("lo"), nb::arg("hi"))
      .def(
          "nearest",
          [](const T& t, const std::vector<double>& q) -> std::optional<tree::PointId> {
            const tree::PointId i = tree::nearest_point(t, point_arg<Dim>(q, "query"));
            if (i == tree::kNoPoint) return std::nullopt;
            return i;
          },
          nb::arg("query"))
      .def(
          "insert",
          [](T& t, const std::vector<double>& p) { return t.insert(point_arg<Dim>(p, "point")); },
          nb::arg("point"))
      .def(
          "remove",
          [](T& t, tree::PointId i) {
            if (!t.is_live(i))
              throw ParameterError("point " + std::to_string(i) + " is not in the tree");
            t.remove(i);
          },
          nb::arg("id"))
      .def("points",
           [](const T& t) {
             std::vector<Vec<Dim>> p(t.point_id_count());
             for (tree::PointId i = 0; i < p.size(); ++i) p[i] = t.point(i);
             return to_numpy(std::move(p));
           })
      .def("live",
           [](const T& t) {
             std::vector<std::uint8_t> live(t.point_id_count());
             for (tree::PointId i = 0; i < live.size(); ++i) live[i] = t.is_live(i);
             return to_numpy(std::move(live));
           })
      .def(
          "leaf_of",
          [](const T& t, tree::PointId i) {
            if (!t.is_live(i))
              throw ParameterError("point " + std::to_string(i) + " is not in the tree");
            return t.leaf_of(i);
          },
          nb::arg("id"))
      .def_prop_ro("root", [](const T& t) { return t.root(); })
      .def_prop_ro("node_count", &T::node_count)
      .def_prop_ro("leaf_count", &T::leaf_count)
      .def_prop_ro("depth", &T::depth)
      .def_prop_ro("size", &T::size)
      .def_prop_ro("capacity", &T::capacity)
      .def_prop_ro("max_depth", &T::max_depth)
      .def_prop_ro(
          "origin",
          [](const T& t) { return std::vector<double>(t.origin().begin(), t.origin().end()); })
      .def_prop_ro("side", [](const T& t) { return t.side(); });
}

}  // namespace

void bind_tree(nb::module_& m) {
  bind_orthtree<2>(m, "Quadtree");
  bind_orthtree<3>(m, "Octree");
}

}  // namespace treemesh::python
