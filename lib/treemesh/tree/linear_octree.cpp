// The linear point quadtree/octree: construction by Morton keys and a radix sort that stops at
// the leaves.
//
// The tree is the lecture's ("Quadtrees für Punktmengen"; de Berg et al. ch. 14) with the
// pointer tree's root cube and tie rule (orthtree.h); what differs is how it is built and kept:
//  - each point is quantised once, exactly, to its cell at the key level q = max_depth (a
//    floating-point estimate corrected by one comparison with the exact split planes), and gets
//    the Morton key of that cell;
//  - one stable counting-sort pass on the top 9 key bits (3 levels in 3D; 10 bits, 5 levels in
//    2D: few enough buckets for the TLB) scatters the (key, id) pairs into the top cells, out of
//    cache; each top cell that must split is then refined on its own, in cache: stable
//    counting-sort passes of as many levels (up to 4 in 3D, 6 in 2D) as leave about two pairs a
//    bucket, and below kSmall pairs an insertion sort and a scan, ending wherever a cell holds
//    at most k points or is at max_depth. The bits below a leaf's level are never sorted (a
//    full least-significant-digit sort of all 63 bits would make 6-8 passes over every pair,
//    out of cache);
//  - the leaves come out of that recursion in Morton order, empty ones included, and are stored
//    as three arrays (anchor key, level, first point); no inner nodes, no per-point links, no
//    copy of the points;
//  - with threads the key pass, the top pass and the top cells run in parallel; each top cell
//    writes its own leaves, concatenated in order, so the result does not depend on the count.
#include "treemesh/tree/linear_octree.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define TREEMESH_LINEAR_BMI2 1
#endif

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {

namespace {

// Bit j of v (v < 2^21) to bit 3 j.
inline std::uint64_t spread3(std::uint64_t v) {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

// Bit j of v (v < 2^32) to bit 2 j.
inline std::uint64_t spread2(std::uint64_t v) {
  v &= 0xffffffffULL;
  v = (v | v << 16) & 0x0000ffff0000ffffULL;
  v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
  v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
  v = (v | v << 2) & 0x3333333333333333ULL;
  v = (v | v << 1) & 0x5555555555555555ULL;
  return v;
}

template <int Dim>
inline std::uint64_t spread(std::uint64_t v) {
  if constexpr (Dim == 3)
    return spread3(v);
  else
    return spread2(v);
}

// The inverse of spread: bits 0, Dim, 2 Dim, ... of v, packed.
template <int Dim>
std::uint64_t compact(std::uint64_t v) {
  if constexpr (Dim == 3) {
    v &= 0x1249249249249249ULL;
    v = (v | v >> 2) & 0x10c30c30c30c30c3ULL;
    v = (v | v >> 4) & 0x100f00f00f00f00fULL;
    v = (v | v >> 8) & 0x1f0000ff0000ffULL;
    v = (v | v >> 16) & 0x1f00000000ffffULL;
    v = (v | v >> 32) & 0x1fffffULL;
  } else {
    v &= 0x5555555555555555ULL;
    v = (v | v >> 1) & 0x3333333333333333ULL;
    v = (v | v >> 2) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | v >> 4) & 0x00ff00ff00ff00ffULL;
    v = (v | v >> 8) & 0x0000ffff0000ffffULL;
    v = (v | v >> 16) & 0xffffffffULL;
  }
  return v;
}

// Index of the cell of side h (planes o + i h, i < cells) holding x under the tie rule (x on a
// plane goes to the low cell), for x in the closed root interval. The estimate is off by at
// most one (the subtraction rounds by less than one cell for cells >= 2^-53 of the root); one
// exact comparison with each neighbouring plane repairs it. Branch-free: the planes are exact
// doubles (max_representable_depth), so is their difference h.
inline std::uint64_t cell_index(double x, double o, double h, double inv_h, double last) {
  const double t = std::min(std::max((x - o) * inv_h, 0.0), last);
  auto i = static_cast<std::int64_t>(t);  // t >= 0: truncation is floor
  const double lower = o + static_cast<double>(i) * h;
  i += static_cast<std::int64_t>(x > lower + h) - static_cast<std::int64_t>(x <= lower);
  return static_cast<std::uint64_t>(
      std::min(std::max(i, std::int64_t{0}), static_cast<std::int64_t>(last)));
}

// The Morton key of a point's cell at level q of the root cube (origin o, side a power of two)
// under the tie rule.
template <int Dim>
struct Quantiser {
  Vec<Dim> o;
  double h, inv_h;  // cell side at level q and its inverse (exact: powers of two)
  double last;      // 2^q - 1, the last cell index
  Quantiser(const Vec<Dim>& origin, double side, int q)
      : o(origin),
        h(std::ldexp(side, -q)),
        inv_h(1.0 / h),
        last(static_cast<double>((std::uint64_t(1) << q) - 1)) {}
  std::uint64_t key(const Vec<Dim>& p) const {
    std::uint64_t k = 0;
    for (int a = 0; a < Dim; ++a) k |= spread<Dim>(cell_index(p[a], o[a], h, inv_h, last)) << a;
    return k;
  }
  /// keys[i] = key(points[i]) and the histogram of keys >> shift, for i in [b, e).
  void keys(std::span<const Vec<Dim>> points, std::size_t b, std::size_t e, std::uint64_t* keys,
            std::uint32_t* hist, int shift) const {
#ifdef TREEMESH_LINEAR_BMI2
    if (has_bmi2()) return keys_bmi2(points, b, e, keys, hist, shift);
#endif
    for (std::size_t i = b; i < e; ++i) {
      keys[i] = key(points[i]);
      ++hist[keys[i] >> shift];
    }
  }
#ifdef TREEMESH_LINEAR_BMI2
  // The same with the BMI2 bit deposit for the interleaving, where the processor has it (x86
  // since 2013): the spreads are half of the key pass otherwise.
  static bool has_bmi2() {
    static const bool yes = __builtin_cpu_supports("bmi2");
    return yes;
  }
  __attribute__((target("bmi2"))) void keys_bmi2(std::span<const Vec<Dim>> points, std::size_t b,
                                                 std::size_t e, std::uint64_t* keys,
                                                 std::uint32_t* hist, int shift) const {
    constexpr std::uint64_t mask = Dim == 3 ? 0x1249249249249249ULL : 0x5555555555555555ULL;
    std::size_t i = b;
    for (; i + 2 <= e; i += 2) {
      std::array<std::array<std::uint32_t, 2>, Dim> c;  // [axis][point]
      cells_of_two(points[i].data(), c);
      for (int j = 0; j < 2; ++j) {
        std::uint64_t k = 0;
        for (int a = 0; a < Dim; ++a) k |= _pdep_u64(c[a][j], mask << a);
        keys[i + j] = k;
        ++hist[k >> shift];
      }
    }
    for (; i < e; ++i) {
      std::uint64_t k = 0;
      for (int a = 0; a < Dim; ++a)
        k |= _pdep_u64(cell_index(points[i][a], o[a], h, inv_h, last), mask << a);
      keys[i] = k;
      ++hist[k >> shift];
    }
  }

  // cell_index for the two consecutive points at p (2 Dim doubles), both lanes of an SSE2
  // register at once: the same operations in the same order, so the same exact result.
  void cells_of_two(const double* p, std::array<std::array<std::uint32_t, 2>, Dim>& c) const {
    __m128d x[Dim];  // x[a] = (point 0, point 1) on axis a
    if constexpr (Dim == 3) {
      const __m128d u = _mm_loadu_pd(p), v = _mm_loadu_pd(p + 2), w = _mm_loadu_pd(p + 4);
      x[0] = _mm_shuffle_pd(u, v, 2);
      x[1] = _mm_shuffle_pd(u, w, 1);
      x[2] = _mm_shuffle_pd(v, w, 2);
    } else {
      const __m128d u = _mm_loadu_pd(p), v = _mm_loadu_pd(p + 2);
      x[0] = _mm_unpacklo_pd(u, v);
      x[1] = _mm_unpackhi_pd(u, v);
    }
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), top = _mm_set1_pd(last);
    const __m128d hh = _mm_set1_pd(h), ih = _mm_set1_pd(inv_h);
    for (int a = 0; a < Dim; ++a) {
      const __m128d oa = _mm_set1_pd(o[a]);
      const __m128d t = _mm_min_pd(_mm_max_pd(_mm_mul_pd(_mm_sub_pd(x[a], oa), ih), zero), top);
      __m128d f = _mm_cvtepi32_pd(_mm_cvttpd_epi32(t));  // t >= 0: truncation is floor
      const __m128d lower = _mm_add_pd(oa, _mm_mul_pd(f, hh));
      const __m128d up = _mm_and_pd(_mm_cmpgt_pd(x[a], _mm_add_pd(lower, hh)), one);
      const __m128d down = _mm_and_pd(_mm_cmple_pd(x[a], lower), one);
      f = _mm_min_pd(_mm_max_pd(_mm_sub_pd(_mm_add_pd(f, up), down), zero), top);
      const __m128i i = _mm_cvttpd_epi32(f);
      c[a][0] = static_cast<std::uint32_t>(_mm_cvtsi128_si32(i));
      c[a][1] = static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm_srli_si128(i, 4)));
    }
  }
