#include "treemesh/tree/query.h"

#include <limits>
#include <queue>

namespace treemesh::tree {

template <int Dim>
std::vector<PointId> points_in_box(const Orthtree<Dim>& t, const Box<Dim>& box,
                                   QueryStats* stats) {
  std::vector<PointId> out;
  QueryStats st;
  if (t.root() != kNoNode) {
    std::vector<NodeId> stack{t.root()};
    while (!stack.empty()) {
      const NodeId n = stack.back();
      stack.pop_back();
      ++st.nodes_visited;
      if (t.node(n).count == 0 || !t.cell(n).intersects(box)) continue;
      if (t.is_leaf(n)) {
        t.for_each_point(n, [&](PointId i) {
          ++st.points_tested;
          if (box.contains(t.point(i))) out.push_back(i);
        });
      } else {
        for (int s = Orthtree<Dim>::kChildren - 1; s >= 0; --s) stack.push_back(t.child(n, s));
      }
    }
  }
  if (stats) *stats = st;
  return out;
}

template <int Dim>
PointId nearest_point(const Orthtree<Dim>& t, const typename Orthtree<Dim>::Point& q, QueryStats* stats) {
  QueryStats st;
  PointId best = kNoPoint;
  double best_d = std::numeric_limits<double>::infinity();
  if (t.root() != kNoNode && t.size() > 0) {
    using Entry = std::pair<double, NodeId>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> pq;
    pq.push({t.cell(t.root()).squared_distance(q), t.root()});
    while (!pq.empty()) {
      const auto [d, n] = pq.top();
      pq.pop();
      if (d > best_d) break;
      ++st.nodes_visited;
      if (t.is_leaf(n)) {
        t.for_each_point(n, [&](PointId i) {
          ++st.points_tested;
          const double di = squared_distance<Dim>(t.point(i), q);
          if (di < best_d || (di == best_d && i < best)) {
            best_d = di;
            best = i;
          }
        });
      } else {
        for (int s = 0; s < Orthtree<Dim>::kChildren; ++s) {
          const NodeId c = t.child(n, s);
          if (t.node(c).count == 0) continue;
          const double dc = t.cell(c).squared_distance(q);
          if (dc <= best_d) pq.push({dc, c});
        }
      }
    }
  }
  if (stats) *stats = st;
  return best;
}

template std::vector<PointId> points_in_box<2>(const Orthtree<2>&, const Box<2>&, QueryStats*);
template std::vector<PointId> points_in_box<3>(const Orthtree<3>&, const Box<3>&, QueryStats*);
template PointId nearest_point<2>(const Orthtree<2>&, const Vec<2>&, QueryStats*);
template PointId nearest_point<3>(const Orthtree<3>&, const Vec<3>&, QueryStats*);

}  // namespace treemesh::tree
