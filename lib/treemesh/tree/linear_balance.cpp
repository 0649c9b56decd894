// 2:1 balance of the linear tree by sorted per-level sets of internal cells (see
// linear_balance.h).
//
// Notation: a cell of level l is its Morton key at that level (Dim l bits, the top bits of its
// anchor key). I(l) is the set of internal cells of level l in the balanced tree; it is stored
// as records (parent key at level l - 1, mask of the children in I(l)), strictly increasing by
// key. An offset e in {-1, 0, 1}^Dim is numbered sum (e[a] + 1) 3^a; kCentre is the zero offset.
//
// I(j - 1) = parents of I(j)  +  parents of the constrained neighbours of I(j)  +  parents of
// the input's leaves of level j. For a cell of I(j) with child slot b in its parent G, the
// parents of its constrained neighbours are G + e for the offsets e whose nonzero components
// point out of G on b's side (e[a] = +1 only if bit a of b is set, -1 only if it is clear),
// with at most max_codimension(kind) nonzero components: the table `outward`. G + e lies in
// G's own parent P or in a neighbour P + e' of it; the records of one P are built in a scan of
// the records of I(j) (which are grouped by P, being sorted), the ones of P + e' (e' != 0) are
// collected apart and sorted.
//
// The leaves then come from a depth-first walk over the records; see the comment at Walk.
#include "treemesh/tree/linear_balance.h"

#include <algorithm>
#include <array>
#include <bit>
#include <string>
#include <vector>

#include "treemesh/core/error.h"

namespace treemesh::tree {

struct LinearBalanceAccess {
  template <int Dim>
  static LinearOrthtree<Dim> run(const LinearOrthtree<Dim>& t, std::span<const Vec<Dim>> points,
                                 const LinearBalanceParams& params);
};

namespace {

using Key = std::uint64_t;

struct Record {
  Key key;             ///< the parent cell, one level up
  std::uint32_t mask;  ///< bit b: child b of it is in the set
};

constexpr int pow3(int d) { return d == 0 ? 1 : 3 * pow3(d - 1); }

template <int Dim>
struct Tables {
  static constexpr int kChildren = 1 << Dim;
  static constexpr int kOffsets = pow3(Dim);
  static constexpr int kCentre = (kOffsets - 1) / 2;
  /// outward[m]: bit e set when offset e is required by a child in mask m (see the top).
  std::array<std::uint32_t, 1 << kChildren> outward{};
  /// step[g][e]: slot g moved by offset e, as (offset of its new parent) * 8 + new slot.
  std::array<std::array<std::uint8_t, kOffsets>, kChildren> step{};
  /// The offset e as a vector.
  std::array<std::array<int, Dim>, kOffsets> vec{};