#endif
};

template <class T>
std::unique_ptr<T[]> uninitialised(std::size_t n) {
  return std::unique_ptr<T[]>(new T[n]);  // default-initialised: no zero fill of scratch memory
}

}  // namespace

// ---- construction ------------------------------------------------------------------------

template <int Dim>
struct LinearOrthtree<Dim>::Builder {
  using Tree = LinearOrthtree<Dim>;
  // 12 bytes, not 16: the passes are memory-bound (4-byte alignment is free for x86 loads).
#pragma pack(push, 4)
  struct Pair {
    Key key;
    PointId id;
  };
#pragma pack(pop)
  static_assert(sizeof(Pair) == 12);
  /// Leaves in Morton order, as the tree stores them (first_ without the closing entry); grows
  /// without zero fill.
  struct Sink {
    UninitialisedVector<Key> key;
    UninitialisedVector<std::uint8_t> level;
    UninitialisedVector<std::uint32_t> first;
    std::size_t size = 0, capacity = 0;
    Key* kp = nullptr;  // the arrays' data, cached for put()
    std::uint8_t* lp = nullptr;
    std::uint32_t* fp = nullptr;
    void reserve(std::size_t n) {
      if (n <= capacity) return;
      key.resize(n);
      level.resize(n);
      first.resize(n);
      capacity = n;
      kp = key.data();
      lp = level.data();
      fp = first.data();
    }
    [[gnu::always_inline]] void put(Key anchor, int l, std::size_t pos) {
      const std::size_t i = size;
      if (i == capacity) [[unlikely]]
        grow(1);
      Key* const k = kp;  // loaded before the stores: a byte store aliases everything
      std::uint8_t* const lv = lp;
      std::uint32_t* const f = fp;
      k[i] = anchor;
      f[i] = static_cast<std::uint32_t>(pos);
      lv[i] = static_cast<std::uint8_t>(l);
      size = i + 1;
    }
    /// The leaves base + c step for c in [c0, c1), all at level l with first point pos.
    [[gnu::always_inline]] void put_run(Key base, Key step, Key c0, Key c1, int l,
                                        std::size_t pos) {
      if (c0 >= c1) return;
      if (size + (c1 - c0) > capacity) [[unlikely]]
        grow(c1 - c0);
      Key* const k = kp + size;
      std::uint8_t* const lv = lp + size;
      std::uint32_t* const f = fp + size;
      for (Key c = c0; c < c1; ++c) {
        k[c - c0] = base + c * step;
        f[c - c0] = static_cast<std::uint32_t>(pos);
        lv[c - c0] = static_cast<std::uint8_t>(l);
      }
      size += c1 - c0;
    }
    [[gnu::noinline]] void grow(std::size_t more) {
      reserve(std::max<std::size_t>({64, 2 * size, size + more}));
    }
    void trim() {
      key.resize(size);
      level.resize(size);
      first.resize(size);
    }
  };
  /// A top cell (level <= kTopLevels) of the top pass: a leaf, or a cell to refine.
  struct Item {
    std::size_t pos, count;
    Key anchor;
    int level;
    bool refine;
  };
  static constexpr int kTopLevels = Dim == 2 ? 5 : 3;      // 10 / 9 key bits: 1024 / 512 buckets
  static constexpr int kMaxLevelsPerPass = Dim == 2 ? 6 : 4;  // 4096 buckets, in cache
  // Cells of at most kSmall pairs: insertion sort and a scan (sorted_node).
  static constexpr std::size_t kSmall = 16;
  static constexpr std::size_t kGrain = std::size_t(1) << 16;  // points per parallel chunk

