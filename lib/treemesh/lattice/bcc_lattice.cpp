// The graded BCC lattice of a face+edge balanced octree (bcc_lattice.h).
#include "treemesh/lattice/bcc_lattice.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"
#include "treemesh/lattice/flat_index.h"
#include "treemesh/tree/neighbour.h"

namespace treemesh::lattice {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, 8);
  return b;
}
std::uint64_t point_hash(const Vec<3>& p) {
  return mix64(bits(p[0]) ^ mix64(bits(p[1]) ^ mix64(bits(p[2]))));
}

/// Lattice vertices by position: an open-addressing table of vertex ids (linear probing, load
/// <= 1/2) over the vertex array itself, so a slot costs 4 bytes.
class VertexIndex {
 public:
  static constexpr std::uint32_t kEmpty = 0xffffffffu;
  /// The id of p in `vertices`, appending p (and the next id) when it is new; `fresh` says which.
  std::uint32_t find_or_add(const Vec<3>& p, std::vector<Vec<3>>& vertices, bool& fresh) {
    if (2 * (vertices.size() + 1) > slots_.size()) grow(vertices);
    std::size_t i = point_hash(p) & mask_;
    for (;; i = (i + 1) & mask_) {
      const std::uint32_t id = slots_[i];
      if (id == kEmpty) break;
      const Vec<3>& q = vertices[id];
      if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2]) {
        fresh = false;
        return id;
      }
    }
    const auto id = static_cast<std::uint32_t>(vertices.size());
    slots_[i] = id;
    vertices.push_back(p);
    fresh = true;
    return id;
  }

 private:
  void grow(const std::vector<Vec<3>>& vertices) {
    std::size_t capacity = std::max<std::size_t>(64, 2 * slots_.size());
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    for (std::uint32_t id = 0; id < vertices.size(); ++id) {
      std::size_t i = point_hash(vertices[id]) & mask_;
      while (slots_[i] != kEmpty) i = (i + 1) & mask_;
      slots_[i] = id;
    }
  }
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
};

/// Lattice vertex ids by position: keyed by the integer coordinates in half finest sides packed
/// into 64 bits (21 per axis) when the tree is at most 19 levels deep; deeper trees hash the
/// doubles. Ids are given in order of first find_or_add.
struct Grid {
  Vec<3> origin;
  bool packed;
  double unit_inv;                      ///< 1 / (half the finest side)
  explicit Grid(const tree::Octree& t)  // Octree::depth() walks the tree: once per lattice
      : origin(t.origin()),
        packed(t.depth() <= 19),
        unit_inv(std::ldexp(2.0 / t.side(), t.depth())) {}
};
class PointTable {
 public:
  PointTable(const Grid& g, std::size_t expected) : g_(g), packed_index_(g.packed ? expected : 0) {}
  std::uint32_t find_or_add(const Vec<3>& p, std::vector<Vec<3>>& vertices, bool& fresh) {
    if (!g_.packed) return index_.find_or_add(p, vertices, fresh);
    std::uint64_t key = 0;
    for (int a = 2; a >= 0; --a)
      key = key << 21 | static_cast<std::uint64_t>((p[a] - g_.origin[a]) * g_.unit_inv);
    const auto next = static_cast<std::uint32_t>(vertices.size());
    const std::uint32_t id = packed_index_.insert(key, next);
    fresh = id == next;
    if (fresh) vertices.push_back(p);
    return id;
  }

 private:
  const Grid& g_;
  FlatMap64 packed_index_;  ///< packed integer coordinates -> vertex id
  VertexIndex index_;       ///< deeper trees: by the doubles
};

Vec<3> mid(const Vec<3>& a, const Vec<3>& b) {
  return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
}

