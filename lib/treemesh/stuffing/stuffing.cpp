// Isosurface stuffing on the graded BCC lattice (stuffing.h; docs/mesh3d.md "Stuffing"): cut
// points, any-order warping, the paper's stencils with the quad-diagonal rules A and B, integer
// orientation, tets whose four vertices are all zero discarded. With graded_surface also the
// graded tets' stencils, Steiner vertices for cyclic prisms and refused warps (stuffing.h).
#include "treemesh/stuffing/stuffing.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"
#include "treemesh/geometry/tet_boundary.h"
#include "treemesh/lattice/flat_index.h"

namespace treemesh::stuffing {

namespace {

using I3 = std::array<std::int64_t, 3>;

using mesh::edge_key;

/// A cut lattice edge (endpoints of strictly opposite signs before warping).
struct Cut {
  std::uint32_t a, b;  // a < b
  double t = 0;        // fraction of the edge from its inside end to the cut point
  bool is_long;        // the warp threshold's class: alpha_long (also for graded tets' edges)
  bool alive = true;
  bool a_inside;                                       // a is the inside end
  double t_a() const { return a_inside ? t : 1 - t; }  // fraction from a
};

constexpr std::uint32_t kNone = 0xffffffffu;

class Stuffer {
 public:
  Stuffer(const lattice::BccLattice& lat, const Vec<3>& origin, double unit, const Field& field,
          const StuffingParams& params, StuffingStats& st, std::vector<std::uint32_t>* source)
      : lat_(lat),
        field_(field),
        params_(params),
        st_(st),
        source_(source),
        origin_(origin),
        unit_(unit) {
    // Lattice coordinates are recomputed where needed (exact: origin and unit are powers of two
    // apart from the vertices); here they are checked once, and the lattice's extent found.
    for (int a = 0; a < 3; ++a) lo_[a] = INT64_MAX, hi_[a] = INT64_MIN;
    for (const auto& p : lat.vertices)
      for (int a = 0; a < 3; ++a) {
        const double x = (p[a] - origin[a]) / unit;
        const std::int64_t l = std::llround(x);
        if (static_cast<double>(l) != x)
          throw Error("stuffing: lattice vertex " + to_string<3>(p) +
                      " is not on the finest grid (unit " + std::to_string(unit) + ")");
        lo_[a] = std::min(lo_[a], l);
        hi_[a] = std::max(hi_[a], l);
      }
  }

  mesh::TetMesh run() {
    st_.lattice_vertices = lat_.vertices.size();
    st_.lattice_tets = lat_.tets.size();
    signs();
    cuts();
    if (st_.graded_cut_tets == 0) {
      warp();
      st_.warp_rounds = 1;
      return stencils();
    }
    // The surface crosses graded tets: warping has no guarantee there. Warp, stuff, and refuse
    // the warps of the lattice vertices of every lattice tet that made a non-positive tet.
    const std::vector<std::int8_t> sign0 = sign_;
    std::vector<char> refused(lat_.vertices.size(), 0);
    std::vector<std::uint32_t> source;
    if (!source_) source_ = &source;
    for (int round = 1;; ++round) {
      warp(&refused);
      source_->clear();
      mesh::TetMesh m = stencils();
      st_.warp_rounds = round;
      std::size_t added = 0;
      std::size_t bad = SIZE_MAX;
      for (std::size_t c = 0; c < m.cells.size(); ++c) {
        const auto& q = m.cells[c];
        if (mesh::volume6(m.vertices[q[0]], m.vertices[q[1]], m.vertices[q[2]], m.vertices[q[3]]) >
            0)
          continue;
        bad = c;
        for (auto v : lat_.tets[(*source_)[c]])
          if (warp_cut_[v] != kNone && !refused[v]) refused[v] = 1, ++added;
      }
      if (bad == SIZE_MAX) {
        if (source_ == &source) source_ = nullptr;
        return m;
      }
      if (added == 0 || round == 8)
        throw Error("stuffing: a tet of the graded lattice near " +
                    to_string<3>(m.vertices[m.cells[bad][0]]) +
                    " stays inverted after refusing its warps (the surface is too complex for "
                    "the cells there)");
      st_.warps_refused += added;
      sign_ = sign0;
      for (auto& e : cuts_) e.alive = true;
      m_ = mesh::TetMesh{};
      inner_.clear();
      st_.kept_whole = st_.stencil_tets = st_.quadruple_zero_discarded = st_.inverted_bcc = 0;
      st_.steiner_points = 0;
      st_.warped = 0;
    }
  }

