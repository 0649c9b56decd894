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
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    const int l = t.level_[i];
    if (l < 2) continue;
    const Key x = t.key_[i] >> (Dim * (q - l + 1));
    put(leaf_parents[l], {x >> Dim, std::uint32_t(1) << (x & (kc - 1))});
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

  struct Walk {
    const Tree& in;
    Tree& out;
    std::span<const Vec<Dim>> points;
    const std::vector<std::vector<Record>>& sets;
    int q, depth;
    std::vector<std::size_t> cursor;  // per level: the next record of sets[level]
    std::size_t leaf = 0, pos = 0;    // output leaf and point position
    std::size_t src = 0;              // the input leaf holding the current output leaf
    std::vector<std::pair<Key, typename Tree::PointId>> split;  // the points of a split leaf
    std::size_t split_at = 0;

    void node(Key cell, int level) {  // an internal cell
      std::uint32_t mask = 0;
      const int l = level + 1;
      if (l < depth && cursor[l] < sets[l].size() && sets[l][cursor[l]].key == cell)
        mask = sets[l][cursor[l]++].mask;
      for (int b = 0; b < kc; ++b) {
        const Key child = cell << Dim | Key(b);
        if ((mask >> b) & 1)
          node(child, l);
        else
          emit(child, l);
      }
    }

    void emit(Key cell, int level) {
      const Key anchor = cell << (Dim * (q - level));
      const Key end = anchor + (Key(1) << (Dim * (q - level)));
      while ((in.key_[src] + (Key(1) << (Dim * (q - in.level_[src])))) <= anchor) ++src;
      out.key_[leaf] = anchor;
      out.level_[leaf] = static_cast<std::uint8_t>(level);
      out.first_[leaf] = static_cast<std::uint32_t>(pos);
      ++leaf;
      const auto ids = in.leaf_points(src);
      if (in.level_[src] == level) {  // an input leaf, kept
        std::copy(ids.begin(), ids.end(), out.order_.begin() + static_cast<std::ptrdiff_t>(pos));
        pos += ids.size();
        return;
      }
      if (anchor == in.key_[src]) {  // the first part of a split input leaf: sort its points
        split.clear();
        for (const auto id : ids) {
          const auto k = in.key_of(points[id]);
          if (!k || *k < in.key_[src] ||
              *k >= in.key_[src] + (Key(1) << (Dim * (q - in.level_[src]))))
            throw InputError("balance: point " + std::to_string(id) +
                             " is not in its leaf's cell (pass the points the tree was built "
                             "from)");
          split.emplace_back(*k, id);
        }
        std::sort(split.begin(), split.end());
        split_at = 0;
      }
      const std::size_t from = pos;
      for (; split_at < split.size() && split[split_at].first < end; ++split_at)
        out.order_[pos++] = split[split_at].second;
      std::sort(out.order_.begin() + static_cast<std::ptrdiff_t>(from),
                out.order_.begin() + static_cast<std::ptrdiff_t>(pos));
    }
  };
  Walk w{t, out, points, sets, q, depth, std::vector<std::size_t>(depth + 1, 0), 0, 0, 0, {}, 0};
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
