// The graded BCC lattice of a face+edge balanced octree (bcc_lattice.h).
#include "treemesh/lattice/bcc_lattice.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cstring>
#include <string>
#include <unordered_map>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/tree/neighbour.h"

namespace treemesh::lattice {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

struct Key {
  std::uint64_t x, y, z;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

Vec<3> mid(const Vec<3>& a, const Vec<3>& b) {
  return {0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])};
}

class Builder {
 public:
  explicit Builder(const tree::Octree& t) : t_(t) {}

  BccLattice run() {
    t_.for_each_leaf([&](tree::NodeId o) { emit_leaf(o); });
    return std::move(out_);
  }

 private:
  std::uint32_t vertex(const Vec<3>& p, VertexKind kind) {
    Key k;
    std::memcpy(&k.x, &p[0], 8);
    std::memcpy(&k.y, &p[1], 8);
    std::memcpy(&k.z, &p[2], 8);
    auto [it, fresh] = index_.try_emplace(k, static_cast<std::uint32_t>(out_.vertices.size()));
    if (fresh) {
      out_.vertices.push_back(p);
      out_.vertex_kind.push_back(kind);
    }
    return it->second;
  }

  void tet(const Vec<3>& a, VertexKind ka, const Vec<3>& b, VertexKind kb, const Vec<3>& c,
           VertexKind kc, const Vec<3>& d, VertexKind kd, TetKind kind, tree::NodeId cell) {
    std::array<std::uint32_t, 4> v{vertex(a, ka), vertex(b, kb), vertex(c, kc), vertex(d, kd)};
    const auto o = CGAL::orientation(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]),
                                     K::Point_3(c[0], c[1], c[2]), K::Point_3(d[0], d[1], d[2]));
    if (o == CGAL::COPLANAR) throw Error("graded BCC lattice: a flat tet in leaf " + std::to_string(cell));
    if (o == CGAL::NEGATIVE) std::swap(v[2], v[3]);
    out_.tets.push_back(v);
    out_.tet_kind.push_back(kind);
    out_.tet_cell.push_back(cell);
  }

  static Vec<3> corner(const Box<3>& b, int bits) {
    return {bits & 1 ? b.hi[0] : b.lo[0], bits & 2 ? b.hi[1] : b.lo[1], bits & 4 ? b.hi[2] : b.lo[2]};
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

  /// Does the edge of o along `axis` with the other two axes at bits (bu, bv) carry a midpoint?
  bool edge_midpoint(tree::NodeId o, const Box<3>& b, int axis, int u, int bu, int v, int bv) const {
    int bits_lo = (bu << u) | (bv << v);
    const Vec<3> m = mid(corner(b, bits_lo), corner(b, bits_lo | (1 << axis)));
    const int su = bu ? 1 : -1, sv = bv ? 1 : -1;
    tree::Direction<3> d{0, 0, 0};
    d[u] = static_cast<std::int8_t>(su);
    d[v] = static_cast<std::int8_t>(sv);
    bool any = finer(o, tree::face_neighbour<3>(t_, o, u, su), m);
    any = finer(o, tree::face_neighbour<3>(t_, o, v, sv), m) || any;
    any = finer(o, tree::neighbour<3>(t_, o, d), m) || any;
    return any;
  }

  void emit_leaf(tree::NodeId o) {
    const Box<3> b = t_.cell(o);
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
          const int ax = along_u ? u : v;        // the edge's direction
          const int other = along_u ? v : u;     // the other in-face axis, fixed bit
          const int other_bit = along_u ? uv[k][1] : uv[k][0];
          has_mid[k] = edge_midpoint(o, b, ax, a, s > 0 ? 1 : 0, other, other_bit);
        }
        const auto nb = tree::face_neighbour<3>(t_, o, a, s);
        if (nb && t_.node(*nb).level == level && !t_.is_leaf(*nb)) {
          finer(o, nb, d);  // balance check
          // Finer across s: quadrisected tets around the face centre (every edge has m).
          for (int k = 0; k < 4; ++k) {
            const Vec<3>& p1 = p[k];
            const Vec<3>& p2 = p[(k + 1) % 4];
            const Vec<3> m = mid(p1, p2);
            tet(p1, VertexKind::corner, m, VertexKind::edge_midpoint, d, VertexKind::face_centre,
                c, VertexKind::centre, TetKind::quadrisected, o);
            tet(m, VertexKind::edge_midpoint, p2, VertexKind::corner, d, VertexKind::face_centre,
                c, VertexKind::centre, TetKind::quadrisected, o);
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
  BccLattice out_;
  std::unordered_map<Key, std::uint32_t, KeyHash> index_;
};

}  // namespace

mesh::TetMesh BccLattice::as_mesh() const {
  mesh::TetMesh m;
  m.vertices = vertices;
  m.cells = tets;
  m.cell_region.assign(tets.size(), 0);
  return m;
}

BccLattice graded_bcc_lattice(const tree::Octree& t) { return Builder(t).run(); }

}  // namespace treemesh::lattice