  Tree& t;
  std::span<const Point> points;
  int q = 0;  // key level = max_depth
  std::uint32_t k = 1;
  PointId* order = nullptr;

  int shift_below(int level) const { return Dim * (q - level); }

  void leaf(Sink& s, const Pair* cur, std::size_t pos, std::size_t count, int level,
            Key anchor) const {
    s.put(anchor, level, pos);
    for (std::size_t i = 0; i < count; ++i) order[pos + i] = cur[i].id;
  }

  // The subtree of the cell (level, anchor) whose pairs are cur[0, count) (global position pos);
  // alt is scratch of the same length.
  void node(Sink& s, Pair* cur, Pair* alt, std::size_t pos, std::size_t count, int level,
            Key anchor) const {
    if (count <= k || level >= q) {
      leaf(s, cur, pos, count, level, anchor);
      return;
    }
    if (count <= kSmall) {
      insertion_sort(cur, count, [](const Pair& a, const Pair& b) { return a.key < b.key; });
      sorted_node(s, cur, pos, count, level, anchor);
      return;
    }
    // Levels all pairs share (clustered points) are a chain, without passes.
    Key diff = 0;
    for (std::size_t i = 0; i < count; ++i) diff |= cur[i].key ^ cur[0].key;
    chain(s, cur[0].key, diff, pos, count, level, anchor, [&](int end, Key cell) {
      if (end == q) {
        leaf(s, cur, pos, count, end, cell);
        return;
      }
      // As many levels as leave about two pairs or more per bucket on average.
      int levels = 1;
      while (levels < std::min(kMaxLevelsPerPass, q - end) &&
             (std::size_t(2) << (Dim * (levels + 1))) <= count)
        ++levels;
      switch (levels) {
        case 1:
          return pass<1>(s, cur, alt, pos, count, end, cell);
        case 2:
          return pass<2>(s, cur, alt, pos, count, end, cell);
        case 3:
          return pass<3>(s, cur, alt, pos, count, end, cell);
        case 4:
          return pass<4>(s, cur, alt, pos, count, end, cell);
        default:
          // 2D only (kMaxLevelsPerPass = 6): a pass must not sort below level q.
          if constexpr (kMaxLevelsPerPass > 4)
            if (levels == 5) return pass<5>(s, cur, alt, pos, count, end, cell);
          return pass<kMaxLevelsPerPass>(s, cur, alt, pos, count, end, cell);
      }
    });
  }