  explicit Tables(BalanceKind kind) {
    const int max_codim = max_codimension<Dim>(kind);
    for (int e = 0; e < kOffsets; ++e)
      for (int a = 0, r = e; a < Dim; ++a, r /= 3) vec[e][a] = r % 3 - 1;
    std::array<std::uint32_t, kChildren> per_slot{};
    for (int b = 0; b < kChildren; ++b) {
      for (int e = 0; e < kOffsets; ++e) {
        int codim = 0;
        bool out = true;
        for (int a = 0; a < Dim; ++a) {
          if (vec[e][a] == 0) continue;
          ++codim;
          out = out && vec[e][a] == (((b >> a) & 1) ? 1 : -1);
        }
        if (codim >= 1 && codim <= max_codim && out) per_slot[b] |= std::uint32_t(1) << e;
        int parent = 0, slot = 0;
        for (int a = 0, p3 = 1; a < Dim; ++a, p3 *= 3) {
          const int c = ((b >> a) & 1) + vec[e][a];  // -1 .. 2
          parent += (c + 2) / 2 * p3;                // (floor(c / 2) + 1) 3^a
          slot |= (c & 1) << a;
        }
        step[b][e] = static_cast<std::uint8_t>(parent * 8 + slot);
      }
    }
    for (int m = 0; m < (1 << kChildren); ++m)
      for (int b = 0; b < kChildren; ++b)
        if ((m >> b) & 1) outward[m] |= per_slot[b];
  }
};

/// The Morton bits of axis 0 (every Dim-th bit from bit 0).
template <int Dim>
constexpr Key axis0_bits() {
  Key m = 0;
  for (int i = 0; i < 64; i += Dim) m |= Key(1) << i;
  return m;
}

/// cell + e at `level`, or false when it leaves the root.
template <int Dim>
bool add_offset(Key cell, const std::array<int, Dim>& e, int level, Key& out) {
  const Key used = level == 0 ? 0 : (~Key(0) >> (64 - Dim * level));
  for (int a = 0; a < Dim; ++a) {
    if (e[a] == 0) continue;
    const Key m = (axis0_bits<Dim>() << a) & used;
    const Key c = cell & m;
    if (e[a] > 0) {
      if (c == m) return false;
      cell = (((c | ~m) + (Key(1) << a)) & m) | (cell & ~m);
    } else {
      if (c == 0) return false;
      cell = ((c - (Key(1) << a)) & m) | (cell & ~m);  // borrows through other axes': masked
    }
  }
  out = cell;
  return true;
}

/// Appends r to out, or ORs its mask into out's last record of the same key.
inline void put(std::vector<Record>& out, const Record& r) {
  if (!out.empty() && out.back().key == r.key)
    out.back().mask |= r.mask;
  else
    out.push_back(r);
}

/// Sorts records by key: least-significant-digit radix passes of 11 bits over `bits` key bits.
void sort_records(std::vector<Record>& v, std::vector<Record>& scratch, int bits) {
  if (v.size() < 256) {
    std::sort(v.begin(), v.end(), [](const Record& a, const Record& b) { return a.key < b.key; });
    return;
  }
  constexpr int kDigit = 11;
  scratch.resize(v.size());
  for (int shift = 0; shift < bits; shift += kDigit) {
    std::array<std::uint32_t, (1 << kDigit) + 1> off{};
    for (const Record& r : v) ++off[((r.key >> shift) & ((1 << kDigit) - 1)) + 1];
    for (int d = 0; d < (1 << kDigit); ++d) off[d + 1] += off[d];
    for (const Record& r : v) scratch[off[(r.key >> shift) & ((1 << kDigit) - 1)]++] = r;
    v.swap(scratch);
  }
}

/// The union of three lists sorted by key (c may repeat keys), masks ORed.
void merge3(const std::vector<Record>& a, const std::vector<Record>& b,
            const std::vector<Record>& c, std::vector<Record>& out) {
  out.clear();
  out.reserve(std::max({a.size(), b.size(), c.size()}));
  std::size_t i = 0, j = 0, k = 0;
  constexpr Key kEnd = ~Key(0);
  for (;;) {
    const Key ka = i < a.size() ? a[i].key : kEnd;
    const Key kb = j < b.size() ? b[j].key : kEnd;
    const Key kc = k < c.size() ? c[k].key : kEnd;
    const Key m = std::min({ka, kb, kc});
    if (m == kEnd && i == a.size() && j == b.size() && k == c.size()) break;
    std::uint32_t mask = 0;
    if (ka == m && i < a.size()) mask |= a[i++].mask;
    if (kb == m && j < b.size()) mask |= b[j++].mask;
    while (k < c.size() && c[k].key == m) mask |= c[k++].mask;
    out.push_back({m, mask});
  }
}

}  // namespace

template <int Dim>
LinearOrthtree<Dim> LinearBalanceAccess::run(const LinearOrthtree<Dim>& t,
                                             std::span<const Vec<Dim>> points,
                                             const LinearBalanceParams& params) {
  using Tree = LinearOrthtree<Dim>;
  using T = Tables<Dim>;
  constexpr int kc = T::kChildren;
  if (points.size() != t.size())
    throw InputError("balance: the tree holds " + std::to_string(t.size()) + " points, but " +
                     std::to_string(points.size()) +
                     " were given (pass the points the tree was built from)");
  const int q = t.key_level();
  const int depth = t.depth();
  if (depth == 0) return t;
  const T tab(params.kind);

  // The input's leaves of level l >= 2 as records of their parents (level l - 1), for I(l - 1).
  std::vector<std::vector<Record>> leaf_parents(depth + 1);
  for (std::size_t i = 0, n = t.leaf_count(); i < n;) {
    const int l = t.level_[i];
    if (l < 2) {
      ++i;
      continue;
    }
    const int shift = Dim * (q - l);
    const Key x = t.key_[i] >> (shift + Dim);
    put(leaf_parents[l], {x >> Dim, std::uint32_t(1) << (x & (kc - 1))});
    // Leaves i and i + kc - 1 of level l, kc - 1 cells apart: the leaves between are of level l
    // too (they lie in the same parent), so these are all the children of one cell; skip them.
    const bool siblings = (t.key_[i] >> shift & (kc - 1)) == 0 && i + kc - 1 < n &&
                          t.level_[i + kc - 1] == l &&
                          t.key_[i + kc - 1] == t.key_[i] + (Key(kc - 1) << shift);
    i += siblings ? kc : 1;
  }

  // sets[j] = I(j) for 1 <= j < depth, deepest first.
  std::vector<std::vector<Record>> sets(depth + 1);
  std::vector<Record> local, cross, scratch;
  for (int j = depth; j >= 2; --j) {
    const std::vector<Record>& in = sets[j];  // keys G of level j - 1
    local.clear();
    cross.clear();
    for (std::size_t r = 0; r < in.size();) {
      const Key parent = in[r].key >> Dim;  // level j - 2
      std::array<std::uint32_t, T::kOffsets> masks{};
      std::uint32_t touched = 0;
      for (; r < in.size() && (in[r].key >> Dim) == parent; ++r) {
        const int g = static_cast<int>(in[r].key & (kc - 1));
        masks[T::kCentre] |= std::uint32_t(1) << g;
        for (std::uint32_t es = tab.outward[in[r].mask]; es; es &= es - 1) {
          const std::uint8_t s = tab.step[g][std::countr_zero(es)];
          masks[s >> 3] |= std::uint32_t(1) << (s & 7);
          touched |= std::uint32_t(1) << (s >> 3);
        }
      }
      local.push_back({parent, masks[T::kCentre]});
      touched &= ~(std::uint32_t(1) << T::kCentre);
      for (; touched; touched &= touched - 1) {
        const int e = std::countr_zero(touched);
        Key moved;
        if (add_offset<Dim>(parent, tab.vec[e], j - 2, moved)) cross.push_back({moved, masks[e]});
      }
    }
    sort_records(cross, scratch, Dim * (j - 2));
    merge3(local, leaf_parents[j], cross, sets[j - 1]);
    std::vector<Record>().swap(leaf_parents[j]);
  }

  // The balanced tree's leaves: the children of internal cells that are not internal.
  std::size_t internal = 1;
  for (int j = 1; j < depth; ++j)
    for (const Record& r : sets[j]) internal += static_cast<std::size_t>(std::popcount(r.mask));
  const std::size_t leaves = 1 + (kc - 1) * internal;
  Tree out;
  out.origin_ = t.origin_;
  out.side_ = t.side_;
  out.capacity_ = t.capacity_;
  out.max_depth_ = t.max_depth_;
  out.key_.resize(leaves);
  out.level_.resize(leaves);
  out.first_.resize(leaves + 1);
  out.order_.resize(t.order_.size());

  // Depth-first over the internal cells in Morton order. Outside the input leaves that balance
  // splits, every leaf met is an input leaf (kept with its points). Inside one, its points are
  // partitioned among the children at each level by the children's planes (exact doubles,
  // the tie rule: p <= mid goes low), stably, so every leaf lists its ids increasing.
  using PointId = typename Tree::PointId;
  struct Walk {
    const Tree& in;
    std::span<const Vec<Dim>> points;
    const std::vector<std::vector<Record>>& sets;
    int q, depth;
    Key* key;
    std::uint8_t* level;
    std::uint32_t* first;
    PointId* order;
    std::vector<std::size_t> cursor;  // per level: the next record of sets[level]
    std::size_t leaf = 0, pos = 0;    // output leaf and point position
    std::size_t src = 0;              // the next input leaf (all before it are done)
    std::vector<PointId> stack;       // the point ids of the cells inside a split leaf

    std::uint32_t children(Key cell, int l) {  // the mask of cell's internal children
      if (l >= depth || cursor[l] >= sets[l].size() || sets[l][cursor[l]].key != cell) return 0;
      return sets[l][cursor[l]++].mask;
    }
    void put_leaf(Key anchor, int l) {
      key[leaf] = anchor;
      level[leaf] = static_cast<std::uint8_t>(l);
      first[leaf] = static_cast<std::uint32_t>(pos);
      ++leaf;
    }
    /// Input leaves [src, src + count), kept as they are.
    void keep(std::size_t count) {
      const std::uint32_t* f = in.first_.data() + src;
      const std::uint32_t from = f[0], to = f[count];
      const auto shift = static_cast<std::int64_t>(pos) - from;
      std::copy_n(in.key_.data() + src, count, key + leaf);
      std::copy_n(in.level_.data() + src, count, level + leaf);
      for (std::size_t i = 0; i < count; ++i)
        first[leaf + i] = static_cast<std::uint32_t>(f[i] + shift);
      std::copy(in.order_.data() + from, in.order_.data() + to, order + pos);
      leaf += count;
      src += count;
      pos += to - from;
    }

    // An internal cell outside the split input leaves: its children, each an input leaf (kept
    // or split) or an internal cell of the input, start at input leaf src.
    void node(Key cell, int l) {
      const std::uint32_t mask = children(cell, l + 1);
      if (mask == 0) return keep(kc);
      for (int b = 0; b < kc; ++b) {
        if (!((mask >> b) & 1)) {
          keep(1);
        } else if (in.level_[src] == l + 1) {
          split(cell << Dim | Key(b), l + 1);
          ++src;
        } else {
          node(cell << Dim | Key(b), l + 1);
        }
      }
    }

    // The input leaf src, of level l, which balance splits.
    void split(Key cell, int l) {
      if (in.first_[src] == in.first_[src + 1]) return empty(cell, l);
      const std::size_t base = stack.size();
      const Box<Dim> box = in.cell(src);
      const auto c = in.leaf_coord(src);
      for (std::uint32_t i = in.first_[src], e = in.first_[src + 1]; i < e; ++i) {
        const PointId id = in.order_[i];
        for (int a = 0; a < Dim;
             ++a) {  // in the cell under the tie rule (the root's low side is closed)
          const double x = points[id][a];
          if (!((x > box.lo[a] || (c[a] == 0 && x == box.lo[a])) && x <= box.hi[a]))
            throw InputError("balance: point " + std::to_string(id) +
                             " is not in its leaf's cell (pass the points the tree was built "
                             "from)");
        }
        stack.push_back(id);
      }
      inner(cell, l, box.lo, in.side(l), base, stack.size());
      stack.resize(base);
    }

    // An internal cell inside a split input leaf, with lowest corner lo and side h, whose point
    // ids are stack[b, e).
    void inner(Key cell, int l, const Vec<Dim>& lo, double h, std::size_t b, std::size_t e) {
      if (b == e) return empty(cell, l);
      const std::uint32_t mask = children(cell, l + 1);
      const double half = h / 2;
      Vec<Dim> mid;
      for (int a = 0; a < Dim; ++a) mid[a] = lo[a] + half;
      if (e - b == 1) {  // one point (the common case for small capacities): no partition
        const int s = slot(points[stack[b]], mid);
        for (int c = 0; c < kc; ++c) {
          const Key child = cell << Dim | Key(c);
          if ((mask >> c) & 1) {
            if (c != s) {
              empty(child, l + 1);
              continue;
            }
            Vec<Dim> clo;
            for (int a = 0; a < Dim; ++a) clo[a] = ((c >> a) & 1) ? mid[a] : lo[a];
            inner(child, l + 1, clo, half, b, e);
            continue;
          }
          put_leaf(child << (Dim * (q - l - 1)), l + 1);
          if (c == s) order[pos++] = stack[b];
        }
        return;
      }
      // Stable partition of stack[b, e) by child slot onto the top of the stack.
      std::array<std::uint32_t, kc + 1> off{};
      for (std::size_t i = b; i < e; ++i) ++off[slot(points[stack[i]], mid) + 1];
      for (int c = 0; c < kc; ++c) off[c + 1] += off[c];
      const std::size_t top = stack.size();
      stack.resize(top + (e - b));
      {
        std::array<std::uint32_t, kc> at;
        std::copy(off.begin(), off.begin() + kc, at.begin());
        for (std::size_t i = b; i < e; ++i) {
          const PointId id = stack[i];
          stack[top + at[slot(points[id], mid)]++] = id;
        }
      }
      for (int c = 0; c < kc; ++c) {
        const Key child = cell << Dim | Key(c);
        const std::size_t cb = top + off[c], ce = top + off[c + 1];
        if ((mask >> c) & 1) {
          Vec<Dim> clo;
          for (int a = 0; a < Dim; ++a) clo[a] = ((c >> a) & 1) ? mid[a] : lo[a];
          inner(child, l + 1, clo, half, cb, ce);
          continue;
        }
        put_leaf(child << (Dim * (q - l - 1)), l + 1);
        for (std::size_t i = cb; i < ce; ++i) order[pos++] = stack[i];
      }
      stack.resize(top);
    }

    // An internal cell inside a split input leaf, without points.
    void empty(Key cell, int l) {
      const std::uint32_t mask = children(cell, l + 1);
      for (int c = 0; c < kc; ++c) {
        const Key child = cell << Dim | Key(c);
        if ((mask >> c) & 1)
          empty(child, l + 1);
        else
          put_leaf(child << (Dim * (q - l - 1)), l + 1);
      }
    }

    static int slot(const Vec<Dim>& p, const Vec<Dim>& mid) {
      int s = 0;
      for (int a = 0; a < Dim; ++a) s |= int(p[a] > mid[a]) << a;
      return s;
    }
  };
  Walk w{t,
         points,
         sets,
         q,
         depth,
         out.key_.data(),
         out.level_.data(),
         out.first_.data(),
         out.order_.data(),
         std::vector<std::size_t>(depth + 1, 0),
         0,
         0,
         0,
         {}};
  w.node(0, 0);
  out.first_[leaves] = static_cast<std::uint32_t>(w.pos);
  return out;
}

template <int Dim>
LinearOrthtree<Dim> balance(const LinearOrthtree<Dim>& t, std::span<const Vec<Dim>> points,
                            const LinearBalanceParams& params) {
  return LinearBalanceAccess::run<Dim>(t, points, params);
}

template TREEMESH_API LinearOrthtree<2> balance<2>(const LinearOrthtree<2>&,
                                                   std::span<const Vec<2>>,
                                                   const LinearBalanceParams&);
template TREEMESH_API LinearOrthtree<3> balance<3>(const LinearOrthtree<3>&,
                                                   std::span<const Vec<3>>,
                                                   const LinearBalanceParams&);

}  // namespace treemesh::tree