  /// stuff()'s graded_vertex for the last stencils (stuffing.h).
  void graded_vertices(std::size_t n, std::vector<char>& out) const {
    out.assign(n, 0);
    if (st_.graded_cut_tets == 0) return;
    std::vector<char> near(lat_.vertices.size(), 0), cut_end(lat_.vertices.size(), 0);
    for (std::size_t t = 0; t < lat_.tets.size(); ++t)
      if (!is_bcc(t))
        for (auto v : lat_.tets[t]) near[v] = 1;
    for (std::size_t c = 0; c < cuts_.size(); ++c) {
      const Cut& e = cuts_[c];
      cut_end[e.a] = cut_end[e.b] = 1;
      if (cut_out_[c] != kNone && (near[e.a] || near[e.b])) out[cut_out_[c]] = 1;
    }
    for (std::uint32_t v = 0; v < lat_.vertices.size(); ++v)
      if (lattice_out_[v] != kNone && near[v] && (cut_end[v] || warp_cut_[v] != kNone))
        out[lattice_out_[v]] = 1;
    for (auto v : steiner_out_) out[v] = 1;
  }

 private:
  /// Integer lattice coordinates of vertex v (units of `unit`; black all even, red all odd).
  I3 L(std::uint32_t v) const {
    const Vec<3>& p = lat_.vertices[v];
    // Exact integers (checked in the constructor): a conversion, no rounding needed.
    return {static_cast<std::int64_t>((p[0] - origin_[0]) / unit_),
            static_cast<std::int64_t>((p[1] - origin_[1]) / unit_),
            static_cast<std::int64_t>((p[2] - origin_[2]) / unit_)};
  }
  /// Not on the lattice's outer boundary (the root cube's faces).
  bool strictly_inside_lattice(std::uint32_t v) const {
    const I3 l = L(v);
    for (int a = 0; a < 3; ++a)
      if (l[a] == lo_[a] || l[a] == hi_[a]) return false;
    return true;
  }
  /// Axis-parallel: a BCC tet's long edges (two per tet, at every level); its four short ones
  /// change all three coordinates. Graded tets have other edges too (face diagonals), all short.
  bool is_long(std::uint32_t a, std::uint32_t b) const {
    const I3 la = L(a), lb = L(b);
    int differ = 0;
    for (int k = 0; k < 3; ++k) differ += la[k] != lb[k];
    return differ == 1;
  }
  /// A BCC tet's short edge: all three coordinates change by the same amount.
  bool is_short(std::uint32_t a, std::uint32_t b) const {
    const I3 la = L(a), lb = L(b);
    const std::int64_t d = std::abs(la[0] - lb[0]);
    return d != 0 && std::abs(la[1] - lb[1]) == d && std::abs(la[2] - lb[2]) == d;
  }
  bool is_bcc(std::size_t t) const { return lat_.tet_kind[t] == lattice::TetKind::bcc; }
  /// The position of a cut point, recomputed (the same expression each time: the same bits).
  Vec<3> cut_pos(const Cut& e) const {
    const Vec<3>& pin = lat_.vertices[e.a_inside ? e.a : e.b];
    const Vec<3>& pout = lat_.vertices[e.a_inside ? e.b : e.a];
    Vec<3> c;
    for (int k = 0; k < 3; ++k) c[k] = pin[k] + e.t * (pout[k] - pin[k]);
    return c;
  }
  /// The current position of lattice vertex v (its cut point once warped).
  Vec<3> pos(std::uint32_t v) const {
    return warp_cut_[v] == kNone ? lat_.vertices[v] : cut_pos(cuts_[warp_cut_[v]]);
  }

  /// Progress: one unit per vertex sign, per tet in cuts and per tet in stencils; reported from
  /// the calling thread only, about every 2^16 units.
  void advance(std::uint64_t units) {
    const std::uint64_t before = done_;
    done_ += units;
    if (params_.progress && caller_.here() && (before >> 16) != (done_ >> 16))
      params_.progress({"stuffing", done_, lat_.vertices.size() + 2 * lat_.tets.size()});
  }

