// Corners, feature curves and boundary groups matched on the stuffed mesh (feature_match.h).
#include "treemesh/mesh3d/feature_match.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <queue>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/core/parallel.h"
#include "treemesh/geometry/tet_boundary.h"
#include "treemesh/mesh3d/polyline.h"
#include "treemesh/surface/group_index.h"

namespace treemesh::mesh {

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
using Face = std::array<std::uint32_t, 3>;

Face sorted_face(Face f) {
  std::sort(f.begin(), f.end());
  return f;
}
struct FaceHash {
  std::size_t operator()(const Face& f) const {
    std::uint64_t h = f[0];
    h = h * 0x9E3779B97F4A7C15ull ^ f[1];
    h = h * 0x9E3779B97F4A7C15ull ^ f[2];
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
enum Role : std::uint8_t { kFree = 0, kCorner = 1, kCurve = 2 };

double dist2(const Vec<3>& a, const Vec<3>& b) {
  double d = 0;
  for (int k = 0; k < 3; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
  return d;
}

/// A feature curve's polyline (polyline.h).
struct Polyline : detail::Polyline {
  Polyline(const TriangleSurface& s, const FeatureCurve& c) : detail::Polyline(points(s, c)) {}
  explicit Polyline(std::vector<Vec<3>> q) : detail::Polyline(std::move(q)) {}
  static std::vector<Vec<3>> points(const TriangleSurface& s, const FeatureCurve& c) {
    std::vector<Vec<3>> q;
    for (auto v : c.vertices) q.push_back(s.vertices[v]);
    return q;
  }
};

class Matcher {
 public:
  Matcher(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index, const SurfaceFeatures& f,
          double h, const FeatureMatchParams& params, FeatureMatchStats& st)
      : m_(m),
        s_(s),
        index_(index),
        f_(f),
        h_(h),
        r_(params.search_radius * h),
        floor_(params.angle_floor),
        band_min_(params.band_min_target),
        band_max_(params.band_max_target),
        cos_floor_(-std::cos(params.angle_floor * 3.14159265358979323846 / 180)),
        st_(st),
        groups_(std::make_shared<GroupIndex>(s)) {
    build_incidence();
    build_boundary();
  }

  void match_corners();
  void match_curves();
  void match_patches();
  /// Drops the peeled tets and recomputes the boundary with its markers (the groups); returns
  /// old -> new vertex ids when vertices fell out of use (else empty).
  std::vector<std::uint32_t> finish();
  /// The feature band: the moved vertices and their neighbours in live tets (before finish()).
  std::vector<char> band() const;
  /// The constraints of the optimisation (after finish(), whose renumbering is `to`).
  void constraints(FeatureConstraints& c, const std::vector<std::uint32_t>& to,
                   const std::vector<char>& band) const;
  /// The moved vertices, ascending.
  std::vector<std::uint32_t> moved() const {
    std::vector<std::uint32_t> v;
    for (std::uint32_t i = 0; i < moved_.size(); ++i)
      if (moved_[i]) v.push_back(i);
    return v;
  }

 private:
  // ---- set-up
  void build_incidence();
  void build_boundary();
  std::int64_t cell(double x) const { return static_cast<std::int64_t>(std::floor(x / h_)); }
  static std::uint64_t key(std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::uint64_t>(i) * 73856093u ^ static_cast<std::uint64_t>(j) * 19349663u ^
           static_cast<std::uint64_t>(k) * 83492791u;
  }
  /// Boundary vertices whose start position lies in the box [lo - r, hi + r] (then filtered by
  /// the caller on current positions; moves so far are added to r).
  template <class F>
  void for_near(const Vec<3>& lo, const Vec<3>& hi, double r, F&& f) const;

  // ---- moves
  bool valid_at(std::uint32_t v, const Vec<3>& p,
                std::vector<std::uint32_t>* failing = nullptr) const;
  bool peelable(std::uint32_t t) const;
  void peel(std::uint32_t t);
  template <class F>
  void for_boundary_neighbours(std::uint32_t u, F&& f) const;
  /// The vertices off the boundary that share a (live) tet with v, ascending.
  std::vector<std::uint32_t> interior_neighbours(std::uint32_t v) const;
  void relax_neighbours(std::uint32_t v);
  void drag_neighbours(std::uint32_t v, const Vec<3>& p, double share);
  bool move(std::uint32_t v, const Vec<3>& p);
  /// Moves v to p (already checked), keeping the stats.
  void set(std::uint32_t v, const Vec<3>& p) {
    if (dist2(m_.vertices[v], p) > 1e-18 * h_ * h_) moved_[v] = 1;  // more than round-off
    m_.vertices[v] = p;
    st_.max_move = std::max(st_.max_move, std::sqrt(dist2(start_[v], p)));
  }
  void problem(std::string what, const Vec<3>& where) {
    ++st_.problem_count;
    if (st_.problems.size() < 100) st_.problems.push_back({std::move(what), where});
  }

  // ---- curves
  /// Candidates of a curve: distance to it and nearest point on it.
  struct Near {
    double d;
    Vec<3> q;
  };
  using Candidates = std::unordered_map<std::uint32_t, Near>;
  std::vector<std::uint32_t> shortest_path(std::uint32_t from, std::uint32_t to,
                                           const Candidates& d,
                                           const std::unordered_set<std::uint32_t>& blocked,
                                           std::uint64_t blocked_edge, bool movable_only) const;
  /// shortest_path through movable vertices, else (no such path) through any.
  std::vector<std::uint32_t> best_path(std::uint32_t from, std::uint32_t to, const Candidates& d,
                                       const std::unordered_set<std::uint32_t>& blocked,
                                       std::uint64_t blocked_edge) const {
    auto p = shortest_path(from, to, d, blocked, blocked_edge, true);
    return p.empty() ? shortest_path(from, to, d, blocked, blocked_edge, false) : p;
  }
  bool match_curve(std::size_t index, const FeatureCurve& c);
  /// Pushes the free boundary neighbours of v that lie within h/3 of the curve (on it, even:
  /// a stuffing cut point can land there) away from it to h/2, towards their other boundary
  /// neighbours, onto the input surface, where that is valid: left there, they would make v's
  /// triangle with them and a curve vertex flat once v is on the curve.
  void make_room(std::uint32_t v, const Polyline& line);
  /// Drops path[i] while path[i - 1] and path[i + 1] share a boundary edge: otherwise their
  /// boundary triangle would have all three corners on the curve (flat).
  /// Whether a and b are joined by a boundary edge.
  bool boundary_adjacent(std::uint32_t a, std::uint32_t b) const;
  void shortcut(std::vector<std::uint32_t>& path) const;
  /// Curve parameters of the path's vertices: nearest points, made increasing along the path
  /// (one not beyond its predecessor goes evenly between its neighbours), from t0 to t1.
  std::vector<double> path_parameters(const std::vector<std::uint32_t>& path, const Polyline& line,
                                      double t0, double t1) const;
  /// Moves the inner path vertices onto the curve; a run of refused ones is replaced by a
  /// detour (another boundary path between its placed ends, through movable vertices) when one
  /// exists. Returns whether every vertex of the final path is on the curve.
  bool place_on_curve(std::vector<std::uint32_t>& path, const Polyline& line, std::size_t index,
                      const Candidates& d);
  /// Tries the moves of path[1 .. n - 2] to parameters t, in order, then the refused ones again
  /// (up to twice, after make_room). Returns the indices still refused.
  /// The windows (window_) of the curve vertices of a placed path.
  void set_windows(const std::vector<std::uint32_t>& path, const Polyline& line, std::size_t index);
  std::vector<std::size_t> move_onto_curve(const std::vector<std::uint32_t>& path,
                                           const std::vector<double>& t, const Polyline& line,
                                           std::size_t index);

  TetMesh& m_;
  const TriangleSurface& s_;
  const SurfaceIndex& index_;
  const SurfaceFeatures& f_;
  double h_, r_, floor_, band_min_, band_max_;
  double cos_floor_;  // -cos(floor_): the face normals' cosine at a dihedral angle of floor_
  FeatureMatchStats& st_;
  std::shared_ptr<const GroupIndex> groups_;  // shared with FeatureConstraints
  std::vector<Vec<3>> start_;                   // positions before matching
  std::vector<std::uint32_t> inc_begin_, inc_;  // vertex -> tets
  std::vector<std::uint32_t> nb_begin_, nb_;    // vertex -> boundary neighbours
  std::vector<char> on_boundary_;
  std::vector<std::uint8_t> role_;
  std::vector<char> moved_;
  std::vector<int> curve_of_;  // curve vertices: their curve
  std::vector<char> curve_ok_;  // per curve: matched
  // Curve vertices: the piece of their curve they may slide along in the optimisation, from
  // 40% of the way back to their predecessor on the path to 40% of the way to their successor
  // (so neighbours never cross).
  std::unordered_map<std::uint32_t, std::vector<Vec<3>>> window_;
  std::unordered_map<std::uint32_t, double> placed_at_;  // curve vertices: their curve parameter
  std::vector<int> group_of_;  // face vertices: their group
  std::vector<char> has_group_, straddles_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;
  std::unordered_map<std::uint32_t, std::uint32_t> corner_vertex_;  // surface vertex -> mesh vertex
  std::unordered_set<std::uint64_t> curve_edges_;                   // matched mesh edges
  // Peeling: tets removed, the current boundary faces (sorted triples) and edge counts, edges
  // the peels added to the boundary graph, and the group of faces exposed in the patch phase.
  std::vector<char> removed_;
  std::unordered_set<Face, FaceHash> bfaces_;  // the current boundary faces, sorted triples
  std::unordered_map<std::uint64_t, int> bedges_;
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> extra_nb_;
  std::unordered_map<Face, int, FaceHash> face_group_;
  int exposing_group_ = -1;  // patch phase: the group a peel's new faces get (-1: curves)
};

void Matcher::build_incidence() {
  const std::size_t nv = m_.vertices.size();
  inc_begin_.assign(nv + 1, 0);
  for (const auto& c : m_.cells)
    for (auto v : c) ++inc_begin_[v + 1];
  for (std::size_t v = 0; v < nv; ++v) inc_begin_[v + 1] += inc_begin_[v];
  inc_.resize(inc_begin_.back());
  std::vector<std::uint32_t> fill(inc_begin_.begin(), inc_begin_.end() - 1);
  for (std::uint32_t t = 0; t < m_.cells.size(); ++t)
    for (auto v : m_.cells[t]) inc_[fill[v]++] = t;
  start_ = m_.vertices;
  role_.assign(nv, kFree);
  moved_.assign(nv, 0);
  curve_of_.assign(nv, -1);
  group_of_.assign(nv, 0);
  has_group_.assign(nv, 0);
  straddles_.assign(nv, 0);
}

void Matcher::build_boundary() {
  const std::size_t nv = m_.vertices.size();
  removed_.assign(m_.cells.size(), 0);
  bfaces_.reserve(m_.boundary.size());
  face_group_.reserve(m_.boundary.size());
  bedges_.reserve(2 * m_.boundary.size());
  for (const auto& b : m_.boundary) {
    bfaces_.insert(sorted_face(b));
    for (int k = 0; k < 3; ++k) ++bedges_[edge_key(b[k], b[(k + 1) % 3])];
  }
  on_boundary_.assign(nv, 0);
  std::vector<std::uint64_t> edges;
  for (const auto& b : m_.boundary)
    for (int k = 0; k < 3; ++k) {
      on_boundary_[b[k]] = 1;
      edges.push_back(edge_key(b[k], b[(k + 1) % 3]));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  nb_begin_.assign(nv + 1, 0);
  for (auto e : edges) ++nb_begin_[(e >> 32) + 1], ++nb_begin_[(e & 0xffffffffu) + 1];
  for (std::size_t v = 0; v < nv; ++v) nb_begin_[v + 1] += nb_begin_[v];
  nb_.resize(nb_begin_.back());
  std::vector<std::uint32_t> fill(nb_begin_.begin(), nb_begin_.end() - 1);
  for (auto e : edges) {
    const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e);
    nb_[fill[a]++] = b;
    nb_[fill[b]++] = a;
  }
  for (std::uint32_t v = 0; v < nv; ++v)
    if (on_boundary_[v]) {
      const auto& p = m_.vertices[v];
      grid_[key(cell(p[0]), cell(p[1]), cell(p[2]))].push_back(v);
    }
}

template <class F>
void Matcher::for_near(const Vec<3>& lo, const Vec<3>& hi, double r, F&& f) const {
  r += st_.max_move;
  std::int64_t a[3], b[3];
  for (int k = 0; k < 3; ++k) a[k] = cell(lo[k] - r), b[k] = cell(hi[k] + r);
  for (std::int64_t i = a[0]; i <= b[0]; ++i)
    for (std::int64_t j = a[1]; j <= b[1]; ++j)
      for (std::int64_t k = a[2]; k <= b[2]; ++k) {
        const auto it = grid_.find(key(i, j, k));
        if (it == grid_.end()) continue;
        for (auto v : it->second) {
          const auto& p = start_[v];
          if (std::floor(p[0] / h_) == i && std::floor(p[1] / h_) == j &&
              std::floor(p[2] / h_) == k)
            f(v);  // (hash collisions list other cells too)
        }
      }
}

/// The smallest dihedral angle of tet (a, b, c, d), degrees; -1 when not positively oriented.
double min_dihedral(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& d) {
  if (!(volume6(a, b, c, d) > 0)) return -1;
  return dihedral_extremes(a, b, c, d).first;
}

/// Is tet x positively oriented with every dihedral angle above the floor whose cosine of the
/// face normals' angle is cos_limit (-cos(floor))? Only when it clearly is: every normal cosine
/// at least 1e-9 above the limit (min_dihedral's answer is then >= the floor too); false does
/// not mean below.
bool clearly_above(const Vec<3> (&x)[4], double cos_limit) {
  if (!(volume6(x[0], x[1], x[2], x[3]) > 0)) return false;
  const auto sub = [](const Vec<3>& a, const Vec<3>& b) {
    return Vec<3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  };
  const auto cross = [](const Vec<3>& a, const Vec<3>& b) {
    return Vec<3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  const auto dot = [](const Vec<3>& a, const Vec<3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  const Vec<3> n[4] = {
      cross(sub(x[2], x[1]), sub(x[3], x[1])), cross(sub(x[3], x[0]), sub(x[2], x[0])),
      cross(sub(x[1], x[0]), sub(x[3], x[0])), cross(sub(x[2], x[0]), sub(x[1], x[0]))};
  double len[4];
  for (int i = 0; i < 4; ++i) {
    len[i] = std::sqrt(dot(n[i], n[i]));
    if (!(len[i] > 0)) return false;
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (!(dot(n[i], n[j]) / (len[i] * len[j]) >= cos_limit + 1e-9)) return false;
  return true;
}

bool Matcher::valid_at(std::uint32_t v, const Vec<3>& p,
                       std::vector<std::uint32_t>* failing) const {
  // Every tet around v stays positively oriented, and none drops below the floor unless it was
  // below already (then it may not get worse). Peeled tets do not count.
  const double kFloor = floor_;
  bool ok = true;
  for (std::uint32_t k = inc_begin_[v]; k < inc_begin_[v + 1]; ++k) {
    if (removed_[inc_[k]]) continue;
    const auto& c = m_.cells[inc_[k]];
    Vec<3> x[4];
    for (int i = 0; i < 4; ++i) x[i] = c[i] == v ? p : m_.vertices[c[i]];
    if (clearly_above(x, cos_floor_)) continue;  // positive, every angle well above the floor
    const double after = min_dihedral(x[0], x[1], x[2], x[3]);
    if (after >= kFloor) continue;
    const auto& y = m_.vertices;
    const double before = min_dihedral(y[c[0]], y[c[1]], y[c[2]], y[c[3]]);
    if (!(after > 0 && after >= before)) {
      ok = false;
      if (!failing) return false;
      failing->push_back(inc_[k]);
    }
  }
  return ok;
}

bool Matcher::peelable(std::uint32_t t) const {
  // A tet with all four vertices on the boundary and exactly two boundary faces, whose two
  // other faces share an edge that is not on the boundary: removing it keeps the boundary a
  // closed manifold (its two inner faces take the place of the two boundary ones).
  if (removed_[t]) return false;
  const auto& c = m_.cells[t];
  for (auto v : c)
    if (!on_boundary_[v]) return false;
  int nb = 0, inner[2] = {-1, -1};
  for (int k = 0; k < 4; ++k) {
    if (bfaces_.count(sorted_face(tet_face(c, k)))) {
      ++nb;
    } else if (inner[0] < 0) {
      inner[0] = k;
    } else {
      inner[1] = k;
    }
  }
  if (nb != 2) return false;
  // The inner faces are opposite vertices inner[0] and inner[1]: they share the other edge.
  std::uint32_t e[2];
  int n = 0;
  for (int k = 0; k < 4; ++k)
    if (k != inner[0] && k != inner[1]) e[n++] = c[k];
  const auto it = bedges_.find(edge_key(e[0], e[1]));
  return it == bedges_.end() || it->second == 0;
}

void Matcher::peel(std::uint32_t t) {
  removed_[t] = 1;
  ++st_.peeled_tets;
  const auto& c = m_.cells[t];
  for (int k = 0; k < 4; ++k) {
    const Face f = sorted_face(tet_face(c, k));
    const bool was = bfaces_.erase(f) > 0;
    if (!was) {
      bfaces_.insert(f);
      if (exposing_group_ >= 0) face_group_[f] = exposing_group_;
    }
    for (int i = 0; i < 3; ++i) {
      const std::uint64_t e = edge_key(f[i], f[(i + 1) % 3]);
      int& count = bedges_[e];
      if (was) {
        --count;
      } else if (count++ == 0) {
        extra_nb_[f[i]].push_back(f[(i + 1) % 3]);
        extra_nb_[f[(i + 1) % 3]].push_back(f[i]);
      }
    }
  }
}

template <class F>
void Matcher::for_boundary_neighbours(std::uint32_t u, F&& f) const {
  const auto live = [&](std::uint32_t w) {
    const auto it = bedges_.find(edge_key(u, w));
    return it != bedges_.end() && it->second > 0;
  };
  for (std::uint32_t k = nb_begin_[u]; k < nb_begin_[u + 1]; ++k)
    if (live(nb_[k])) f(nb_[k]);
  const auto it = extra_nb_.find(u);
  if (it != extra_nb_.end())
    for (auto w : it->second)
      if (live(w)) f(w);
}

std::vector<std::uint32_t> Matcher::interior_neighbours(std::uint32_t v) const {
  std::vector<std::uint32_t> around;
  for (std::uint32_t k = inc_begin_[v]; k < inc_begin_[v + 1]; ++k)
    if (!removed_[inc_[k]])
      for (auto u : m_.cells[inc_[k]])
        if (u != v && !on_boundary_[u]) around.push_back(u);
  std::sort(around.begin(), around.end());
  around.erase(std::unique(around.begin(), around.end()), around.end());
  return around;
}

void Matcher::drag_neighbours(std::uint32_t v, const Vec<3>& p, double share) {
  // Interior neighbours of v move by `share` of v's intended displacement, when that is valid.
  for (auto u : interior_neighbours(v)) {
    Vec<3> q = m_.vertices[u];
    for (int a = 0; a < 3; ++a) q[a] += share * (p[a] - m_.vertices[v][a]);
    if (valid_at(u, q)) set(u, q);
  }
}

void Matcher::relax_neighbours(std::uint32_t v) {
  // Interior neighbours of v move to the centroid of their own neighbours when that is valid.
  for (auto u : interior_neighbours(v)) {
    Vec<3> g{0, 0, 0};
    int n = 0;
    for (std::uint32_t k = inc_begin_[u]; k < inc_begin_[u + 1]; ++k)
      if (!removed_[inc_[k]])
        for (auto w : m_.cells[inc_[k]])
          if (w != u) {
            for (int a = 0; a < 3; ++a) g[a] += m_.vertices[w][a];
            ++n;
          }
    for (auto& x : g) x /= n;
    if (valid_at(u, g)) set(u, g);
  }
}

bool Matcher::move(std::uint32_t v, const Vec<3>& p) {
  if (dist2(start_[v], p) > r_ * r_) {  // never farther than the search radius
    ++st_.refused_moves;
    return false;
  }
  std::vector<std::uint32_t> bad;
  const bool valid = valid_at(v, p, &bad);
  if (!valid && std::all_of(bad.begin(), bad.end(), [&](std::uint32_t t) { return peelable(t); })) {
    // Tets that the move flattens against the boundary: peel them (peelable is checked again
    // for each, as every peel changes the boundary).
    for (auto t : bad)
      if (peelable(t)) peel(t);
  }
  for (int round = 0; !valid && !valid_at(v, p); ++round) {  // (valid_at has no side effects)
    if (round == 4) {
      ++st_.refused_moves;
      return false;
    }
    if (round % 2 == 0)
      relax_neighbours(v);
    else
      drag_neighbours(v, p, 0.5);
  }
  set(v, p);
  return true;
}

void Matcher::match_corners() {
  st_.corners = f_.corners.size();
  for (auto c : f_.corners) {
    const Vec<3>& p = s_.vertices[c];
    std::vector<std::pair<double, std::uint32_t>> cand;
    for_near(p, p, r_, [&](std::uint32_t v) {
      const double d = dist2(m_.vertices[v], p);
      if (role_[v] == kFree && d <= r_ * r_) cand.emplace_back(d, v);
    });
    std::sort(cand.begin(), cand.end());
    bool done = false;
    for (std::size_t i = 0; i < cand.size() && i < 8 && !done; ++i)
      if (move(cand[i].second, p)) {
        role_[cand[i].second] = kCorner;
        corner_vertex_[c] = cand[i].second;
        ++st_.corners_matched;
        done = true;
      }
    if (!done)
      problem(cand.empty()
                  ? "corner: no free boundary vertex within the search radius"
                  : "corner: no nearby boundary vertex can move there without inverting a tet",
              p);
  }
}

std::vector<std::uint32_t> Matcher::shortest_path(std::uint32_t from, std::uint32_t to,
                                                  const Candidates& d,
                                                  const std::unordered_set<std::uint32_t>& blocked,
                                                  std::uint64_t blocked_edge,
                                                  bool movable_only) const {
  // Inner path vertices must be able to move onto their nearest curve point as things stand.
  std::unordered_map<std::uint32_t, char> movable;
  const auto can = [&](std::uint32_t w) {
    auto [it, fresh] = movable.try_emplace(w, 0);
    if (fresh)
      it->second =
          !movable_only || (dist2(start_[w], d.at(w).q) <= r_ * r_ && valid_at(w, d.at(w).q));
    return it->second != 0;
  };
  std::unordered_map<std::uint32_t, double> cost;
  std::unordered_map<std::uint32_t, std::uint32_t> prev;
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  cost[from] = 0;
  q.push({0, from});
  const double scale = h_ / 4;
  while (!q.empty()) {
    const Item top = q.top();
    q.pop();
    const double c = top.first;
    const std::uint32_t u = top.second;
    if (c > cost[u]) continue;
    if (u == to) break;
    for_boundary_neighbours(u, [&](std::uint32_t w) {
      const auto dw = d.find(w);
      if (dw == d.end() || (w != to && blocked.count(w)) || edge_key(u, w) == blocked_edge) return;
      if (w != to && (role_[w] != kFree || !can(w))) return;
      const double mean = 0.5 * (d.at(u).d + dw->second.d) / scale;
      const double nc = c + std::sqrt(dist2(m_.vertices[u], m_.vertices[w])) * (1 + mean * mean);
      const auto it = cost.find(w);
      if (it == cost.end() || nc < it->second) {
        cost[w] = nc;
        prev[w] = u;
        q.push({nc, w});
      }
    });
  }
  if (!cost.count(to)) return {};
  std::vector<std::uint32_t> path{to};
  while (path.back() != from) path.push_back(prev.at(path.back()));
  std::reverse(path.begin(), path.end());
  return path;
}

void Matcher::make_room(std::uint32_t v, const Polyline& line) {
  const auto nearest = [&](const Vec<3>& x) {
    Vec<3> q = line.p.front();
    double best = 1e300;
    for (std::size_t k = 1; k < line.p.size(); ++k) {
      const Vec<3> c = closest_on_segment(x, line.p[k - 1], line.p[k]);
      const double d = dist2(c, x);
      if (d < best) best = d, q = c;
    }
    return q;
  };
  for_boundary_neighbours(v, [&](std::uint32_t w) {
    if (role_[w] != kFree) return;
    const Vec<3> x = m_.vertices[w];
    const Vec<3> q = nearest(x);
    if (dist2(q, x) >= h_ * h_ / 9) return;
    // Away from the curve: towards the mean of w's boundary neighbours that are off it.
    Vec<3> g{0, 0, 0};
    int n = 0;
    for_boundary_neighbours(w, [&](std::uint32_t u) {
      if (u == v || role_[u] != kFree ||
          dist2(nearest(m_.vertices[u]), m_.vertices[u]) < h_ * h_ / 9)
        return;
      for (int a = 0; a < 3; ++a) g[a] += m_.vertices[u][a];
      ++n;
    });
    if (n == 0) return;
    Vec<3> dir;
    for (int a = 0; a < 3; ++a) dir[a] = g[a] / n - q[a];
    const double l = std::sqrt(dist2(dir, {0, 0, 0}));
    if (!(l > 0)) return;
    Vec<3> y;
    for (int a = 0; a < 3; ++a) y[a] = q[a] + dir[a] * (0.5 * h_ / l);
    const auto& tri = s_.triangles[index_.nearest_triangle(y)];
    y = closest_on_triangle(y, s_.vertices[tri[0]], s_.vertices[tri[1]], s_.vertices[tri[2]]);
    if (dist2(start_[w], y) <= r_ * r_ && valid_at(w, y)) set(w, y);
  });
}

bool Matcher::boundary_adjacent(std::uint32_t a, std::uint32_t b) const {
  bool yes = false;
  for_boundary_neighbours(a, [&](std::uint32_t w) { yes = yes || w == b; });
  return yes;
}

void Matcher::shortcut(std::vector<std::uint32_t>& path) const {
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 1; i + 1 < path.size(); ++i)
      if (path.size() > 3 && boundary_adjacent(path[i - 1], path[i + 1])) {
        path.erase(path.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
  }
}

std::vector<double> Matcher::path_parameters(const std::vector<std::uint32_t>& path,
                                             const Polyline& line, double t0, double t1) const {
  // Nearest curve parameter of every inner vertex; where one is not beyond its predecessor, it
  // goes halfway between that and the next one that is (the path's order is kept).
  const std::size_t n = path.size();
  std::vector<double> t(n, t0);
  t[n - 1] = t1;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec<3>& x = m_.vertices[path[i]];
    double best = 1e300;
    for (std::size_t k = 1; k < line.p.size(); ++k) {
      double u = 0;
      const Vec<3> q = closest_on_segment(x, line.p[k - 1], line.p[k], &u);
      const double dd = dist2(q, x);
      if (dd < best) best = dd, t[i] = line.arc[k - 1] + u * (line.arc[k] - line.arc[k - 1]);
    }
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (t[i] > t[i - 1] && t[i] < t[n - 1]) continue;
    std::size_t j = i + 1;
    while (j + 1 < n && !(t[j] > t[i - 1] && t[j] < t[n - 1])) ++j;
    for (std::size_t k = i; k < j; ++k)
      t[k] = t[i - 1] +
             (t[j] - t[i - 1]) * static_cast<double>(k - i + 1) / static_cast<double>(j - i + 1);
    i = j - 1;
  }
  return t;
}

std::vector<std::size_t> Matcher::move_onto_curve(const std::vector<std::uint32_t>& path,
                                                  const std::vector<double>& t,
                                                  const Polyline& line, std::size_t index) {
  // Moves in path order; the refused ones are retried (up to twice) once the others are placed,
  // as those moves change what is valid around them.
  std::vector<std::size_t> pending;
  for (std::size_t i = 1; i + 1 < path.size(); ++i) pending.push_back(i);
  for (int round = 0; round < 3 && !pending.empty(); ++round) {
    std::vector<std::size_t> refused;
    for (std::size_t i : pending) {
      if (round > 0) make_room(path[i], line);
      // The last round also tries other points of the curve between the neighbours' planned
      // parameters (the nearest one can be blocked where another vertex is in the way): the
      // chain's order is kept, since each stays strictly between its neighbours' parameters.
      double ti = t[i];
      bool ok = move(path[i], line.at(ti));
      for (double frac : {0.5, 0.3, 0.7, 0.15, 0.85}) {
        if (ok || round < 2) break;
        ti = t[i - 1] + frac * (t[i + 1] - t[i - 1]);
        ok = ti > t[i - 1] && ti < t[i + 1] && move(path[i], line.at(ti));
      }
      if (ok) {
        placed_at_[path[i]] = ti;
        role_[path[i]] = kCurve;
        curve_of_[path[i]] = static_cast<int>(index);
        ++st_.curve_vertices;
      } else {
        refused.push_back(i);
      }
    }
    pending = std::move(refused);
  }
  return pending;
}

void Matcher::set_windows(const std::vector<std::uint32_t>& path, const Polyline& line,
                          std::size_t index) {
  // The parameters the vertices were placed at (the path's ends: 0 and the length).
  const std::size_t n = path.size();
  const auto param = [&](std::size_t i, double& t) {
    if (i == 0 || i + 1 == n) {
      t = i == 0 ? 0 : line.length();
      return true;
    }
    const auto it = placed_at_.find(path[i]);
    if (it == placed_at_.end() || role_[path[i]] != kCurve ||
        curve_of_[path[i]] != static_cast<int>(index))
      return false;
    t = it->second;
    return true;
  };
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const std::uint32_t v = path[i];
    double tp = 0, t = 0, tn = 0;
    if (!param(i - 1, tp) || !param(i, t) || !param(i + 1, tn)) continue;
    const double lo = t - 0.4 * (t - tp), hi = t + 0.4 * (tn - t);
    if (!(lo < t && t < hi)) continue;
    window_[v] = line.piece(lo, hi);
  }
}

bool Matcher::place_on_curve(std::vector<std::uint32_t>& path, const Polyline& line,
                             std::size_t index, const Candidates& d) {
  const std::vector<double> t = path_parameters(path, line, 0, line.length());
  const std::vector<std::size_t> refused = move_onto_curve(path, t, line, index);
  // Each run of refused vertices path[i .. j - 1] (its ends path[i - 1], path[j] placed): a
  // detour between the ends through free vertices that can move now, avoiding the path; it
  // replaces the run when all its vertices reach the curve (none does otherwise: the detour's
  // moves are undone where one is refused, so no stray vertex is left on the curve).
  std::vector<std::uint32_t> out{path.front()};
  std::vector<Vec<3>> unplaced;
  std::size_t r = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (r == refused.size() || refused[r] != i) {
      out.push_back(path[i]);
      continue;
    }
    std::size_t j = i;
    while (r < refused.size() && refused[r] == j) ++r, ++j;
    const std::unordered_set<std::uint32_t> blocked(path.begin(), path.end());
    auto detour = shortest_path(path[i - 1], path[j], d, blocked, kNone, true);
    bool ok = detour.size() >= 2;
    if (ok && detour.size() > 2) {
      const std::vector<double> td = path_parameters(detour, line, t[i - 1], t[j]);
      std::vector<std::pair<std::uint32_t, Vec<3>>> undo;
      for (std::size_t k = 1; ok && k + 1 < detour.size(); ++k) {
        const std::uint32_t w = detour[k];
        const Vec<3> before = m_.vertices[w];
        if (move(w, line.at(td[k]))) {
          placed_at_[w] = td[k];
          undo.emplace_back(w, before);
          role_[w] = kCurve;
          curve_of_[w] = static_cast<int>(index);
          ++st_.curve_vertices;
        } else {
          ok = false;
        }
      }
      if (!ok)
        for (auto it = undo.rbegin(); it != undo.rend(); ++it) {
          // Back where it was where that is valid (neighbours that relaxed or dragged stay, as
          // after any refused move); else it stays, a free vertex on the curve, on the surface.
          if (valid_at(it->first, it->second)) m_.vertices[it->first] = it->second;
          role_[it->first] = kFree;
          curve_of_[it->first] = -1;
          --st_.curve_vertices;
        }
    }
    if (ok) {
      ++st_.curve_detours;
      out.insert(out.end(), detour.begin() + 1, detour.end());
    } else {
      for (std::size_t k = i; k < j; ++k) unplaced.push_back(line.at(t[k]));
      out.insert(out.end(), path.begin() + static_cast<std::ptrdiff_t>(i),
                 path.begin() + static_cast<std::ptrdiff_t>(j + 1));
    }
    i = j;
  }
  path = std::move(out);
  set_windows(path, line, index);
  for (const auto& q : unplaced)
    problem(
        "curve " + std::to_string(index) + ": a vertex cannot move onto it without inverting a tet",
        q);
  // A loop's anchor is never an inner vertex, so shortcut() cannot cut it as an ear: where its
  // two path neighbours are adjacent, the triangle of the three is flat (pipe: 171 degrees at
  // the rims' first input vertex, under it tets of [7.77, 171.03]). The chain then runs along
  // their edge, and the anchor is a free vertex again (on the curve still; curve_chords.h
  // snaps it back where the chord leaves the curve, removing the tet under the triangle).
  const std::size_t n = path.size();
  if (n > 4 && path.front() == path.back() && role_[path[0]] == kCurve &&
      boundary_adjacent(path[1], path[n - 2])) {
    const std::uint32_t anchor = path[0];
    role_[anchor] = kFree;
    curve_of_[anchor] = -1;
    placed_at_.erase(anchor);
    --st_.curve_vertices;
    path.front() = path[n - 2];
    path.pop_back();
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    curve_edges_.insert(edge_key(path[i], path[i + 1]));
  return unplaced.empty();
}

bool Matcher::match_curve(std::size_t index, const FeatureCurve& c) {
  const Polyline line(s_, c);
  // Candidate vertices within r of the curve, with their distance to it.
  Candidates d;
  for (std::size_t k = 1; k < line.p.size(); ++k) {
    Vec<3> lo, hi;
    for (int a = 0; a < 3; ++a)
      lo[a] = std::min(line.p[k - 1][a], line.p[k][a]),
      hi[a] = std::max(line.p[k - 1][a], line.p[k][a]);
    for_near(lo, hi, r_, [&](std::uint32_t v) {
      const Vec<3> q = closest_on_segment(m_.vertices[v], line.p[k - 1], line.p[k]);
      const double dd = std::sqrt(dist2(q, m_.vertices[v]));
      if (dd > r_) return;
      auto [it, fresh] = d.try_emplace(v, Near{dd, q});
      if (!fresh && dd < it->second.d) it->second = Near{dd, q};
    });
  }
  const std::unordered_set<std::uint32_t> none;
  std::vector<std::uint32_t> path;
  if (!c.closed) {
    const auto a = corner_vertex_.find(c.vertices.front()),
               b = corner_vertex_.find(c.vertices.back());
    if (a == corner_vertex_.end() || b == corner_vertex_.end()) {
      problem("curve " + std::to_string(index) + ": an end corner is not matched", line.p.front());
      return false;
    }
    d[a->second] = Near{0, line.p.front()};
    d[b->second] = Near{0, line.p.back()};
    path = best_path(a->second, b->second, d, none, kNone);
  } else {
    // A loop: anchor at its first point, through the vertex nearest to its midpoint.
    std::uint32_t start = kNone, mid = kNone;
    double bs = 1e300, bm = 1e300;
    const Vec<3> q0 = line.p.front(), qm = line.at(line.length() / 2);
    for (const auto& [v, near] : d) {
      if (role_[v] != kFree) continue;
      const double ds = dist2(m_.vertices[v], q0), dm = dist2(m_.vertices[v], qm);
      if (ds < bs || (ds == bs && v < start)) bs = ds, start = v;
      if (dm < bm || (dm == bm && v < mid)) bm = dm, mid = v;
    }
    if (start == kNone || mid == kNone || start == mid || !move(start, q0)) {
      problem("curve " + std::to_string(index) + ": no boundary vertex to anchor the loop", q0);
      return false;
    }
    role_[start] = kCurve;
    curve_of_[start] = static_cast<int>(index);
    ++st_.curve_vertices;
    d[start] = Near{0, q0};
    const auto first = best_path(start, mid, d, none, kNone);
    if (!first.empty()) {
      std::unordered_set<std::uint32_t> used(first.begin() + 1, first.end() - 1);
      const auto second =
          best_path(mid, start, d, used, first.size() == 2 ? edge_key(start, mid) : kNone);
      if (!second.empty()) {
        path = first;
        path.insert(path.end(), second.begin() + 1, second.end());
      }
    }
  }
  if (path.size() < 2) {
    problem("curve " + std::to_string(index) + ": no path of boundary edges near it",
            line.p.front());
    return false;
  }
  shortcut(path);
  // Loops: the path runs one way round; the curve's parameter must run the same way.
  Polyline oriented = line;
  if (c.closed && path.size() > 3) {
    const Vec<3>& x = m_.vertices[path[1]];
    double best = 1e300, tb = 0;
    for (std::size_t k = 1; k < line.p.size(); ++k) {
      double u = 0;
      const double dd = dist2(closest_on_segment(x, line.p[k - 1], line.p[k], &u), x);
      if (dd < best) best = dd, tb = line.arc[k - 1] + u * (line.arc[k] - line.arc[k - 1]);
    }
    if (tb > line.length() / 2) {
      std::vector<Vec<3>> reversed(line.p.rbegin(), line.p.rend());
      oriented = Polyline(std::move(reversed));
    }
  }
  return place_on_curve(path, oriented, index, d);
}

void Matcher::match_curves() {
  st_.curves = f_.curves.size();
  curve_ok_.assign(f_.curves.size(), 0);
  for (std::size_t i = 0; i < f_.curves.size(); ++i) {
    curve_ok_[i] = match_curve(i, f_.curves[i]);
    st_.curves_matched += curve_ok_[i];
  }
}

void Matcher::match_patches() {
  if (st_.peeled_tets > 0) {  // the boundary as the curve phase's peels left it
    m_.boundary.assign(bfaces_.begin(), bfaces_.end());
    std::sort(m_.boundary.begin(), m_.boundary.end());  // the faces in ascending order
    m_.boundary_marker.assign(m_.boundary.size(), 0);
  }
  // Boundary triangles across each boundary edge; flood fill across unmatched edges.
  const std::size_t nb = m_.boundary.size();
  std::vector<std::pair<std::uint64_t, std::uint32_t>> sides;
  sides.reserve(3 * nb);
  for (std::uint32_t t = 0; t < nb; ++t)
    for (int k = 0; k < 3; ++k)
      sides.emplace_back(edge_key(m_.boundary[t][k], m_.boundary[t][(k + 1) % 3]), t);
  std::sort(sides.begin(), sides.end());
  std::vector<std::uint32_t> patch(nb, kNone);
  std::vector<int> group;  // per patch
  std::vector<std::uint32_t> stack;
  // A surface with one group (or untagged): every vote goes to it, no nearest query needed.
  const bool one_tag = single_group(s_);
  for (std::uint32_t seed = 0; seed < nb; ++seed) {
    if (patch[seed] != kNone) continue;
    const auto id = static_cast<std::uint32_t>(group.size());
    std::map<int, std::size_t> votes;
    patch[seed] = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::uint32_t t = stack.back();
      stack.pop_back();
      if (one_tag) {
        ++votes[tag_of(s_, 0)];
      } else {
        Vec<3> g{0, 0, 0};
        for (auto v : m_.boundary[t])
          for (int a = 0; a < 3; ++a) g[a] += m_.vertices[v][a] / 3;
        ++votes[tag_of(s_, index_.nearest_triangle(g))];
      }
      for (int k = 0; k < 3; ++k) {
        const std::uint64_t e = edge_key(m_.boundary[t][k], m_.boundary[t][(k + 1) % 3]);
        if (curve_edges_.count(e)) continue;
        for (auto it = std::lower_bound(sides.begin(), sides.end(), std::make_pair(e, 0u));
             it != sides.end() && it->first == e; ++it)
          if (patch[it->second] == kNone) patch[it->second] = id, stack.push_back(it->second);
      }
    }
    int best = 0;
    std::size_t most = 0;
    for (const auto& [tag, n] : votes)
      if (n > most) most = n, best = tag;
    group.push_back(best);
  }
  st_.patches = group.size();
  for (std::uint32_t t = 0; t < nb; ++t) {
    m_.boundary_marker[t] = group[patch[t]];
    face_group_[sorted_face(m_.boundary[t])] = group[patch[t]];
  }
  // Free boundary vertices onto their group.
  std::vector<int> vgroup(m_.vertices.size(), 0);
  std::vector<char> seen(m_.vertices.size(), 0), mixed(m_.vertices.size(), 0);
  for (std::uint32_t t = 0; t < nb; ++t)
    for (auto v : m_.boundary[t]) {
      const int gp = group[patch[t]];
      if (!seen[v])
        vgroup[v] = gp, seen[v] = 1;
      else if (vgroup[v] != gp)
        mixed[v] = 1;
    }
  // Their closest points first, in parallel: a boundary vertex moves only by its own move
  // below (relaxing and dragging move interior vertices), so each is where the loop finds it.
  std::vector<std::uint32_t> todo;
  for (std::uint32_t v = 0; v < m_.vertices.size(); ++v)
    if (on_boundary_[v] && role_[v] == kFree && !mixed[v]) todo.push_back(v);
  std::vector<Vec<3>> target(todo.size());
  groups_->build_trees();
  parallel::for_chunks(todo.size(), 1024, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      target[i] = groups_->closest(vgroup[todo[i]], m_.vertices[todo[i]]);
  });
  std::size_t next = 0;
  for (std::uint32_t v = 0; v < m_.vertices.size(); ++v) {
    if (!on_boundary_[v] || role_[v] != kFree) continue;
    if (mixed[v]) {
      straddles_[v] = 1;
      ++st_.straddling_vertices;
      problem("boundary vertex between two groups on no matched curve", m_.vertices[v]);
      continue;
    }
    const Vec<3> q = target[next++];
    group_of_[v] = vgroup[v];
    has_group_[v] = 1;
    exposing_group_ = vgroup[v];
    if (move(v, q))
      ++st_.face_vertices;
    else
      problem("boundary vertex cannot move onto its group without inverting a tet", q);
  }
}

}  // namespace

/// Fills FeatureConstraints from the matcher's state.
class FeatureConstraintsBuilder {
 public:
  static void fill(FeatureConstraints& c, const TriangleSurface& s, const SurfaceFeatures& f,
                   std::shared_ptr<const GroupIndex> groups, std::size_t nv) {
    c.s_ = &s;
    c.groups_ = std::move(groups);
    c.curves_.clear();
    for (const auto& curve : f.curves) {
      FeatureConstraints::Curve k;
      for (auto v : curve.vertices) k.p.push_back(s.vertices[v]);
      c.curves_.push_back(std::move(k));
    }
    c.where_.assign(nv, FeatureConstraints::kNowhere);
    c.corner_.assign(nv, 0);
    c.curve_ok_.assign(f.curves.size(), 0);
    c.fixed_.clear();
    c.movable_.clear();
    c.pinned_.clear();
    c.sliding_.clear();
  }
  static void set_curve(FeatureConstraints& c, std::uint32_t v, int curve) { c.where_[v] = curve; }
  static void set_corner(FeatureConstraints& c, std::uint32_t v) { c.corner_[v] = 1; }
  static void set_curve_matched(FeatureConstraints& c, std::size_t curve) {
    c.curve_ok_[curve] = 1;
  }
  static void set_window(FeatureConstraints& c, std::uint32_t v, std::vector<Vec<3>> w) {
    c.windows_[v] = std::move(w);
  }
  static void set_group(FeatureConstraints& c, std::uint32_t v, int group) {
    c.where_[v] = -1 - group;
  }
  static void add(FeatureConstraints& c, std::uint32_t v, bool movable, bool pinned, bool sliding) {
    (movable ? c.movable_ : c.fixed_).push_back(v);
    if (pinned) c.pinned_.push_back(v);
    if (sliding) c.sliding_.push_back(v);
  }
};

namespace {

/// v into / out of an ascending list (no duplicates).
void insert_sorted(std::vector<std::uint32_t>& list, std::uint32_t v) {
  const auto it = std::lower_bound(list.begin(), list.end(), v);
  if (it == list.end() || *it != v) list.insert(it, v);
}
void erase_sorted(std::vector<std::uint32_t>& list, std::uint32_t v) {
  const auto it = std::lower_bound(list.begin(), list.end(), v);
  if (it != list.end() && *it == v) list.erase(it);
}

}  // namespace

void FeatureConstraints::add_fixed_curve_vertex(std::uint32_t v, int c) {
  if (v < where_.size() || c < 0 || static_cast<std::size_t>(c) >= curves_.size())
    throw ParameterError("add_fixed_curve_vertex: vertex " + std::to_string(v) +
                         " is not new or curve " + std::to_string(c) + " does not exist");
  where_.resize(v + 1, kNowhere);
  corner_.resize(v + 1, 0);
  where_[v] = c;
  fixed_.push_back(v);
  pinned_.push_back(v);
}

void FeatureConstraints::pin_to_curve(std::uint32_t v, int c) {
  if (v >= where_.size() || where_[v] >= 0 || c < 0 ||
      static_cast<std::size_t>(c) >= curves_.size())
    throw ParameterError("pin_to_curve: vertex " + std::to_string(v) +
                         " is not a face or interior vertex, or curve " + std::to_string(c) +
                         " does not exist");
  where_[v] = c;
  const auto insert = [v](std::vector<std::uint32_t>& list) { insert_sorted(list, v); };
  const auto erase = [v](std::vector<std::uint32_t>& list) { erase_sorted(list, v); };
  erase(movable_);
  erase(sliding_);
  windows_.erase(v);
  insert(fixed_);
  insert(pinned_);
}

int FeatureConstraints::release(std::uint32_t v, int group) {
  if (v >= where_.size() || (!is_corner(v) && where_[v] < 0) || !groups_->has(group))
    throw ParameterError("release: vertex " + std::to_string(v) +
                         " is not a corner or curve vertex, or group " + std::to_string(group) +
                         " does not exist");
  const int curve = where_[v] >= 0 ? where_[v] : -1;
  if (curve >= 0) curve_ok_[static_cast<std::size_t>(curve)] = 0;
  where_[v] = -1 - group;
  corner_[v] = 0;
  const auto insert = [v](std::vector<std::uint32_t>& list) { insert_sorted(list, v); };
  const auto erase = [v](std::vector<std::uint32_t>& list) { erase_sorted(list, v); };
  erase(fixed_);
  erase(pinned_);
  erase(sliding_);
  windows_.erase(v);
  insert(movable_);
  return curve;
}

std::vector<int> FeatureConstraints::unmatch_curves_ending_at(const Vec<3>& p) {
  std::vector<int> out;
  for (std::size_t c = 0; c < curves_.size(); ++c)
    if (curve_ok_[c] && !curves_[c].p.empty() &&
        (curves_[c].p.front() == p || curves_[c].p.back() == p)) {
      curve_ok_[c] = 0;
      out.push_back(static_cast<int>(c));
    }
  return out;
}

bool FeatureConstraints::is_face_vertex(std::uint32_t v) const {
  return v < where_.size() && where_[v] < 0 && where_[v] != kNowhere &&
         std::binary_search(movable_.begin(), movable_.end(), v);
}

Vec<3> FeatureConstraints::project(std::uint32_t v, const Vec<3>& x, Vec<3>* normal) const {
  if (where_[v] == kNowhere) {  // no constraint: it stays (it is fixed anyway)
    if (normal) *normal = {0, 0, 0};
    return x;
  }
  if (where_[v] >= 0) {
    const auto it = windows_.find(v);
    const auto& p =
        it != windows_.end() ? it->second : curves_[static_cast<std::size_t>(where_[v])].p;
    Vec<3> best = p.front();
    double bd = 1e300;
    for (std::size_t k = 1; k < p.size(); ++k) {
      const Vec<3> q = closest_on_segment(x, p[k - 1], p[k]);
      const double d = dist2(q, x);
      if (d < bd) bd = d, best = q;
    }
    if (normal) *normal = {0, 0, 0};
    return best;
  }
  // Where v was last put is a close hint: the smoothing's candidates are near it.
  if (last_.size() != where_.size()) last_.assign(where_.size(), s_->triangles.size());
  std::size_t t = 0;
  const Vec<3> q = groups_->closest_near(-1 - where_[v], x, last_[v], nullptr, &t);
  last_[v] = t;
  if (normal) {
    const auto& c = s_->triangles[t];
    const Vec<3>& a = s_->vertices[c[0]];
    const Vec<3>& b = s_->vertices[c[1]];
    const Vec<3>& d = s_->vertices[c[2]];
    const Vec<3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    Vec<3> n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    const double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (auto& x2 : n) x2 = l > 0 ? x2 / l : 0;
    *normal = n;
  }
  return q;
}

namespace {

std::vector<char> Matcher::band() const {
  const std::size_t nv = start_.size();
  std::vector<char> band(nv, 0);
  for (std::uint32_t v = 0; v < nv; ++v) {
    if (!moved_[v]) continue;
    for (std::uint32_t k = inc_begin_[v]; k < inc_begin_[v + 1]; ++k)
      if (!removed_[inc_[k]])
        for (auto u : m_.cells[inc_[k]]) band[u] = 1;
  }
  // Tets outside the targets. Only tets with a boundary vertex can be: the lattice's uncut
  // tets are within [45, 120] degrees, and every warped vertex and cut point is on the boundary.
  for (std::size_t t = 0; t < m_.cells.size(); ++t) {
    const auto& c = m_.cells[t];
    if (removed_[t] ||
        !(on_boundary_[c[0]] || on_boundary_[c[1]] || on_boundary_[c[2]] || on_boundary_[c[3]]))
      continue;
    const auto& x = m_.vertices;
    const auto [lo, hi] = dihedral_extremes(x[c[0]], x[c[1]], x[c[2]], x[c[3]]);
    if (lo < band_min_ || hi > band_max_)
      for (auto u : c) band[u] = 1;
  }
  return band;
}

void Matcher::constraints(FeatureConstraints& c, const std::vector<std::uint32_t>& to,
                          const std::vector<char>& band) const {
  FeatureConstraintsBuilder::fill(c, s_, f_, groups_, m_.vertices.size());
  for (std::size_t i = 0; i < curve_ok_.size(); ++i)
    if (curve_ok_[i]) FeatureConstraintsBuilder::set_curve_matched(c, i);
  const std::size_t nv = start_.size();
  for (std::uint32_t v = 0; v < nv; ++v) {
    const std::uint32_t w = to.empty() ? v : to[v];
    if (w == kNone) continue;
    // Corners stay, and so do boundary vertices that matched nothing; curve vertices slide in
    // their windows (none crosses a neighbour) but count as pinned for the flips.
    const bool pinned = role_[v] == kCorner || role_[v] == kCurve ||
                        (on_boundary_[v] && role_[v] == kFree && (straddles_[v] || !has_group_[v]));
    bool slides = false;
    if (role_[v] == kCurve) {
      FeatureConstraintsBuilder::set_curve(c, w, curve_of_[v]);
      const auto it = window_.find(v);
      if (it != window_.end()) FeatureConstraintsBuilder::set_window(c, w, it->second);
      slides = it != window_.end();
    }
    if (role_[v] == kFree && has_group_[v])
      FeatureConstraintsBuilder::set_group(c, w, group_of_[v]);
    if (role_[v] == kCorner) FeatureConstraintsBuilder::set_corner(c, w);
    FeatureConstraintsBuilder::add(c, w, band[v] && (!pinned || slides), pinned, band[v] && slides);
  }
}

std::vector<std::uint32_t> Matcher::finish() {
  if (st_.peeled_tets == 0) return {};
  std::size_t w = 0;
  for (std::size_t t = 0; t < m_.cells.size(); ++t)
    if (!removed_[t]) {
      m_.cells[w] = m_.cells[t];
      m_.cell_region[w++] = m_.cell_region[t];
    }
  m_.cells.resize(w);
  m_.cell_region.resize(w);
  compute_tet_boundary(m_);
  for (std::size_t b = 0; b < m_.boundary.size(); ++b) {
    const auto it = face_group_.find(sorted_face(m_.boundary[b]));
    m_.boundary_marker[b] = it != face_group_.end() ? it->second : 0;
    if (it == face_group_.end())
      problem("a boundary face without a group (after peeling)", m_.vertices[m_.boundary[b][0]]);
  }
  // Vertices that only peeled tets used: drop them (keeping the order).
  std::vector<char> used(m_.vertices.size(), 0);
  for (const auto& c : m_.cells)
    for (auto v : c) used[v] = 1;
  if (std::all_of(used.begin(), used.end(), [](char u) { return u != 0; })) return {};
  std::vector<std::uint32_t> to(m_.vertices.size(), kNone);
  std::uint32_t next = 0;
  for (std::size_t v = 0; v < used.size(); ++v)
    if (used[v]) to[v] = next++;
  compact_vertices(m_);
  return to;
}

}  // namespace

void match_features(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                    const SurfaceFeatures& f, double h, const FeatureMatchParams& params,
                    FeatureMatchStats* stats, FeatureConstraints* constraints) {
  if (!(params.search_radius > 0))
    throw ParameterError("search_radius must be positive (got " +
                         std::to_string(params.search_radius) + ")");
  if (!(params.angle_floor >= 0 && params.angle_floor < 60))
    throw ParameterError("angle_floor must be in [0, 60) degrees (got " +
                         std::to_string(params.angle_floor) + ")");
  if (!(params.band_min_target >= 0 && params.band_min_target <= 60 &&
        params.band_max_target >= 60 && params.band_max_target <= 180))
    throw ParameterError(
        "band_min_target must be in [0, 60] and band_max_target in [60, 180] "
        "degrees (got " +
        std::to_string(params.band_min_target) + ", " + std::to_string(params.band_max_target) +
        ")");
  if (params.release_rounds < 0 || params.release_rounds > 8)
    throw ParameterError("release_rounds must be in [0, 8] (got " +
                         std::to_string(params.release_rounds) + ")");
  if (params.band_part_rings < -1 || params.band_part_rings > 64)
    throw ParameterError("band_part_rings must be in [-1, 64] (got " +
                         std::to_string(params.band_part_rings) + ")");
  if (!(params.bend_flip_angle >= 0 && params.bend_flip_angle < 90))
    throw ParameterError("bend_flip_angle must be in [0, 90) degrees (got " +
                         std::to_string(params.bend_flip_angle) + ")");
  const auto t0 = std::chrono::steady_clock::now();
  FeatureMatchStats st;
  Matcher matcher(m, s, index, f, h, params, st);
  matcher.match_corners();
  matcher.match_curves();
  matcher.match_patches();
  st.moved = matcher.moved();
  const std::vector<char> band = constraints ? matcher.band() : std::vector<char>();
  const std::vector<std::uint32_t> to = matcher.finish();
  if (constraints) matcher.constraints(*constraints, to, band);

  if (!to.empty()) {
    std::vector<std::uint32_t> kept;
    for (auto v : st.moved)
      if (to[v] != kNone) kept.push_back(to[v]);
    st.moved = std::move(kept);
  }
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = std::move(st);
}

}  // namespace treemesh::mesh