  // One stable counting-sort pass of `levels` levels (2^(Dim levels) buckets) from cur to alt,
  // then the subtree from the bucket counts. A template, so that only the widest pass has
  // the widest arrays in its stack frame.
  template <int levels>
  void pass(Sink& s, Pair* cur, Pair* alt, std::size_t pos, std::size_t count, int level,
            Key anchor) const {
    constexpr std::size_t nb = std::size_t(1) << (Dim * levels);
    const int shift = shift_below(level + levels);
    constexpr Key mask = nb - 1;
    std::array<std::uint32_t, nb + 1> off{};
    for (std::size_t i = 0; i < count; ++i) ++off[((cur[i].key >> shift) & mask) + 1];
    for (std::size_t b = 0; b < nb; ++b) off[b + 1] += off[b];
    {
      std::array<std::uint32_t, nb> at;
      std::copy(off.begin(), off.begin() + nb, at.begin());
      for (std::size_t i = 0; i < count; ++i) alt[at[(cur[i].key >> shift) & mask]++] = cur[i];
    }
    sub(s, alt, cur, pos, off.data(), 0, nb, levels, level, anchor);
  }

  // As node(), for pairs sorted by key (few of them). All pairs share the key digits of the
  // first and the last above their first difference, so the cells down to the level m - 1 above
  // it form a chain (each holds every pair and splits, its 2^Dim - 1 siblings are empty leaves:
  // the lower ones come before the chain's subtree in Morton order, the higher ones after it);
  // the cell of level m - 1 (or of max_depth, if all keys are equal) ends the chain, and its
  // children are contiguous runs of the pairs.
  void sorted_node(Sink& s, Pair* cur, std::size_t pos, std::size_t count, int level,
                   Key anchor) const {
    if (count <= k || level >= q) {
      sorted_leaf(s, cur, pos, count, level, anchor);
      return;
    }
    chain(s, cur[0].key, cur[0].key ^ cur[count - 1].key, pos, count, level, anchor,
          [&](int end, Key cell) {
            if (end == q) {
              sorted_leaf(s, cur, pos, count, end, cell);
              return;
            }
            const int shift = shift_below(end + 1);
            std::array<std::uint32_t, kChildren> size{};  // children sizes, no branch per pair
            for (std::size_t i = 0; i < count; ++i) ++size[(cur[i].key >> shift) & (kChildren - 1)];
            std::size_t i = 0;
            for (Key c = 0; c < kChildren; ++c) {
              if (size[c] == 0)
                s.put(cell + (c << shift), end + 1, pos + i);
              else if (size[c] <= k)
                sorted_leaf(s, cur + i, pos + i, size[c], end + 1, cell + (c << shift));
              else
                sorted_node(s, cur + i, pos + i, size[c], end + 1, cell + (c << shift));
              i += size[c];
            }
          });
  }