/// The lattice tets of a run of leaves, with vertex ids local to the run (in order of first use).
class Builder {
 public:
  Builder(const tree::Octree& t, const Grid& g, bool tet_cells, std::size_t leaves)
      : t_(t), tet_cells_(tet_cells), table_(g, 3 * leaves) {
    out_.vertices.reserve(3 * leaves);
    out_.vertex_kind.reserve(3 * leaves);
    out_.tets.reserve(14 * leaves);
    out_.tet_kind.reserve(14 * leaves);
    if (tet_cells_) out_.tet_cell.reserve(14 * leaves);
  }

  BccLattice run(const tree::NodeId* leaves, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) emit_leaf(leaves[k]);
    return std::move(out_);
  }

 private:
  std::uint32_t vertex(const Vec<3>& p, VertexKind kind) {
    // The points of the current leaf (corners, centre, edge midpoints, face centres, neighbour
    // centres) lie on its grid of half sides, at offsets -1..5 from its parent's low corner: a
    // memo shared by consecutive sibling leaves in front of the global table (same ids, in the
    // same order of first use).
    int slot = 0;
    for (int a = 0; a < 3; ++a) {
      const double o = (p[a] - memo_lo_[a]) * leaf_inv_half_;
      const int oi = o >= -1 && o <= 5 ? static_cast<int>(o) : -2;
      if (!(o == oi && oi >= -1)) {
        slot = -1;
        break;
      }
      slot = 7 * slot + oi + 1;
    }
    if (slot >= 0 && memo_stamp_[slot] == memo_stamp_now_) return memo_id_[slot];
    bool fresh = false;
    const std::uint32_t id = table_.find_or_add(p, out_.vertices, fresh);
    if (fresh) out_.vertex_kind.push_back(kind);
    if (slot >= 0) memo_stamp_[slot] = memo_stamp_now_, memo_id_[slot] = id;
    return id;
  }

  /// Orientation of (a, b, c, d): the points lie on the current leaf's grid of half sides
  /// within 4 half sides of each other, so the determinant of the scaled differences is a
  /// small integer, exact in doubles; anything else goes to CGAL's exact predicate.
  int orientation(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& d) const {
    double m[3][3];
    const Vec<3>* q[3] = {&b, &c, &d};
    bool small = true;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) {
        m[i][k] = ((*q[i])[k] - a[k]) * leaf_inv_half_;
        small = small && m[i][k] == std::floor(m[i][k]) && std::fabs(m[i][k]) <= 8;
      }
    if (!small)
      return CGAL::orientation(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]),
                               K::Point_3(c[0], c[1], c[2]), K::Point_3(d[0], d[1], d[2]));
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    return det > 0 ? 1 : det < 0 ? -1 : 0;
  }

  void tet(const Vec<3>& a, VertexKind ka, const Vec<3>& b, VertexKind kb, const Vec<3>& c,
           VertexKind kc, const Vec<3>& d, VertexKind kd, TetKind kind, tree::NodeId cell) {
    std::array<std::uint32_t, 4> v{vertex(a, ka), vertex(b, kb), vertex(c, kc), vertex(d, kd)};
    const int o = orientation(a, b, c, d);
    if (o == 0) throw Error("graded BCC lattice: a flat tet in leaf " + std::to_string(cell));
    if (o < 0) std::swap(v[2], v[3]);
    out_.tets.push_back(v);
    out_.tet_kind.push_back(kind);
    if (tet_cells_) out_.tet_cell.push_back(cell);
  }

  static Vec<3> corner(const Box<3>& b, int bits) {
    return {bits & 1 ? b.hi[0] : b.lo[0], bits & 2 ? b.hi[1] : b.lo[1],
            bits & 4 ? b.hi[2] : b.lo[2]};
  }
  static Vec<3> centre(const Box<3>& b) { return mid(b.lo, b.hi); }

  [[noreturn]] void unbalanced(tree::NodeId o) const {
    throw InputError("the octree is not face+edge balanced at the leaf " + std::to_string(o) +
                     " (cell " + to_string<3>(t_.cell(o).lo) + " side " +
                     std::to_string(t_.side(t_.node(o).level)) +
                     "): a neighbour across a face or edge is more than one level finer");
  }

  /// A same-level internal neighbour n of leaf o that is split: its children containing p (a
  /// point on the shared face or edge) must be leaves, else o is not balanced. True when split.
  bool finer(tree::NodeId o, const std::optional<tree::NodeId>& n, const Vec<3>& p) const {
    if (!n || t_.node(*n).level != t_.node(o).level || t_.is_leaf(*n)) return false;
    for (int s = 0; s < 8; ++s) {
      const tree::NodeId ch = t_.child(*n, s);
      if (t_.cell(ch).contains(p) && !t_.is_leaf(ch)) unbalanced(o);
    }
    return true;
  }

  /// The face neighbour of the current leaf across (axis, side), queried once per leaf.
  const std::optional<tree::NodeId>& face_nb(tree::NodeId o, int axis, int side) {
    const int k = 2 * axis + (side > 0 ? 1 : 0);
    if (!face_known_[k]) {
      face_[k] = tree::face_neighbour<3>(t_, o, axis, side);
      face_known_[k] = true;
    }
    return face_[k];
  }

  /// Does the edge of o along `axis` with the other two axes at bits (bu, bv) carry a midpoint?
  /// Computed once per edge of the current leaf.
  bool edge_midpoint(tree::NodeId o, const Box<3>& b, int axis, int u, int bu, int v, int bv) {
    const int bits_lo = (bu << u) | (bv << v);
    const int id = 4 * axis + ((bits_lo >> (axis == 0 ? 1 : 0)) & 1) +
                   2 * ((bits_lo >> (axis == 2 ? 1 : 2)) & 1);
    if (mid_[id] >= 0) return mid_[id] != 0;
    const Vec<3> m = mid(corner(b, bits_lo), corner(b, bits_lo | (1 << axis)));
    const int su = bu ? 1 : -1, sv = bv ? 1 : -1;
    tree::Direction<3> d{0, 0, 0};
    d[u] = static_cast<std::int8_t>(su);
    d[v] = static_cast<std::int8_t>(sv);
    bool any = finer(o, face_nb(o, u, su), m);
    any = finer(o, face_nb(o, v, sv), m) || any;
    any = finer(o, tree::neighbour<3>(t_, o, d), m) || any;
    mid_[id] = any ? 1 : 0;
    return any;
  }

  void emit_leaf(tree::NodeId o) {
    for (auto& k : face_known_) k = false;
    for (auto& k : mid_) k = -1;
    const Box<3> b = t_.cell(o);
    leaf_inv_half_ = 2.0 / (b.hi[0] - b.lo[0]);
    const tree::NodeId parent = t_.node(o).parent;
    if (parent == tree::kNoNode || parent != memo_parent_) {
      ++memo_stamp_now_;
      memo_parent_ = parent;
      memo_lo_ = parent == tree::kNoNode ? b.lo : t_.cell(parent).lo;
    }
    const Vec<3> c = centre(b);
    const int level = t_.node(o).level;
    for (int a = 0; a < 3; ++a)
      for (int s : {-1, +1}) {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        const int fixed = s > 0 ? 1 << a : 0;
        // Face corners in cyclic order over (u, v) bits (0,0) (1,0) (1,1) (0,1).
        const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        Vec<3> p[4];
        for (int k = 0; k < 4; ++k) p[k] = corner(b, fixed | (uv[k][0] << u) | (uv[k][1] << v));
        const Vec<3> d = mid(p[0], p[2]);  // face centre
        // Edge k runs p[k] -> p[k+1]; it lies along v when k is 0 or 2... derive from the bits.
        bool has_mid[4];
        for (int k = 0; k < 4; ++k) {
          const int k1 = (k + 1) % 4;
          const bool along_u = uv[k][0] != uv[k1][0];
          const int ax = along_u ? u : v;     // the edge's direction
          const int other = along_u ? v : u;  // the other in-face axis, fixed bit
          const int other_bit = along_u ? uv[k][1] : uv[k][0];
          has_mid[k] = edge_midpoint(o, b, ax, a, s > 0 ? 1 : 0, other, other_bit);
        }
        const auto nb = face_nb(o, a, s);
        if (nb && t_.node(*nb).level == level && !t_.is_leaf(*nb)) {
          finer(o, nb, d);  // balance check
          // Finer across s: quadrisected tets around the face centre (every edge has m).
          for (int k = 0; k < 4; ++k) {
            const Vec<3>& p1 = p[k];
            const Vec<3>& p2 = p[(k + 1) % 4];
            const Vec<3> m = mid(p1, p2);
            tet(p1, VertexKind::corner, m, VertexKind::edge_midpoint, d, VertexKind::face_centre, c,
                VertexKind::centre, TetKind::quadrisected, o);
            tet(m, VertexKind::edge_midpoint, p2, VertexKind::corner, d, VertexKind::face_centre, c,
                VertexKind::centre, TetKind::quadrisected, o);
          }
        } else if (nb && t_.node(*nb).level == level) {
          if (s < 0) continue;  // the pair is emitted from the low side
          const Vec<3> c2 = centre(t_.cell(*nb));
          for (int k = 0; k < 4; ++k) {
            const Vec<3>& p1 = p[k];
            const Vec<3>& p2 = p[(k + 1) % 4];
            if (!has_mid[k]) {
              tet(p1, VertexKind::corner, p2, VertexKind::corner, c, VertexKind::centre, c2,
                  VertexKind::centre, TetKind::bcc, o);
            } else {
              const Vec<3> m = mid(p1, p2);
              tet(p1, VertexKind::corner, m, VertexKind::edge_midpoint, c, VertexKind::centre, c2,
                  VertexKind::centre, TetKind::bisected, o);
              tet(m, VertexKind::edge_midpoint, p2, VertexKind::corner, c, VertexKind::centre, c2,
                  VertexKind::centre, TetKind::bisected, o);
            }
          }
        } else if (nb) {
          // A larger leaf: no edge midpoints (balance); split along the diagonal through the
          // larger face's centre, which is the corner of s at the centre of the parent's face.
          for (int k = 0; k < 4; ++k)
            if (has_mid[k]) unbalanced(o);
          const Box<3> pb = t_.cell(t_.node(o).parent);
          Vec<3> pc = centre(pb);
          pc[a] = s > 0 ? pb.hi[a] : pb.lo[a];
          int k0 = 0;
          for (int k = 0; k < 4; ++k)
            if (p[k][0] == pc[0] && p[k][1] == pc[1] && p[k][2] == pc[2]) k0 = k;
          half_pyramids(p, k0, c, o);
        } else {
          // The root's boundary.
          if (!(has_mid[0] || has_mid[1] || has_mid[2] || has_mid[3])) {
            half_pyramids(p, 0, c, o);
            continue;
          }
          for (int k = 0; k < 4; ++k) {
            const Vec<3>& p1 = p[k];
            const Vec<3>& p2 = p[(k + 1) % 4];
            if (!has_mid[k]) {
              tet(p1, VertexKind::corner, p2, VertexKind::corner, d, VertexKind::face_centre, c,
                  VertexKind::centre, TetKind::boundary_fan, o);
            } else {
              const Vec<3> m = mid(p1, p2);
              tet(p1, VertexKind::corner, m, VertexKind::edge_midpoint, d, VertexKind::face_centre,
                  c, VertexKind::centre, TetKind::boundary_fan, o);
              tet(m, VertexKind::edge_midpoint, p2, VertexKind::corner, d, VertexKind::face_centre,
                  c, VertexKind::centre, TetKind::boundary_fan, o);
            }
          }
        }
      }
  }

  /// Two half pyramids over the face p[0..3] with apex c, split along the diagonal p[k0] p[k0+2].
  void half_pyramids(const Vec<3>* p, int k0, const Vec<3>& c, tree::NodeId o) {
    const Vec<3>& a = p[k0];
    const Vec<3>& b = p[(k0 + 1) % 4];
    const Vec<3>& e = p[(k0 + 2) % 4];
    const Vec<3>& f = p[(k0 + 3) % 4];
    tet(a, VertexKind::corner, b, VertexKind::corner, e, VertexKind::corner, c, VertexKind::centre,
        TetKind::half_pyramid, o);
    tet(a, VertexKind::corner, e, VertexKind::corner, f, VertexKind::corner, c, VertexKind::centre,
        TetKind::half_pyramid, o);
  }

  const tree::Octree& t_;
  bool tet_cells_;
  PointTable table_;
  BccLattice out_;
  // Per-leaf memo of the neighbour queries: face neighbours (2 axis + side) and edge midpoints
  // (4 axis + the bits of the next two axes in ascending order; -1 unknown).
  std::optional<tree::NodeId> face_[6];
  bool face_known_[6] = {};
  int mid_[12] = {};
  // Memo of vertex ids by offset from the parent's low corner in leaf half sides (-1..5),
  // valid while memo_stamp_[slot] == memo_stamp_now_ (a new stamp per run of siblings).
  double leaf_inv_half_ = 0;
  Vec<3> memo_lo_{};
  tree::NodeId memo_parent_ = tree::kNoNode;
  std::uint32_t memo_stamp_now_ = 0;
  std::uint32_t memo_stamp_[343] = {};
  std::uint32_t memo_id_[343] = {};
};

}  // namespace

