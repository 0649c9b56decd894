// Min-dihedral vertex smoothing of tet meshes (tet_smoothing.h): centroid candidates and
// non-smooth ascent of the smallest dihedral angle of a vertex's star, boundary vertices kept on
// the input surface by closest-point projection.
#include "treemesh/mesh3d/tet_smoothing.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/parallel.h"
#include "treemesh/geometry/tet_boundary.h"

namespace treemesh::mesh {

namespace {

using P = Vec<3>;
constexpr double kRad = 57.295779513082320876798;  // degrees per radian
constexpr double kInf = std::numeric_limits<double>::infinity();
/// A move must raise the local minimum by more than this (degrees).
constexpr double kGain = 1e-9;

P operator-(const P& a, const P& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
P operator+(const P& a, const P& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
P operator*(double s, const P& a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot3(const P& a, const P& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
P cross3(const P& a, const P& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Pairs of faces (numbered by their opposite vertex): each pair meets at one edge.
constexpr int kFacePairs[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/// Cosines of the six dihedral angles of tet (p0..p3) (one per face pair), or false when the tet
/// is not positively oriented (or a face has no area).
bool dihedral_cosines(const std::array<P, 4>& p, std::array<double, 6>& cosines) {
  const P e1 = p[1] - p[0], e2 = p[2] - p[0], e3 = p[3] - p[0];
  if (!(dot3(e1, cross3(e2, e3)) > 0)) return false;
  // Outward normals of the faces opposite each vertex.
  const std::array<P, 4> n{cross3(p[2] - p[1], p[3] - p[1]), cross3(e3, e2), cross3(e1, e3),
                           cross3(e2, e1)};
  std::array<double, 4> inv;
  for (int i = 0; i < 4; ++i) {
    const double l2 = dot3(n[i], n[i]);
    if (!(l2 > 0)) return false;
    inv[i] = 1 / std::sqrt(l2);
  }
  for (int k = 0; k < 6; ++k) {
    const int i = kFacePairs[k][0], j = kFacePairs[k][1];
    cosines[k] = -dot3(n[i], n[j]) * inv[i] * inv[j];
  }
  return true;
}

double angle_of(double cosine) { return std::acos(std::clamp(cosine, -1.0, 1.0)) * kRad; }

/// Smallest and largest dihedral angle (degrees) of a positive tet; false otherwise.
bool tet_extremes(const std::array<P, 4>& p, double& lo, double& hi) {
  std::array<double, 6> c;
  if (!dihedral_cosines(p, c)) return false;
  const auto [mn, mx] = std::minmax_element(c.begin(), c.end());
  lo = angle_of(*mx);
  hi = angle_of(*mn);
  return true;
}

/// The shortest vector in the convex hull of `g` (Frank-Wolfe with exact line search; a few
/// vectors in 3D).
P shortest_in_hull(const std::vector<P>& g) {
  P x = g[0];
  for (const auto& v : g)
    if (dot3(v, v) < dot3(x, x)) x = v;
  for (int it = 0; it < 100; ++it) {
    std::size_t best = 0;
    double best_dot = kInf;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double d = dot3(g[i], x);
      if (d < best_dot) best_dot = d, best = i;
    }
    const double xx = dot3(x, x);
    if (xx - best_dot <= 1e-12 * xx) break;
    const P dir = g[best] - x;
    const double dd = dot3(dir, dir);
    if (!(dd > 0)) break;
    x = x + std::min(1.0, (xx - best_dot) / dd) * dir;
  }
  return x;
}

/// Closest points on the input surface.
class Projector {
 public:
  using Hook = std::function<Vec<3>(std::uint32_t, const Vec<3>&, Vec<3>*)>;
  Projector(const TriangleSurface* s, const SurfaceIndex* index, Hook hook, double diagonal)
      : s_(s), index_(index), hook_(std::move(hook)), diagonal_(diagonal) {}
  /// The diagonal of the model's bounding box (the scale of "on the surface").
  double diagonal() const { return diagonal_; }
  /// Where boundary vertex v goes for a candidate x: the hook's point, else the closest point
  /// of the surface; `normal` (when given) gets the unit normal there (zero for a degenerate
  /// triangle).
  P project(std::uint32_t v, const P& x, P* normal = nullptr) const {
    if (hook_) return hook_(v, x, normal);
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    const TriangleSurface& s_ = *this->s_;
    const SurfaceIndex& index_ = *this->index_;
    const auto& t = s_.triangles[index_.nearest_triangle(x)];
    const P &a = s_.vertices[t[0]], &b = s_.vertices[t[1]], &c = s_.vertices[t[2]];
    const K::Triangle_3 tri({a[0], a[1], a[2]}, {b[0], b[1], b[2]}, {c[0], c[1], c[2]});
    const K::Point_3 q =
        K().construct_projected_point_3_object()(tri, K::Point_3(x[0], x[1], x[2]));
    if (normal) {
      const P n = cross3(b - a, c - a);
      const double l = std::sqrt(dot3(n, n));
      *normal = l > 0 ? (1 / l) * n : P{0, 0, 0};
    }
    return {q.x(), q.y(), q.z()};
  }

 private:
  const TriangleSurface* s_;
  const SurfaceIndex* index_;
  Hook hook_;
  double diagonal_;
};

enum class Kind : unsigned char { kInterior, kSurface, kFixed };

/// Compressed lists per vertex (offsets into items).
struct Incidence {
  std::vector<std::uint32_t> start, items;
  template <class Range>
  void build(std::size_t nv, const Range& cells) {
    start.assign(nv + 1, 0);
    for (const auto& c : cells)
      for (auto v : c) ++start[v + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    items.resize(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < cells.size(); ++i)
      for (auto v : cells[i]) items[fill[v]++] = i;
  }
  std::size_t begin(std::size_t v) const { return start[v]; }
  std::size_t end(std::size_t v) const { return start[v + 1]; }
};

class Smoother {
 public:
  Smoother(TetMesh& m, const Projector* proj, const TetSmoothParams& params)
      : m_(m), proj_(proj), params_(params) {}

  void run(TetSmoothStats& st);

 private:
  /// Up to params.passes passes of the current phase over the vertices it visits (min phase:
  /// smallest incident angle below target_angle, ascending; max phase: largest incident angle
  /// above max_target_angle, descending); counts passes and accepted visits.
  void phase(TetSmoothStats& st, std::vector<char>& moved, std::size_t& passes, std::size_t& moves);
  /// Smallest / largest dihedral over v's tets with v at x, false when a tet would not be
  /// positive, a boundary triangle would turn too far, or (`bounded`) an angle would leave
  /// the phase's bound: above the cap (raising the minimum) or below the floor (lowering the
  /// maximum).
  bool evaluate(std::uint32_t v, const P& x, double& lo, double& hi, bool bounded = true) const;
  /// What a phase raises: the smallest angle, or 180 minus the largest.
  double objective(double lo, double hi) const { return max_phase_ ? 180 - hi : lo; }
  std::array<P, 4> corners(std::uint32_t t, std::uint32_t v, const P& x) const {
    const auto& c = m_.cells[t];
    std::array<P, 4> p;
    for (int k = 0; k < 4; ++k) p[k] = c[k] == v ? x : m_.vertices[c[k]];
    return p;
  }
  /// An angle (degrees) and its gradient with respect to the moving vertex.
  struct Angle {
    double a;
    P g;
  };
  /// A vertex's current position, the surface normal there (boundary vertices) and the
  /// objective over its tets.
  struct State {
    P x, normal;
    double f;
  };
  bool improve(std::uint32_t v);
  bool ascent_step(std::uint32_t v, State& s, double edge) const;
  bool try_move(std::uint32_t v, const P& target, State& s) const;

  TetMesh& m_;
  const Projector* proj_;
  const TetSmoothParams& params_;
  bool max_phase_ = false;  // lowering the largest angle (else raising the smallest)
  double cap_ = kInf;       // largest angle allowed
  double cos_cap_ = -2;     // its cosine
  double floor_ = 0;        // smallest angle allowed in the max phase
  double cos_floor_ = 2;    // its cosine
  double cos_tet_floor_ = 2;  // cosine of params.max_phase_floor
  double cos_turn_ = -1;    // smallest cosine between a boundary normal and its start
  Incidence star_, bstar_;  // tets per vertex; boundary faces per vertex
  std::vector<TetMesh::Facet> bfaces_;
  std::vector<P> bnormal_;  // unit normals of bfaces_ at the start
  std::vector<Kind> kind_;
  std::vector<double> tlo_, thi_;
  mutable std::vector<Angle> scratch_;  // ascent_step's angles, kept to reuse the memory
};

bool Smoother::evaluate(std::uint32_t v, const P& x, double& lo, double& hi, bool bounded) const {
  double cmax = -2, cmin = 2;  // cosines of the smallest and the largest angle
  const bool tet_floor = bounded && max_phase_ && params_.max_phase_floor > 0;
  for (std::size_t i = star_.begin(v); i < star_.end(v); ++i) {
    std::array<double, 6> c;
    if (!dihedral_cosines(corners(star_.items[i], v, x), c)) return false;
    double tmax = -2;
    for (double ck : c) tmax = std::max(tmax, ck), cmin = std::min(cmin, ck);
    cmax = std::max(cmax, tmax);
    // Max phase with a floor F: no tet's smallest angle falls below min(F, where it is now).
    if (tet_floor) {
      const double now = tlo_[star_.items[i]] - 1e-7;
      if (tmax > (now >= params_.max_phase_floor ? cos_tet_floor_ : std::cos(now / kRad)))
        return false;
    }
  }
  if (bounded && (max_phase_ ? cmax > cos_floor_ : cmin < cos_cap_)) return false;
  lo = angle_of(cmax);
  hi = angle_of(cmin);
  if (kind_[v] != Kind::kSurface) return true;
  for (std::size_t i = bstar_.begin(v); i < bstar_.end(v); ++i) {
    const auto f = bstar_.items[i];
    std::array<P, 3> q;
    for (int k = 0; k < 3; ++k) q[k] = bfaces_[f][k] == v ? x : m_.vertices[bfaces_[f][k]];
    const P n = cross3(q[1] - q[0], q[2] - q[0]);
    const double l = std::sqrt(dot3(n, n));
    if (!(dot3(n, bnormal_[f]) >= cos_turn_ * l) || !(l > 0)) return false;
  }
  return true;
}

bool Smoother::try_move(std::uint32_t v, const P& target, State& s) const {
  P normal = s.normal;
  const P y = kind_[v] == Kind::kSurface ? proj_->project(v, target, &normal) : target;
  double lo, hi;
  if (!evaluate(v, y, lo, hi)) return false;
  const double f = objective(lo, hi);
  if (!(f > s.f + kGain)) return false;
  s = {y, normal, f};
  return true;
}

bool Smoother::ascent_step(std::uint32_t v, State& s, double edge) const {
  constexpr double kWindow = 15;  // degrees: tets this close to the objective / bound get gradients
  constexpr double kActive = 0.05;  // degrees: values this close to the objective are active
  const P& x = s.x;
  const double f0 = s.f;
  const double h = 1e-7 * edge;
  // The phase's values: the angles a (min phase) or 180 - a (max phase), all to be kept at most
  // `bound`; the objective f0 is their minimum.
  const double sign = max_phase_ ? -1 : 1;
  const double bound = max_phase_ ? 180 - floor_ : cap_;
  // Tets whose angles all lie in (lo_a, hi_a), far from the objective and the bound, get no
  // gradients: compared as cosines, which fall as the angle grows.
  const double lo_a = max_phase_ ? floor_ + kWindow : f0 + kWindow;
  const double hi_a = max_phase_ ? 180 - f0 - kWindow : cap_ - kWindow;
  const double cos_lo = std::cos(std::clamp(lo_a, 0.0, 180.0) / kRad);
  const double cos_hi = std::isfinite(hi_a) ? std::cos(std::clamp(hi_a, 0.0, 180.0) / kRad) : -2;
  std::vector<Angle>& angles = scratch_;
  angles.clear();
  for (std::size_t i = star_.begin(v); i < star_.end(v); ++i) {
    const auto t = star_.items[i];
    std::array<double, 6> c0;
    if (!dihedral_cosines(corners(t, v, x), c0)) return false;
    const auto [cmin, cmax] = std::minmax_element(c0.begin(), c0.end());
    if (*cmax<cos_lo&& * cmin> cos_hi) continue;
    std::array<double, 6> a0;
    for (int k = 0; k < 6; ++k) a0[k] = max_phase_ ? 180 - angle_of(c0[k]) : angle_of(c0[k]);
    std::array<P, 6> g;
    for (int d = 0; d < 3; ++d) {
      P y = x;
      y[d] += h;
      std::array<double, 6> c1;
      if (!dihedral_cosines(corners(t, v, y), c1)) return false;
      for (int k = 0; k < 6; ++k) g[k][d] = (c1[k] - c0[k]) / h;
    }
    for (int k = 0; k < 6; ++k) {
      // d(angle) = -d(cos) / sin(angle), in degrees; the angles are far from 0 and 180.
      g[k] = (-sign * kRad / std::sqrt(std::max(1e-300, 1 - c0[k] * c0[k]))) * g[k];
      const P gt = g[k] - dot3(g[k], s.normal) * s.normal;
      angles.push_back({a0[k], gt});
    }
  }
  std::vector<P> active;
  for (const auto& an : angles)
    if (an.a <= f0 + kActive) active.push_back(an.g);
  if (active.empty()) return false;
  const P d = shortest_in_hull(active);
  const double rate = dot3(d, d);
  const double len = std::sqrt(rate);
  if (!(len * edge > 1e-6)) return false;  // stationary: no direction raises the minimum
  double alpha = 0.3 * edge / len;
  for (const auto& an : angles) {
    const double s = dot3(an.g, d);
    if (an.a > f0 + kActive && s < rate) alpha = std::min(alpha, (an.a - f0) / (rate - s));
    if (std::isfinite(bound) && s > 0) alpha = std::min(alpha, (bound - an.a) / s);
  }
  for (int k = 0; k < 10; ++k, alpha *= 0.5)
    if (try_move(v, x + alpha * d, s)) return true;
  return false;
}

bool Smoother::improve(std::uint32_t v) {
  const P x = m_.vertices[v];
  State s{x, {0, 0, 0}, 0};
  double lo, hi;
  if (!evaluate(v, x, lo, hi, false)) return false;
  s.f = objective(lo, hi);
  if (kind_[v] == Kind::kSurface) proj_->project(v, x, &s.normal);
  const double start = s.f;
  // Centroid of the neighbours (boundary vertices: of the boundary neighbours).
  P c{0, 0, 0};
  double n = 0, edge = kInf;
  for (std::size_t i = star_.begin(v); i < star_.end(v); ++i)
    for (auto w : m_.cells[star_.items[i]])
      if (w != v) {
        edge = std::min(edge, squared_distance<3>(x, m_.vertices[w]));
        if (kind_[v] == Kind::kInterior) c = c + m_.vertices[w], n += 1;
      }
  if (kind_[v] == Kind::kSurface)
    for (std::size_t i = bstar_.begin(v); i < bstar_.end(v); ++i)
      for (auto w : bfaces_[bstar_.items[i]])
        if (w != v) c = c + m_.vertices[w], n += 1;
  edge = std::sqrt(edge);
  if (n > 0) try_move(v, (1 / n) * c, s);
  for (int k = 0; k < params_.steps; ++k)
    if (!ascent_step(v, s, edge)) break;
  if (!(s.f > start)) return false;
  m_.vertices[v] = s.x;
  for (std::size_t i = star_.begin(v); i < star_.end(v); ++i) {
    const auto t = star_.items[i];
    tet_extremes(corners(t, v, s.x), tlo_[t], thi_[t]);
  }
  return true;
}

void Smoother::phase(TetSmoothStats& st, std::vector<char>& moved, std::size_t& passes,
                     std::size_t& moves) {
  const std::size_t nv = m_.vertices.size();
  std::vector<double> key(nv);
  std::vector<std::uint32_t> order;
  const char* stage = max_phase_ ? "smooth max" : "smooth";
  for (int pass = 0; pass < params_.passes; ++pass) {
    order.clear();
    for (std::uint32_t v = 0; v < nv; ++v) {
      if (kind_[v] == Kind::kFixed) continue;
      double lo = kInf, hi = -kInf;
      for (std::size_t i = star_.begin(v); i < star_.end(v); ++i) {
        lo = std::min(lo, tlo_[star_.items[i]]);
        hi = std::max(hi, thi_[star_.items[i]]);
      }
      key[v] = max_phase_ ? -hi : lo;
      if (max_phase_ ? hi > params_.max_target_angle : lo < params_.target_angle)
        order.push_back(v);
    }
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return key[a] < key[b] || (key[a] == key[b] && a < b);
    });
    std::size_t accepted = 0;
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (params_.progress && i % 4096 == 0) params_.progress({stage, i, order.size()});
      const auto v = order[i];
      if (!improve(v)) continue;
      ++accepted;
      if (!moved[v]) {
        moved[v] = 1;
        ++st.moved;
        st.boundary_moved += kind_[v] == Kind::kSurface;
      }
    }
    if (params_.progress) params_.progress({stage, order.size(), order.size()});
    st.visited += order.size();
    moves += accepted;
    ++passes;
    if (accepted == 0) break;
  }
}

void Smoother::run(TetSmoothStats& st) {
  const std::size_t nv = m_.vertices.size(), nc = m_.cells.size();
  for (std::size_t t = 0; t < nc; ++t)
    for (auto v : m_.cells[t])
      if (v >= nv)
        throw InputError("smooth_tets: tet " + std::to_string(t) + " names vertex " +
                         std::to_string(v) + " of " + std::to_string(nv));
  tlo_.resize(nc);
  thi_.resize(nc);
  st.min_dihedral_before = kInf;
  st.max_dihedral_before = -kInf;
  // Every tet's extremes, in parallel chunks (each value as on one thread; min and max do not
  // depend on the order); the first tet that is not positive is reported.
  constexpr std::size_t kGrain = 16384;
  std::vector<std::size_t> first_bad(parallel::chunk_count(nc, kGrain), nc);
  parallel::for_chunks(nc, kGrain, [&](std::size_t b, std::size_t e) {
    for (std::size_t t = b; t < e; ++t) {
      const auto& c = m_.cells[t];
      if (!tet_extremes(
              {m_.vertices[c[0]], m_.vertices[c[1]], m_.vertices[c[2]], m_.vertices[c[3]]}, tlo_[t],
              thi_[t])) {
        first_bad[b / kGrain] = t;
        return;
      }
    }
  });
  for (auto t : first_bad)
    if (t < nc)
      throw InputError("smooth_tets: tet " + std::to_string(t) + " is not positively oriented");
  for (std::size_t t = 0; t < nc; ++t) {
    st.min_dihedral_before = std::min(st.min_dihedral_before, tlo_[t]);
    st.max_dihedral_before = std::max(st.max_dihedral_before, thi_[t]);
  }
  st.min_dihedral_before = std::min(st.min_dihedral_before, params_.outside_min_dihedral);
  st.max_dihedral_before = std::max(st.max_dihedral_before, params_.outside_max_dihedral);
  if (st.min_dihedral_before > st.max_dihedral_before)
    st.min_dihedral_before = st.max_dihedral_before = 0;
  // A margin far above the round-off of the two angle formulas (here acos, atan2 in quality.h).
  if (params_.keep_max_dihedral) {
    cap_ = st.max_dihedral_before - 1e-7;
    cos_cap_ = std::cos(cap_ / kRad);
  }
  cos_turn_ = std::cos(params_.max_normal_turn / kRad);
  cos_tet_floor_ = std::cos(params_.max_phase_floor / kRad);
  star_.build(nv, m_.cells);

  // Kinds: vertices of listed facets are fixed unless on a face of one tet; those on the
  // surface (within round-off) move along it.
  kind_.assign(nv, Kind::kInterior);
  for (const auto& f : m_.boundary)
    for (auto v : f)
      if (v < nv) kind_[v] = Kind::kFixed;
  {  // the faces of one tet, by compute_tet_boundary on m itself; m's lists are put back. Faces
     // of fixed vertices only are not needed (in a band, most of the mesh): left out, the
     // others come in the same order.
    std::vector<char> only_fixed;
    if (!params_.fixed.empty()) {
      only_fixed.assign(nv, 0);
      for (auto v : params_.fixed)
        if (v < nv) only_fixed[v] = 1;
    }
    auto listed = std::move(m_.boundary);
    auto markers = std::move(m_.boundary_marker);
    compute_tet_boundary(m_, only_fixed.empty() ? nullptr : &only_fixed);
    bfaces_ = std::move(m_.boundary);
    m_.boundary = std::move(listed);
    m_.boundary_marker = std::move(markers);
  }
  // The listed fixed vertices first: they need no projection (in the exact mode's band, most
  // of the boundary is fixed, and each projection is a closest-point query).
  std::vector<char> seen(nv, 0);
  for (auto v : params_.fixed) {
    if (v >= nv)
      throw ParameterError("smooth_tets: fixed vertex " + std::to_string(v) + " of " +
                           std::to_string(nv));
    kind_[v] = Kind::kFixed;
    seen[v] = 1;
  }
  const double on_surface = proj_ ? 1e-9 * proj_->diagonal() : 0;
  for (const auto& f : bfaces_)
    for (auto v : f) {
      if (seen[v]) continue;
      seen[v] = 1;
      const bool movable = proj_ && std::sqrt(squared_distance<3>(proj_->project(v, m_.vertices[v]),
                                                                  m_.vertices[v])) <= on_surface;
      kind_[v] = movable ? Kind::kSurface : Kind::kFixed;
    }
  bstar_.build(nv, bfaces_);
  bnormal_.resize(bfaces_.size());
  for (std::size_t f = 0; f < bfaces_.size(); ++f) {
    const auto& q = bfaces_[f];
    const P n =
        cross3(m_.vertices[q[1]] - m_.vertices[q[0]], m_.vertices[q[2]] - m_.vertices[q[0]]);
    const double l = std::sqrt(dot3(n, n));
    bnormal_[f] = l > 0 ? (1 / l) * n : P{0, 0, 0};
  }
  for (std::size_t v = 0; v < nv; ++v) {
    if (star_.begin(v) == star_.end(v)) kind_[v] = Kind::kFixed;
    st.surface_vertices += kind_[v] == Kind::kSurface;
    st.fixed_vertices += kind_[v] == Kind::kFixed;
  }

  std::vector<char> moved(nv, 0);
  phase(st, moved, st.passes_run, st.moves);
  if (params_.reduce_max) {
    // Lower the largest angles without letting any tet drop below the minimum reached, or
    // below what max_phase_min_angle allows to trade (never below the minimum at the start).
    max_phase_ = true;
    floor_ = params_.outside_min_dihedral;
    for (double lo : tlo_) floor_ = std::min(floor_, lo);
    floor_ += 1e-7;
    if (params_.max_phase_min_angle > 0)
      floor_ =
          std::min(floor_, std::max(params_.max_phase_min_angle, st.min_dihedral_before) + 1e-7);
    cos_floor_ = std::cos(floor_ / kRad);
    phase(st, moved, st.max_passes_run, st.max_moves);
  }

  st.min_dihedral_after = params_.outside_min_dihedral;
  st.max_dihedral_after = params_.outside_max_dihedral;
  for (std::size_t t = 0; t < nc; ++t) {
    st.min_dihedral_after = std::min(st.min_dihedral_after, tlo_[t]);
    st.max_dihedral_after = std::max(st.max_dihedral_after, thi_[t]);
  }
  if (st.min_dihedral_after > st.max_dihedral_after)
    st.min_dihedral_after = st.max_dihedral_after = 0;
  for (std::uint32_t v = 0; v < nv; ++v)
    if (moved[v] && kind_[v] == Kind::kSurface)
      st.max_surface_distance = std::max(
          st.max_surface_distance,
          std::sqrt(squared_distance<3>(proj_->project(v, m_.vertices[v]), m_.vertices[v])));
}

}  // namespace

std::pair<double, double> dihedral_range_without(const TetMesh& m,
                                                 const std::vector<std::uint32_t>& skip) {
  double lo = kInf, hi = -kInf;
  std::size_t k = 0;
  for (std::uint32_t t = 0; t < m.cells.size(); ++t) {
    if (k < skip.size() && skip[k] == t) {
      ++k;
      continue;
    }
    const auto& c = m.cells[t];
    double a, b;
    if (tet_extremes({m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]}, a,
                     b))
      lo = std::min(lo, a), hi = std::max(hi, b);
  }
  return {lo, hi};
}

void smooth_tets(TetMesh& m, const TriangleSurface* surface, const SurfaceIndex* index,
                 const TetSmoothParams& params, TetSmoothStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  if (params.passes < 0 || params.steps < 0)
    throw ParameterError("smooth_tets: passes and steps must be >= 0");
  if (!(params.target_angle > 0 && params.target_angle <= 180))
    throw ParameterError("smooth_tets: target_angle must be in (0, 180] degrees");
  if (!(params.max_phase_floor >= 0 && params.max_phase_floor < 60))
    throw ParameterError("smooth_tets: max_phase_floor must be in [0, 60) degrees");
  if (!(params.max_phase_min_angle >= 0 && params.max_phase_min_angle < 60))
    throw ParameterError("smooth_tets: max_phase_min_angle must be in [0, 60) degrees");
  if (!(params.max_normal_turn >= 0 && params.max_normal_turn <= 180))
    throw ParameterError("smooth_tets: max_normal_turn must be in [0, 180] degrees");
  if (!(params.max_target_angle >= 0 && params.max_target_angle < 180))
    throw ParameterError("smooth_tets: max_target_angle must be in [0, 180) degrees");
  std::unique_ptr<SurfaceIndex> own;
  std::unique_ptr<Projector> proj;
  if (params.move_boundary && params.boundary_projection) {
    Box<3> b = params.outside_box;  // (the vertices left out, when a part is given)
    for (const auto& p : m.vertices)
      for (int a = 0; a < 3; ++a)
        b.lo[a] = std::min(b.lo[a], p[a]), b.hi[a] = std::max(b.hi[a], p[a]);
    if (!(b.lo[0] <= b.hi[0])) b.lo = b.hi = Vec<3>{0, 0, 0};
    proj = std::make_unique<Projector>(nullptr, nullptr, params.boundary_projection,
                                       std::sqrt(squared_distance<3>(b.lo, b.hi)));
  } else if (surface && params.move_boundary && !surface->triangles.empty()) {
    if (!index) {
      own = std::make_unique<SurfaceIndex>(*surface);
      index = own.get();
    }
    const Box<3> b = index->bbox();
    proj = std::make_unique<Projector>(surface, index, nullptr,
                                       std::sqrt(squared_distance<3>(b.lo, b.hi)));
  }
  TetSmoothStats st;
  Smoother(m, proj.get(), params).run(st);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
}

}  // namespace treemesh::mesh