  // The chain of a cell (level, anchor) whose pairs all share the key digits above the highest
  // bit of `diff` (the OR of key ^ key0 over them): the cells of levels level + 1 .. end, end
  // the level above the first differing digit (or max_depth when all keys are equal), each hold
  // every pair and split; their 2^Dim - 1 empty siblings come, in Morton order, the lower ones
  // before the chain's subtree and the higher ones after it. body(end, cell) builds the subtree
  // of the chain's last cell.
  template <class Body>
  void chain(Sink& s, Key key, Key diff, std::size_t pos, std::size_t count, int level, Key anchor,
             Body&& body) const {
    const int m = diff == 0 ? q + 1 : q - (63 - std::countl_zero(diff)) / Dim;
    const int end = std::min(m - 1, q);
    auto digit = [&](int j) { return (key >> shift_below(j)) & (kChildren - 1); };
    auto parent = [&](int j) { return key >> shift_below(j - 1) << shift_below(j - 1); };
    for (int j = level + 1; j <= end; ++j)
      s.put_run(parent(j), Key(1) << shift_below(j), 0, digit(j), j, pos);
    body(end, end > level ? key >> shift_below(end) << shift_below(end) : anchor);
    for (int j = end; j > level; --j)
      s.put_run(parent(j), Key(1) << shift_below(j), digit(j) + 1, kChildren, j, pos + count);
  }

  // A leaf of sorted_node: sorting by key reordered the ids; a leaf lists them increasing, as
  // the counting-sort passes leave them.
  void sorted_leaf(Sink& s, Pair* cur, std::size_t pos, std::size_t count, int level,
                   Key anchor) const {
    if (count > 1)
      insertion_sort(cur, count, [](const Pair& a, const Pair& b) { return a.id < b.id; });
    leaf(s, cur, pos, count, level, anchor);
  }

  template <class Less>
  static void insertion_sort(Pair* a, std::size_t n, Less less) {
    for (std::size_t i = 1; i < n; ++i) {
      const Pair x = a[i];
      std::size_t j = i;
      for (; j > 0 && less(x, a[j - 1]); --j) a[j] = a[j - 1];
      a[j] = x;
    }
  }

  // The part of a `levels_left`-level subtree of the cell (level, anchor) that covers buckets
  // [b0, b1) of a pass whose bucket offsets are `off` (pairs in cur, scratch alt).
  void sub(Sink& s, Pair* cur, Pair* alt, std::size_t pos, const std::uint32_t* off, std::size_t b0,
           std::size_t b1, int levels_left, int level, Key anchor) const {
    const std::size_t count = off[b1] - off[b0];
    if (levels_left == 0) {
      node(s, cur + off[b0], alt + off[b0], pos + off[b0], count, level, anchor);
      return;
    }
    if (count <= k) {
      leaf(s, cur + off[b0], pos + off[b0], count, level, anchor);
      return;
    }
    const std::size_t stride = (b1 - b0) / kChildren;
    const int shift = shift_below(level + 1);
    for (int c = 0; c < kChildren; ++c)
      sub(s, cur, alt, pos, off, b0 + c * stride, b0 + (c + 1) * stride, levels_left - 1, level + 1,
          anchor + (Key(c) << shift));
  }

  // The top levels from the bucket counts: leaves and cells to refine, in Morton order.
  void top(std::vector<Item>& items, const std::uint32_t* off, std::size_t b0, std::size_t b1,
           int levels_left, int level, Key anchor) const {
    const std::size_t count = off[b1] - off[b0];
    if (count <= k || levels_left == 0) {
      items.push_back({off[b0], count, anchor, level, count > k});
      return;
    }
    const std::size_t stride = (b1 - b0) / kChildren;
    for (int c = 0; c < kChildren; ++c)
      top(items, off, b0 + c * stride, b0 + (c + 1) * stride, levels_left - 1, level + 1,
          anchor + (Key(c) << shift_below(level + 1)));
  }