mesh::TetMesh BccLattice::as_mesh() const {
  mesh::TetMesh m;
  m.vertices = vertices;
  m.cells = tets;
  m.cell_region.assign(tets.size(), 0);
  return m;
}

BccLattice graded_bcc_lattice(const tree::Octree& t, const LatticeParams& params) {
  std::vector<tree::NodeId> leaves;
  leaves.reserve(t.leaf_count());
  t.for_each_leaf([&](tree::NodeId o) { leaves.push_back(o); });
  // Chunks of leaves in parallel, each with its own vertex ids; merged in chunk order, a chunk's
  // new vertices numbered in its own order of first use: the numbering of one serial pass over
  // the leaves, for every thread count (docs/architecture.md, "Threads").
  constexpr std::size_t kGrain = 2048;
  BccLattice out;
  const Grid grid(t);
  PointTable table(grid, 3 * leaves.size());
  out.vertices.reserve(3 * leaves.size());
  out.vertex_kind.reserve(3 * leaves.size());
  out.tets.reserve(14 * leaves.size());
  out.tet_kind.reserve(14 * leaves.size());
  if (params.tet_cells) out.tet_cell.reserve(14 * leaves.size());
  std::vector<std::uint32_t> ids;
  const parallel::CallerThread caller;
  parallel::ordered<BccLattice>(
      leaves.size(), kGrain,
      [&](std::size_t begin, std::size_t end) {
        return Builder(t, grid, params.tet_cells, end - begin)
            .run(leaves.data() + begin, end - begin);
      },
      [&](BccLattice&& c, std::size_t, std::size_t end) {
        ids.resize(c.vertices.size());
        for (std::size_t k = 0; k < c.vertices.size(); ++k) {
          bool fresh = false;
          ids[k] = table.find_or_add(c.vertices[k], out.vertices, fresh);
          if (fresh) out.vertex_kind.push_back(c.vertex_kind[k]);
        }
        for (const auto& v : c.tets)
          out.tets.push_back({ids[v[0]], ids[v[1]], ids[v[2]], ids[v[3]]});
        out.tet_kind.insert(out.tet_kind.end(), c.tet_kind.begin(), c.tet_kind.end());
        out.tet_cell.insert(out.tet_cell.end(), c.tet_cell.begin(), c.tet_cell.end());
        if (params.progress && caller.here()) params.progress({"lattice", end, leaves.size()});
      });
  return out;
}

}  // namespace treemesh::lattice
