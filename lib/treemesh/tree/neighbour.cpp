// Generalised NordNachbar (see neighbour.h), written as a loop: climb while the direction leaves
// the current cell, recording the slot and direction mask of each level, then descend through
// the recorded levels taking the mirrored child until a leaf or the original level is reached.
#include "treemesh/tree/neighbour.h"

namespace treemesh::tree {

template <int Dim>
std::optional<NodeId> neighbour(const Orthtree<Dim>& t, NodeId v, const Direction<Dim>& delta) {
  // Slots XOR masks of the levels climbed, deepest first. Depth is at most 62.
  std::uint8_t target_slot[Orthtree<Dim>::kCoordinateBits + 2];
  int climbed = 0;
  Direction<Dim> d = delta;
  NodeId m = v;
  for (;;) {
    const auto& nd = t.node(m);
    if (nd.parent == kNoNode) return std::nullopt;  // the region is outside the root
    int mask = 0;
    bool leaves_parent = false;
    Direction<Dim> up{};
    for (int a = 0; a < Dim; ++a) {
      if (d[a] == 0) continue;
      mask |= 1 << a;
      const int bit = (nd.slot >> a) & 1;
      if ((d[a] > 0) == (bit == 1)) {  // already on the delta side: the move leaves the parent
        up[a] = d[a];
        leaves_parent = true;
      }
    }
    target_slot[climbed++] = static_cast<std::uint8_t>(nd.slot ^ mask);
    m = nd.parent;
    if (!leaves_parent) break;
    d = up;
  }
  // m is the common ancestor; descend.
  while (climbed > 0) {
    if (t.is_leaf(m)) return m;
    m = t.child(m, target_slot[--climbed]);
  }
  return m;
}

template std::optional<NodeId> neighbour<2>(const Orthtree<2>&, NodeId, const Direction<2>&);
template std::optional<NodeId> neighbour<3>(const Orthtree<3>&, NodeId, const Direction<3>&);

}  // namespace treemesh::tree