  // Items [b, e) into one sink, with one scratch buffer.
  void run_items(Sink& s, Pair* pairs, std::span<const Item> items) const {
    std::size_t points = 0, scratch_size = 0;
    for (const Item& it : items) {
      points += it.count;
      if (it.refine) scratch_size = std::max(scratch_size, it.count);
    }
    // A guess at the leaves (3.4 n for uniform points with k = 1), so that most sinks never grow.
    const std::size_t guess = items.size() + 4 * points / k;
    s.reserve(guess);
    auto scratch = uninitialised<Pair>(scratch_size);
    for (const Item& it : items) {
      if (it.refine)
        node(s, pairs + it.pos, scratch.get(), it.pos, it.count, it.level, it.anchor);
      else
        leaf(s, pairs + it.pos, it.pos, it.count, it.level, it.anchor);
    }
  }

  // Consecutive items of about `grain` points each (at least one item): the parallel tasks.
  static std::vector<std::size_t> group_items(const std::vector<Item>& items, std::size_t grain) {
    std::vector<std::size_t> bounds{0};
    std::size_t points = 0;
    for (std::size_t i = 0; i < items.size(); ++i) {
      points += items[i].count;
      if (points >= grain) {
        bounds.push_back(i + 1);
        points = 0;
      }
    }
    if (bounds.back() != items.size()) bounds.push_back(items.size());
    return bounds;
  }

  void build() {
    const std::size_t n = points.size();
    t.order_.resize(n);
    order = t.order_.data();
    if (n <= k || q == 0) {
      for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<PointId>(i);
      t.key_ = {0};
      t.level_ = {0};
      t.first_ = {0, static_cast<std::uint32_t>(n)};
      return;
    }
    // Keys and the top-digit histogram per chunk; then the stable scatter by chunk offsets.
    const int top_levels = std::min(kTopLevels, q);
    const std::size_t nb = std::size_t(1) << (Dim * top_levels);
    const int top_shift = shift_below(top_levels);
    const std::size_t chunks = parallel::chunk_count(n, kGrain);
    auto keys = uninitialised<Key>(n);
    std::vector<std::uint32_t> hist(chunks * nb, 0);
    const Quantiser<Dim> quantiser(t.origin_, t.side_, q);
    parallel::for_chunks(n, kGrain, [&](std::size_t b, std::size_t e) {
      quantiser.keys(points, b, e, keys.get(), hist.data() + (b / kGrain) * nb, top_shift);
    });
    std::vector<std::uint32_t> off(nb + 1, 0);
    {
      std::uint32_t sum = 0;
      for (std::size_t d = 0; d < nb; ++d) {
        off[d] = sum;
        for (std::size_t c = 0; c < chunks; ++c) {
          const std::uint32_t x = hist[c * nb + d];
          hist[c * nb + d] = sum;
          sum += x;
        }
      }
      off[nb] = sum;
    }
    auto pairs = uninitialised<Pair>(n);
    parallel::for_chunks(n, kGrain, [&](std::size_t b, std::size_t e) {
      std::uint32_t* at = hist.data() + (b / kGrain) * nb;
      for (std::size_t i = b; i < e; ++i)
        pairs[at[keys[i] >> top_shift]++] = Pair{keys[i], static_cast<PointId>(i)};
    });
    keys.reset();
    hist = {};

    std::vector<Item> items;
    top(items, off.data(), 0, nb, top_levels, 0, 0);
    if (tbb::this_task_arena::max_concurrency() == 1) {
      Sink s;
      run_items(s, pairs.get(), items);
      finish(std::move(s), n);
      return;
    }
    // Groups of items of about 1/64 of the points (but at least kGrain), fixed by the input:
    // load balance for clustered points, few sinks to concatenate.
    const auto bounds = group_items(items, std::max(kGrain, n / 64));
    std::vector<Sink> sinks(bounds.size() - 1);
    parallel::for_chunks(sinks.size(), 1, [&](std::size_t g, std::size_t) {
      run_items(sinks[g], pairs.get(),
                std::span<const Item>(items).subspan(bounds[g], bounds[g + 1] - bounds[g]));
    });
    concatenate(sinks, n);
  }

  void finish(Sink&& s, std::size_t n) {
    s.trim();
    s.first.push_back(static_cast<std::uint32_t>(n));
    t.key_ = std::move(s.key);
    t.level_ = std::move(s.level);
    t.first_ = std::move(s.first);
  }