  /// The signs of the lattice vertices, in parallel chunks (the counts are exact sums; a
  /// non-finite value throws for the first such vertex, as the serial loop would).
  void signs() {
    const std::size_t n = lat_.vertices.size();
    sign_.resize(n);
    constexpr std::size_t kGrain = 4096;
    std::vector<std::array<std::size_t, 3>> counts(parallel::chunk_count(n, kGrain));
    parallel::for_chunks(n, kGrain, [&](std::size_t begin, std::size_t end) {
      auto& c = counts[begin / kGrain];
      c = {0, 0, 0};
      for (std::size_t v = begin; v < end; ++v) {
        const double f = field_.value(lat_.vertices[v]);
        if (!std::isfinite(f))
          throw InputError("the inside/outside function is not finite (" + std::to_string(f) +
                           ") at the lattice vertex " + to_string<3>(lat_.vertices[v]));
        sign_[v] = f > 0 ? 1 : f < 0 ? -1 : 0;
        ++c[f > 0 ? 0 : f < 0 ? 1 : 2];
      }
    });
    for (const auto& c : counts) st_.inside += c[0], st_.outside += c[1], st_.zero += c[2];
    advance(n);
  }

  double bisect(const Vec<3>& in, const Vec<3>& out) const {
    double lo = 0, hi = 1;
    for (int it = 0; it < 40; ++it) {
      const double m = 0.5 * (lo + hi);
      const Vec<3> p{in[0] + m * (out[0] - in[0]), in[1] + m * (out[1] - in[1]),
                     in[2] + m * (out[2] - in[2])};
      const double f = field_.value(p);
      if (f > 0)
        lo = m;
      else if (f < 0)
        hi = m;
      else
        return m;
    }
    return 0.5 * (lo + hi);
  }