  void concatenate(std::vector<Sink>& sinks, std::size_t n) {
    std::vector<std::size_t> at(sinks.size() + 1, 0);
    for (std::size_t i = 0; i < sinks.size(); ++i) at[i + 1] = at[i] + sinks[i].size;
    const std::size_t leaves = at.back();
    t.key_.resize(leaves);
    t.level_.resize(leaves);
    t.first_.resize(leaves + 1);
    parallel::for_chunks(sinks.size(), 1, [&](std::size_t b, std::size_t) {
      Sink& s = sinks[b];
      std::copy_n(s.key.begin(), s.size, t.key_.begin() + at[b]);
      std::copy_n(s.level.begin(), s.size, t.level_.begin() + at[b]);
      std::copy_n(s.first.begin(), s.size, t.first_.begin() + at[b]);
      s = Sink{};
    });
    t.first_[leaves] = static_cast<std::uint32_t>(n);
  }
};

namespace {

// Extends box by the points; false if one of them is not finite (then the box is meaningless).
template <int Dim>
bool extend_box(std::span<const Vec<Dim>> points, Box<Dim>& out) {
  Box<Dim> box = out;  // a local: stores to `out` could alias the points
  bool finite = true;  // x - x is 0 for finite x, NaN for NaN and Inf
  std::size_t i = 0;
#ifdef __SSE2__
  // Two points at a time: Dim registers of two doubles, lane j of register r on axis
  // (2 r + j) % Dim.
  const double* d = points.empty() ? nullptr : points[0].data();
  __m128d lo[Dim], hi[Dim], ok = _mm_castsi128_pd(_mm_set1_epi32(-1));
  for (int r = 0; r < Dim; ++r) {
    lo[r] = _mm_set_pd(box.lo[(2 * r + 1) % Dim], box.lo[(2 * r) % Dim]);
    hi[r] = _mm_set_pd(box.hi[(2 * r + 1) % Dim], box.hi[(2 * r) % Dim]);
  }
  for (; i + 2 <= points.size(); i += 2) {
    for (int r = 0; r < Dim; ++r) {
      const __m128d x = _mm_loadu_pd(d + Dim * i + 2 * r);
      ok = _mm_and_pd(ok, _mm_cmpeq_pd(_mm_sub_pd(x, x), _mm_setzero_pd()));
      lo[r] = _mm_min_pd(lo[r], x);
      hi[r] = _mm_max_pd(hi[r], x);
    }
  }
  finite = _mm_movemask_pd(ok) == 3;
  for (int r = 0; r < Dim; ++r) {
    alignas(16) double l[2], h[2];
    _mm_store_pd(l, lo[r]);
    _mm_store_pd(h, hi[r]);
    for (int j = 0; j < 2; ++j) {
      box.lo[(2 * r + j) % Dim] = std::min(box.lo[(2 * r + j) % Dim], l[j]);
      box.hi[(2 * r + j) % Dim] = std::max(box.hi[(2 * r + j) % Dim], h[j]);
    }
  }
#endif
  for (; i < points.size(); ++i)
    for (int a = 0; a < Dim; ++a) {
      const double x = points[i][a];
      finite &= x - x == 0;
      box.lo[a] = std::min(box.lo[a], x);
      box.hi[a] = std::max(box.hi[a], x);
    }
  out = box;
  return finite;
}

template <int Dim>
Box<Dim> checked_bounding_box(std::span<const Vec<Dim>> points) {
  if (points.empty()) throw InputError("empty point set: there is nothing to build a tree of");
  if (points.size() >= 0xffffffffu) throw InputError("too many points (at most 2^32 - 2)");
  constexpr std::size_t kGrain = std::size_t(1) << 16;
  const std::size_t chunks = parallel::chunk_count(points.size(), kGrain);
  std::vector<Box<Dim>> boxes(chunks, Box<Dim>{points[0], points[0]});
  std::vector<std::size_t> bad(chunks, points.size());
  parallel::for_chunks(points.size(), kGrain, [&](std::size_t b, std::size_t e) {
    const bool finite = extend_box<Dim>(points.subspan(b, e - b), boxes[b / kGrain]);
    if (!finite)
      for (std::size_t i = b; i < e && bad[b / kGrain] == points.size(); ++i)
        if (!is_finite<Dim>(points[i])) bad[b / kGrain] = i;
  });
  for (std::size_t i : bad)
    if (i != points.size())
      throw InputError("point " + std::to_string(i) + " (0-based) has a non-finite coordinate " +
                       to_string<Dim>(points[i]));
  Box<Dim> box = boxes[0];
  for (const auto& b : boxes)
    for (int a = 0; a < Dim; ++a) {
      box.lo[a] = std::min(box.lo[a], b.lo[a]);
      box.hi[a] = std::max(box.hi[a], b.hi[a]);
    }
  if (points.size() >= 2 && box.lo == box.hi)
    throw InputError("all " + std::to_string(points.size()) + " points are identical at " +
                     to_string<Dim>(box.lo) + ": their bounding box is a single point");
  return box;
}

}  // namespace

template <int Dim>
LinearOrthtree<Dim> LinearOrthtree<Dim>::build(std::span<const Point> points,
                                               const LinearOrthtreeParams& params) {
  if (params.capacity == 0) throw ParameterError("capacity must be at least 1 (got 0)");
  if (params.max_depth < -1)
    throw ParameterError("max_depth must be >= 0, or -1 for the deepest possible (got " +
                         std::to_string(params.max_depth) + ")");
  if (params.max_depth > kMaxKeyLevels)
    throw ParameterError("max_depth " + std::to_string(params.max_depth) +
                         " exceeds the linear tree's key depth " + std::to_string(kMaxKeyLevels) +
                         " (64-bit Morton keys; the pointer Orthtree goes deeper)");
  return parallel::with_threads(params.threads, [&] {
    LinearOrthtree t;
    const auto [o, s] = Orthtree<Dim>::root_cube_for(checked_bounding_box<Dim>(points));
    const int rep = std::min(kMaxKeyLevels, Orthtree<Dim>::max_representable_depth(o, s));
    if (params.max_depth > rep)
      throw ParameterError("max_depth " + std::to_string(params.max_depth) +
                           " cannot be represented: for the root cube at " + to_string<Dim>(o) +
                           " with side " + to_string<1>({s}) + ", split planes below depth " +
                           std::to_string(rep) + " are not exact doubles (use max_depth " +
                           std::to_string(rep) + " or less)");
    t.origin_ = o;
    t.side_ = s;
    t.capacity_ = params.capacity;
    t.max_depth_ = params.max_depth < 0 ? rep : params.max_depth;
    Builder b{t, points, t.max_depth_, t.capacity_};
    b.build();
    return t;
  });
}

// ---- geometry and queries ----------------------------------------------------------------

template <int Dim>
double LinearOrthtree<Dim>::side(int level) const {
  return std::ldexp(side_, -level);
}

template <int Dim>
typename LinearOrthtree<Dim>::Coord LinearOrthtree<Dim>::leaf_coord(std::size_t i) const {
  const Key cell = key_[i] >> (Dim * (max_depth_ - level_[i]));
  Coord c;
  for (int a = 0; a < Dim; ++a) c[a] = compact<Dim>(cell >> a);
  return c;
}

template <int Dim>
Box<Dim> LinearOrthtree<Dim>::cell(std::size_t i) const {
  const Coord c = leaf_coord(i);
  const double h = side(level_[i]);
  Box<Dim> b;
  for (int a = 0; a < Dim; ++a) {
    b.lo[a] = origin_[a] + static_cast<double>(c[a]) * h;
    b.hi[a] = b.lo[a] + h;
  }
  return b;
}

template <int Dim>
int LinearOrthtree<Dim>::depth() const {
  return level_.empty() ? 0 : *std::max_element(level_.begin(), level_.end());
}

template <int Dim>
std::optional<typename LinearOrthtree<Dim>::Key> LinearOrthtree<Dim>::key_of(const Point& p) const {
  if (level_.empty()) return std::nullopt;
  for (int a = 0; a < Dim; ++a)
    if (!(p[a] >= origin_[a] && p[a] <= origin_[a] + side_)) return std::nullopt;  // NaN too
  return Quantiser<Dim>(origin_, side_, max_depth_).key(p);
}

template <int Dim>
std::size_t LinearOrthtree<Dim>::locate_key(Key key) const {
  const auto it = std::upper_bound(key_.begin(), key_.end(), key);
  return static_cast<std::size_t>(it - key_.begin()) - 1;
}

template <int Dim>
std::size_t LinearOrthtree<Dim>::locate(const Point& p) const {
  const auto key = key_of(p);
  return key ? locate_key(*key) : kNoLeaf;
}

template class LinearOrthtree<2>;
template class LinearOrthtree<3>;

}  // namespace treemesh::tree