  /// Cut points on the edges of BCC tets whose ends have strictly opposite signs, numbered in
  /// order of first appearance (tets ascending, edges (i, j) lexicographic); tets of one sign
  /// (all but the band) cost a sign test only. The numbering is a serial pass; the crossings
  /// (the expensive part) are then found in parallel, each cut on its own.
  void cuts() {
    for (std::size_t t = 0; t < lat_.tets.size(); ++t) {
      const auto& v = lat_.tets[t];
      bool plus = false, minus = false;
      for (auto x : v) plus |= sign_[x] > 0, minus |= sign_[x] < 0;
      if (!(plus && minus)) continue;
      if (!is_bcc(t)) {
        if (!params_.graded_surface)
          throw InputError("the surface crosses a graded lattice tet near " +
                           to_string<3>(lat_.vertices[v[0]]) +
                           ": the octree must be at its finest level around the whole surface");
        ++st_.graded_cut_tets;
      }
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
          if (sign_[v[i]] * sign_[v[j]] >= 0) continue;
          const auto id = static_cast<std::uint32_t>(cuts_.size());
          if (cut_index_.insert(edge_key(v[i], v[j]), id) != id) continue;
          Cut e;
          e.a = std::min(v[i], v[j]);
          e.b = std::max(v[i], v[j]);
          // A graded tet's other edges (face diagonals, centre to edge midpoint) warp with the
          // smaller threshold: alpha_short moved vertices far enough to invert tets there.
          e.is_long = is_long(e.a, e.b) || !is_short(e.a, e.b);
          e.a_inside = sign_[e.a] > 0;
          cuts_.push_back(e);
        }
    }
    advance(lat_.tets.size() / 2);
    parallel::for_chunks(cuts_.size(), 256, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        Cut& e = cuts_[k];
        const Vec<3>& pin = lat_.vertices[e.a_inside ? e.a : e.b];
        const Vec<3>& pout = lat_.vertices[e.a_inside ? e.b : e.a];
        double tt = field_.cut ? field_.cut(pin, pout) : bisect(pin, pout);
        if (!std::isfinite(tt)) tt = 0.5;
        e.t = std::clamp(tt, 1e-12, 1 - 1e-12);
      }
    });
    advance(lat_.tets.size() - lat_.tets.size() / 2);
    st_.cut_points = cuts_.size();
  }

  double fraction_from(std::uint32_t v, const Cut& e) const {
    return v == e.a ? e.t_a() : 1 - e.t_a();
  }
  double alpha(const Cut& e) const {
    return e.is_long ? params_.preset.alpha_long : params_.preset.alpha_short;
  }
  double length(const Cut& e) const {
    const auto& p = lat_.vertices[e.a];
    const auto& q = lat_.vertices[e.b];
    return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                     (p[2] - q[2]) * (p[2] - q[2]));
  }

  /// Any-order warping in ascending vertex id (docs/mesh3d.md, "Stuffing"): only endpoints of cut
  /// edges can be violated, so the pass runs over the (vertex, cut) incidences sorted by vertex,
  /// each vertex's cuts in ascending cut id (the tie-break among equally near violators).
  void warp(const std::vector<char>* refused = nullptr) {
    warp_cut_.assign(lat_.vertices.size(), kNone);
    std::vector<std::uint64_t> inc;
    inc.reserve(2 * cuts_.size());
    for (std::uint32_t k = 0; k < cuts_.size(); ++k) {
      inc.push_back(std::uint64_t(cuts_[k].a) << 32 | k);
      inc.push_back(std::uint64_t(cuts_[k].b) << 32 | k);
    }
    std::sort(inc.begin(), inc.end());
    for (std::size_t i = 0; i < inc.size();) {
      const auto v = std::uint32_t(inc[i] >> 32);
      std::size_t j = i;
      while (j < inc.size() && std::uint32_t(inc[j] >> 32) == v) ++j;
      if (refused && (*refused)[v]) {
        i = j;
        continue;
      }
      double best_d = INFINITY;
      std::uint32_t best = kNone;
      for (std::size_t k = i; k < j; ++k) {
        const auto c = std::uint32_t(inc[k]);
        const Cut& e = cuts_[c];
        if (!e.alive) continue;
        const double fr = fraction_from(v, e);
        if (!(fr < alpha(e))) continue;
        const double d = fr * length(e);
        if (d < best_d) best_d = d, best = c;
      }
      if (best != kNone) {
        warp_cut_[v] = best;
        sign_[v] = 0;
        ++st_.warped;
        for (std::size_t k = i; k < j; ++k) cuts_[std::uint32_t(inc[k])].alive = false;
      }
      i = j;
    }
    // Post-condition 4.5.1: no alive cut point violates an endpoint.
    // (A refused vertex may stay violated.)
    auto violated = [&](std::uint32_t v, double fr, const Cut& e) {
      return fr < alpha(e) && !(refused && (*refused)[v]);
    };
    for (const auto& e : cuts_)
      if (e.alive && (violated(e.a, e.t_a(), e) || violated(e.b, 1 - e.t_a(), e) ||
                      sign_[e.a] * sign_[e.b] >= 0))
        throw Error("stuffing: a cut point still violates an endpoint after warping (a bug)");
  }

  // ---- stencils ------------------------------------------------------------------------------

  /// An output vertex: a lattice vertex (edge == kNone), the cut point of an edge, or a Steiner
  /// vertex (edge == kSteiner, v = its index in the chunk's `steiner` list).
  static constexpr std::uint32_t kSteiner = 0xfffffffeu;
  struct Item {
    std::uint32_t v = 0;
    std::uint32_t edge = 0xffffffffu;
  };
  Item lattice_item(std::uint32_t v) const { return {v, 0xffffffffu}; }
  Item cut_item(std::uint32_t x, std::uint32_t y) const {
    const std::uint32_t c = cut_index_.find(edge_key(x, y));
    if (c == kNone || !cuts_[c].alive)
      throw Error("stuffing: a stencil needs a cut point that does not exist (a bug)");
    return {0, c};
  }
  /// A Steiner vertex of a chunk: its position and reference coordinates.
  struct Steiner {
    Vec<3> p;
    I3 ref;
  };
  /// One chunk of lattice tets' stencils: the output tets as items, oriented, and the counts.
  struct StencilChunk {
    std::vector<std::array<Item, 4>> tets;
    std::vector<std::uint32_t> source;  ///< per tet its lattice tet (when source_ is asked for)
    std::vector<Steiner> steiner;
    std::size_t kept_whole = 0, stencil_tets = 0, quadruple_zero = 0, inverted = 0;
    std::size_t steiner_points = 0;
    bool flat = false;  ///< a tet flat in reference coordinates was refused
  };
  /// Reference coordinates in units of unit/12: lattice vertices at their place, cut points at
  /// their edge's midpoint, Steiner vertices at the centroid of their prism's six vertices (the
  /// integer orientation of docs/mesh3d.md, "Stuffing", scaled by 6).
  I3 ref(const Item& i, const StencilChunk& sc) const {
    if (i.edge == kSteiner) return sc.steiner[i.v].ref;
    if (i.edge == kNone) {
      const I3 l = L(i.v);
      return {12 * l[0], 12 * l[1], 12 * l[2]};
    }
    const Cut& e = cuts_[i.edge];
    const I3 la = L(e.a), lb = L(e.b);
    return {6 * (la[0] + lb[0]), 6 * (la[1] + lb[1]), 6 * (la[2] + lb[2])};
  }
  Vec<3> item_pos(const Item& i) const {
    return i.edge == kNone ? pos(i.v) : cut_pos(cuts_[i.edge]);
  }
  std::uint32_t out_vertex(const Item& i, const std::vector<std::uint32_t>& steiner_ids) {
    if (i.edge == kSteiner) return steiner_ids[i.v];
    std::uint32_t& id = i.edge == kNone ? lattice_out_[i.v] : cut_out_[i.edge];
    if (id == kNone) {
      id = static_cast<std::uint32_t>(m_.vertices.size());
      m_.vertices.push_back(item_pos(i));
      inner_.push_back(i.edge == kNone && sign_[i.v] > 0 && strictly_inside_lattice(i.v));
    }
    return id;
  }
  /// Appends tet (a, b, c, d), positively oriented in reference coordinates. A tet flat there is
  /// a bug for a BCC tet (the paper's stencils never are); for a graded one it sets sc.flat.
  void emit(StencilChunk& out, Item a, Item b, Item c, Item d) const {
    const I3 p = ref(a, out), q = ref(b, out), r = ref(c, out), s = ref(d, out);
    __extension__ typedef __int128 W;  // products of three 2^36-bit differences
    const W ux = q[0] - p[0], uy = q[1] - p[1], uz = q[2] - p[2];
    const W vx = r[0] - p[0], vy = r[1] - p[1], vz = r[2] - p[2];
    const W wx = s[0] - p[0], wy = s[1] - p[1], wz = s[2] - p[2];
    const W det = ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx);
    if (det == 0) {
      if (!params_.graded_surface)
        throw Error("stuffing: a stencil tet is flat in reference coordinates (a bug)");
      out.flat = true;
      return;
    }
    if (det < 0) std::swap(c, d);
    out.tets.push_back({a, b, c, d});
  }

  /// The quad diagonal of lattice face (a, b, o), a and b inside, o outside: returns (x, y) for
  /// the diagonal x - c(y, o). A function of the face alone (the same for both tets at it, in
  /// either order of a and b). A BCC face (one long edge): rule A when a-b is short (the
  /// diagonal ends at the cut point of the long edge), rule B (parity, at the face's level) when
  /// a-b is long. Other faces (graded tets only): the diagonal from the smaller vertex id.
  std::pair<std::uint32_t, std::uint32_t> face_rule(std::uint32_t a, std::uint32_t b,
                                                    std::uint32_t o) const {
    const bool ab = is_long(a, b), ao = is_long(a, o), bo = is_long(b, o);
    if (!ab && ao != bo) return ao ? std::pair{b, a} : std::pair{a, b};
    if (!ab || ao || bo) return a < b ? std::pair{a, b} : std::pair{b, a};
    const I3 La = L(a), Lb = L(b), Lo = L(o);
    int axis = 0;
    for (int k = 0; k < 3; ++k)
      if (La[k] != Lb[k]) axis = k;
    const std::uint32_t u = La[axis] > Lb[axis] ? a : b, l = u == a ? b : a;
    int m = 0;
    for (int k = 0; k < 3; ++k)
      if (k != axis && Lo[k] < La[k]) ++m;
    // The parity of u's first coordinate in units of half the long edge: red (centres) odd,
    // black (corners) even on a BCC face of any level.
    const I3 Lu = L(u);
    const std::int64_t len = std::abs(La[axis] - Lb[axis]);
    const int red = ((2 * Lu[0] / len) % 2 != 0) ? 1 : 0;
    return (m + red) % 2 == 0 ? std::pair{u, l} : std::pair{l, u};
  }

  /// Cones the boundary triangles `tris` of a lattice tet's inside prism (six vertices `six`)
  /// from a Steiner vertex at their centroid.
  void steiner_cone(StencilChunk& sc, const std::array<Item, 6>& six,
                    const std::vector<std::array<Item, 3>>& tris) const {
    Steiner st{{0, 0, 0}, {0, 0, 0}};
    for (const auto& i : six) {
      const Vec<3> p = item_pos(i);
      const I3 r = ref(i, sc);
      for (int k = 0; k < 3; ++k) st.p[k] += p[k] / 6, st.ref[k] += r[k] / 6;
    }
    sc.steiner.push_back(st);
    const Item s{static_cast<std::uint32_t>(sc.steiner.size() - 1), kSteiner};
    for (const auto& t : tris) emit(sc, s, t[0], t[1], t[2]);
  }

  /// The stencil of a graded tet's prism (2 in, 2 out or 3 in, 1 out) whose face diagonals
  /// admit no split into three tets, or whose split was flat: a Steiner cone.
  void prism_steiner(StencilChunk& sc, const std::uint32_t* in, int ni,
                     const std::uint32_t* out) const {
    auto L = [&](std::uint32_t x) { return lattice_item(x); };
    auto C = [&](std::uint32_t x, std::uint32_t y) { return cut_item(x, y); };
    std::vector<std::array<Item, 3>> tris;
    // The quad on lattice face (a, b, o), split along its rule's diagonal x - c(y, o).
    auto quad = [&](std::uint32_t a, std::uint32_t b, std::uint32_t o) {
      const auto [x, y] = face_rule(a, b, o);
      tris.push_back({L(x), L(y), C(y, o)});
      tris.push_back({L(x), C(y, o), C(x, o)});
    };
    std::array<Item, 6> six;
    if (ni == 2) {
      const std::uint32_t a = in[0], b = in[1], o1 = out[0], o2 = out[1];
      six = {L(a), L(b), C(a, o1), C(a, o2), C(b, o1), C(b, o2)};
      tris.push_back({L(a), C(a, o1), C(a, o2)});
      tris.push_back({L(b), C(b, o1), C(b, o2)});
      quad(a, b, o1);
      quad(a, b, o2);
      tris.push_back({C(a, o1), C(b, o1), C(b, o2)});
      tris.push_back({C(a, o1), C(b, o2), C(a, o2)});
    } else {
      const std::uint32_t o = out[0];
      six = {L(in[0]), L(in[1]), L(in[2]), C(in[0], o), C(in[1], o), C(in[2], o)};
      tris.push_back({L(in[0]), L(in[1]), L(in[2])});
      tris.push_back({C(in[0], o), C(in[1], o), C(in[2], o)});
      quad(in[0], in[1], o);
      quad(in[1], in[2], o);
      quad(in[0], in[2], o);
    }
    steiner_cone(sc, six, tris);
    ++sc.steiner_points;
  }

  /// The stencil of lattice tet t (docs/mesh3d.md, "Stuffing"), appended to `out`.
  void stencil(std::size_t t, StencilChunk& sc) const {
    const auto& v = lat_.tets[t];
    std::uint32_t in[4], zero[4], out[4];
    int ni = 0, nz = 0, no = 0;
    for (auto x : v) {
      if (sign_[x] > 0)
        in[ni++] = x;
      else if (sign_[x] < 0)
        out[no++] = x;
      else
        zero[nz++] = x;
    }
    if (nz == 4) {
      ++sc.quadruple_zero;
      return;
    }
    if (ni == 0) return;
    if (!params_.preset.safe && is_bcc(t) && warped_volume(v) <= 0) ++sc.inverted;
    if (no == 0) {
      emit(sc, lattice_item(v[0]), lattice_item(v[1]), lattice_item(v[2]), lattice_item(v[3]));
      ++sc.kept_whole;
      return;
    }
    const std::size_t before = sc.tets.size();
    const std::size_t steiner_before = sc.steiner_points;
    const bool bcc = is_bcc(t);
    sc.flat = false;
    auto L = [&](std::uint32_t x) { return lattice_item(x); };
    auto C = [&](std::uint32_t x, std::uint32_t y) { return cut_item(x, y); };
    if (ni == 1 && no == 3) {
      emit(sc, L(in[0]), C(in[0], out[0]), C(in[0], out[1]), C(in[0], out[2]));
    } else if (ni == 1 && nz == 1 && no == 2) {
      emit(sc, L(in[0]), L(zero[0]), C(in[0], out[0]), C(in[0], out[1]));
    } else if (ni == 1 && nz == 2 && no == 1) {
      emit(sc, L(in[0]), L(zero[0]), L(zero[1]), C(in[0], out[0]));
    } else if (ni == 2 && nz == 1 && no == 1) {
      const auto [x, y] = face_rule(in[0], in[1], out[0]);
      const std::uint32_t z = zero[0], o = out[0];
      emit(sc, L(z), L(x), L(y), C(y, o));
      emit(sc, L(z), L(x), C(x, o), C(y, o));
    } else if (ni == 2 && no == 2) {
      const auto [x, y] = face_rule(in[0], in[1], out[0]);
      const std::uint32_t o1 = out[0], o2 = out[1];
      const auto check = face_rule(in[0], in[1], o2);
      if (check.first == y && check.second == x) {
        emit(sc, L(x), L(y), C(x, o2), C(y, o1));
        emit(sc, L(x), C(x, o1), C(x, o2), C(y, o1));
        emit(sc, L(y), C(x, o2), C(y, o1), C(y, o2));
      } else if (bcc) {
        throw Error("stuffing: prism face diagonals share an endpoint (a bug)");
      } else {
        // Graded: both diagonals leave x; the prism is a cone from x.
        emit(sc, L(x), L(y), C(y, o1), C(y, o2));
        emit(sc, L(x), C(x, o1), C(y, o1), C(y, o2));
        emit(sc, L(x), C(x, o1), C(y, o2), C(x, o2));
      }
    } else if (ni == 3 && no == 1) {
      const std::uint32_t o = out[0];
      int k = 0;
      if (bcc) {
        while (k < 3 && !is_long(in[k], o)) ++k;
        if (k == 3) throw Error("stuffing: a truncated tet without a long edge to outside (a bug)");
      } else {
        // The sink: the inside vertex whose cut point both other quads' diagonals reach.
        auto reaches = [&](std::uint32_t u, std::uint32_t w) {
          return face_rule(u, w, o) == std::pair{u, w};
        };
        while (k < 3 && !(reaches(in[(k + 1) % 3], in[k]) && reaches(in[(k + 2) % 3], in[k]))) ++k;
      }
      if (k == 3) {
        prism_steiner(sc, in, 3, out);
      } else {
        const std::uint32_t iL = in[k], a = in[(k + 1) % 3], b = in[(k + 2) % 3];
        const auto [x, y] = face_rule(a, b, o);
        emit(sc, L(iL), L(a), L(b), C(iL, o));
        emit(sc, L(x), L(y), C(y, o), C(iL, o));
        emit(sc, L(x), C(x, o), C(y, o), C(iL, o));
      }
    } else {
      throw Error("stuffing: unhandled sign pattern (a bug)");
    }
    if (sc.flat && ((ni == 2 && no == 2) || (ni == 3 && no == 1)) &&
        sc.steiner_points == steiner_before) {
      // A split flat in reference coordinates: the Steiner cone instead.
      sc.tets.resize(before);
      sc.flat = false;
      prism_steiner(sc, in, ni, out);
    }
    if (sc.flat)
      throw Error("stuffing: a stencil tet of a graded lattice tet near " +
                  to_string<3>(lat_.vertices[v[0]]) + " is flat (a bug)");
    sc.stencil_tets += sc.tets.size() - before;
  }

  /// The stencils in parallel chunks of lattice tets; the output vertices are numbered in order
  /// of first use, chunk after chunk in order (the serial numbering, for every thread count).
  mesh::TetMesh stencils() {
    lattice_out_.assign(lat_.vertices.size(), kNone);
    cut_out_.assign(cuts_.size(), kNone);
    steiner_out_.clear();
    parallel::ordered<StencilChunk>(
        lat_.tets.size(), 8192,
        [&](std::size_t begin, std::size_t end) {
          StencilChunk c;
          for (std::size_t t = begin; t < end; ++t) {
            stencil(t, c);
            if (source_) c.source.resize(c.tets.size(), static_cast<std::uint32_t>(t));
          }
          return c;
        },
        [&](StencilChunk&& c, std::size_t begin, std::size_t end) {
          std::vector<std::uint32_t> steiner_ids;
          for (const auto& sp : c.steiner) {
            steiner_ids.push_back(static_cast<std::uint32_t>(m_.vertices.size()));
            steiner_out_.push_back(steiner_ids.back());
            m_.vertices.push_back(sp.p);
            inner_.push_back(0);
          }
          for (const auto& q : c.tets) {
            // Braced lists evaluate left to right: the ids of a, b, c, d in that order.
            m_.cells.push_back({out_vertex(q[0], steiner_ids), out_vertex(q[1], steiner_ids),
                                out_vertex(q[2], steiner_ids), out_vertex(q[3], steiner_ids)});
            m_.cell_region.push_back(0);
          }
          if (source_) source_->insert(source_->end(), c.source.begin(), c.source.end());
          st_.kept_whole += c.kept_whole;
          st_.stencil_tets += c.stencil_tets;
          st_.quadruple_zero_discarded += c.quadruple_zero;
          st_.inverted_bcc += c.inverted;
          st_.steiner_points += c.steiner_points;
          advance(end - begin);
        });
    // A face of three inside lattice vertices off the root's boundary is shared by the tets that
    // the two lattice tets at it emit (whole or truncated, both keep it): never a boundary face.
    mesh::compute_tet_boundary(m_, &inner_);
    return std::move(m_);
  }

  double warped_volume(const std::array<std::uint32_t, 4>& v) const {
    // Lattice tets are stored positively oriented; the volume keeps that orientation.
    return mesh::volume6(pos(v[0]), pos(v[1]), pos(v[2]), pos(v[3]));
  }

  const lattice::BccLattice& lat_;
  const Field& field_;
  const StuffingParams& params_;
  StuffingStats& st_;
  std::vector<std::uint32_t>* source_;  ///< optional: per output cell, its lattice tet
  Vec<3> origin_;
  double unit_;
  I3 lo_{}, hi_{};  ///< the lattice's extent in lattice coordinates
  std::vector<std::int8_t> sign_;
  std::vector<Cut> cuts_;
  lattice::FlatMap64 cut_index_;         ///< edge_key -> cut id
  std::vector<std::uint32_t> warp_cut_;  ///< per lattice vertex: the cut it warped to, or kNone
  mesh::TetMesh m_;
  std::vector<std::uint32_t> lattice_out_, cut_out_;  ///< output vertex ids, kNone unused
  std::vector<std::uint32_t> steiner_out_;            ///< output ids of the Steiner vertices
  std::vector<char> inner_;  ///< per output vertex: an inside lattice vertex off the boundary
  std::uint64_t done_ = 0;   ///< progress units
  parallel::CallerThread caller_;
};

}  // namespace

mesh::TetMesh stuff(const lattice::BccLattice& lattice, const Vec<3>& origin, double unit,
                    const Field& field, const StuffingParams& params, StuffingStats* stats,
                    std::vector<std::uint32_t>* cell_lattice_tet,
                    std::vector<char>* graded_vertex) {
  if (!field.value) throw ParameterError("stuffing: no inside/outside function given");
  if (!(unit > 0)) throw ParameterError("stuffing: the lattice unit must be positive");
  StuffingStats local;
  StuffingStats& st = stats ? *stats : local;
  st = {};
  if (cell_lattice_tet) cell_lattice_tet->clear();
  Stuffer stuffer(lattice, origin, unit, field, params, st, cell_lattice_tet);
  mesh::TetMesh m = stuffer.run();
  if (graded_vertex) stuffer.graded_vertices(m.vertices.size(), *graded_vertex);
  return m;
}

}  // namespace treemesh::stuffing
