// Element quality measures (see quality.h): triangle angles and tetrahedron dihedral angles by
// atan2 of cross and dot products (accurate for needles and slivers, unlike acos of a cosine),
// radius ratio, aspect ratio and radius-edge ratio from edge lengths, area / volume and face
// areas, in closed forms that never divide by the area or volume, histograms and the mesh
// summary. Orientation and degeneracy come from CGAL's exact predicates (Epick), so a degenerate
// cell is recognised whatever the rounding; its measures are then set to the degenerate values
// instead of whatever the arithmetic produced.
#include "treemesh/check/quality.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"

namespace treemesh::mesh {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 180.0 / std::numbers::pi;

Vec<3> sub(const Vec<3>& a, const Vec<3>& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec<3> cross(const Vec<3>& a, const Vec<3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec<3>& a, const Vec<3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec<3>& a) { return std::sqrt(dot(a, a)); }

/// Angle between two vectors in degrees, in [0, 180]; 0 when either is zero.
double angle_between(const Vec<3>& u, const Vec<3>& v) {
  return std::atan2(norm(cross(u, v)), dot(u, v)) * kDeg;
}

int sign_of(CGAL::Orientation o) { return o == CGAL::POSITIVE ? 1 : o == CGAL::NEGATIVE ? -1 : 0; }

CellQuality triangle_quality(const std::array<Vec<2>, 3>& p) {
  CellQuality q;
  q.orientation = sign_of(CGAL::orientation(
      K::Point_2(p[0][0], p[0][1]), K::Point_2(p[1][0], p[1][1]), K::Point_2(p[2][0], p[2][1])));
  const double ux = p[1][0] - p[0][0], uy = p[1][1] - p[0][1];
  const double vx = p[2][0] - p[0][0], vy = p[2][1] - p[0][1];
  q.measure = 0.5 * (ux * vy - uy * vx);
  if (q.degenerate()) return q;  // defaults: 0 / 180, radius ratio 0, ratios +inf
  const auto ang = triangle_angles(p[0], p[1], p[2]);
  q.min_angle = std::min(*std::min_element(ang.begin(), ang.end()), kBestMinAngle<2>);
  q.max_angle = *std::max_element(ang.begin(), ang.end());
  // Edge lengths l_i; area A; perimeter P. r = 2A / P, R = l0 l1 l2 / (4A).
  std::array<double, 3> l;
  for (int i = 0; i < 3; ++i)
    l[i] = std::hypot(p[(i + 1) % 3][0] - p[i][0], p[(i + 1) % 3][1] - p[i][1]);
  const double area = std::abs(q.measure);
  const double perimeter = l[0] + l[1] + l[2];
  const double lmin = std::min({l[0], l[1], l[2]}), lmax = std::max({l[0], l[1], l[2]});
  const double prod = l[0] * l[1] * l[2];
  // 2r/R = 16 A^2 / (P l0 l1 l2); l_max / (2 sqrt(3) r) = l_max P / (4 sqrt(3) A);
  // R / l_min = l0 l1 l2 / (4 A l_min).
  q.radius_ratio = std::min(1.0, 16.0 * area * area / (perimeter * prod));
  q.aspect_ratio = std::max(1.0, lmax * perimeter / (4.0 * std::sqrt(3.0) * area));
  q.radius_edge_ratio = prod / (4.0 * area * lmin);
  return q;
}

CellQuality tet_quality(const std::array<Vec<3>, 4>& p) {
  CellQuality q;
  auto pt = [&](int i) { return K::Point_3(p[i][0], p[i][1], p[i][2]); };
  q.orientation = sign_of(CGAL::orientation(pt(0), pt(1), pt(2), pt(3)));
  const Vec<3> a = sub(p[1], p[0]), b = sub(p[2], p[0]), c = sub(p[3], p[0]);
  const double det = dot(a, cross(b, c));  // 6 V
  q.measure = det / 6.0;
  if (q.degenerate()) return q;
  const auto [lo, hi] = dihedral_extremes(p[0], p[1], p[2], p[3]);
  q.min_angle = std::min(lo, kBestMinAngle<3>);
  q.max_angle = hi;
  // Face areas (sum S), r = 3V / S; circumcentre offset from p0 is
  // (|a|^2 (b x c) + |b|^2 (c x a) + |c|^2 (a x b)) / (2 det), so R = |num| / (2 |det|).
  const double s = 0.5 * (norm(cross(sub(p[2], p[1]), sub(p[3], p[1]))) + norm(cross(b, c)) +
                          norm(cross(c, a)) + norm(cross(a, b)));
  const Vec<3> bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  const double aa = dot(a, a), bb = dot(b, b), cc = dot(c, c);
  Vec<3> num;
  for (int k = 0; k < 3; ++k) num[k] = aa * bc[k] + bb * ca[k] + cc * ab[k];
  const double num_len = norm(num);
  const double vol = std::abs(det) / 6.0;
  double lmin = kInf, lmax = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double l = std::sqrt(squared_distance<3>(p[i], p[j]));
      lmin = std::min(lmin, l);
      lmax = std::max(lmax, l);
    }
  // 3r/R = 3 (3V/S) (2|det|/|num|) = 108 V^2 / (S |num|) with |det| = 6V;
  // l_max / (2 sqrt(6) r) = l_max S / (6 sqrt(6) V); R / l_min = |num| / (12 V l_min).
  q.radius_ratio = std::min(1.0, 108.0 * vol * vol / (s * num_len));
  q.aspect_ratio = std::max(1.0, lmax * s / (6.0 * std::sqrt(6.0) * vol));
  q.radius_edge_ratio = num_len / (12.0 * vol * lmin);
  return q;
}

}  // namespace

std::array<double, 3> triangle_angles(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c) {
  // In the plane |u x v| = |u0 v1 - u1 v0|: the same double as the 3D formula with z = 0
  // (sqrt(x * x) is |x| unless x * x overflows or underflows, where this one is the exact one).
  const std::array<const Vec<2>*, 3> p{&a, &b, &c};
  std::array<double, 3> out;
  for (int i = 0; i < 3; ++i) {
    const Vec<2>& o = *p[i];
    const Vec<2>& q = *p[(i + 1) % 3];
    const Vec<2>& r = *p[(i + 2) % 3];
    const double ux = q[0] - o[0], uy = q[1] - o[1], vx = r[0] - o[0], vy = r[1] - o[1];
    out[i] = std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * kDeg;
  }
  return out;
}

std::array<double, 6> dihedral_angles(const Vec<3>& p0, const Vec<3>& p1, const Vec<3>& p2,
                                      const Vec<3>& p3) {
  // n[i]: normal of the face opposite vertex i, all outward for a positive tetrahedron (all
  // inward for a negative one; the angles between them are the same).
  const std::array<Vec<3>, 4> n{cross(sub(p2, p1), sub(p3, p1)), cross(sub(p3, p0), sub(p2, p0)),
                                cross(sub(p1, p0), sub(p3, p0)), cross(sub(p2, p0), sub(p1, p0))};
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  std::array<double, 6> out;
  for (int e = 0; e < 6; ++e) {
    // The faces containing edge (i, j) are those opposite the two other vertices k, l.
    int other[2], m = 0;
    for (int v = 0; v < 4; ++v)
      if (v != kEdges[e][0] && v != kEdges[e][1]) other[m++] = v;
    out[e] = 180.0 - angle_between(n[other[0]], n[other[1]]);
  }
  return out;
}

std::pair<double, double> dihedral_extremes(const Vec<3>& p0, const Vec<3>& p1, const Vec<3>& p2,
                                            const Vec<3>& p3) {
  const std::array<Vec<3>, 4> n{cross(sub(p2, p1), sub(p3, p1)), cross(sub(p3, p0), sub(p2, p0)),
                                cross(sub(p1, p0), sub(p3, p0)), cross(sub(p2, p0), sub(p1, p0))};
  // The faces of edge e (dihedral_angles' order): those opposite the two other vertices.
  static constexpr int kFaces[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};
  const std::array<double, 4> len{norm(n[0]), norm(n[1]), norm(n[2]), norm(n[3])};
  std::array<double, 6> cosine;
  for (int e = 0; e < 6; ++e) {
    const double r = len[kFaces[e][0]] * len[kFaces[e][1]];
    cosine[e] = dot(n[kFaces[e][0]], n[kFaces[e][1]]) / r;
    if (!(r > 0) || !std::isfinite(cosine[e])) {  // a degenerate face: every angle, as they are
      const auto a = dihedral_angles(p0, p1, p2, p3);
      const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
      return {*lo, *hi};
    }
  }
  // The dihedral angle at e is 180 - atan2(|n x m|, n . m) * kDeg, decreasing in the normals'
  // cosine. A cosine more than 1e-12 from the extreme one is at least 1e-12 radians from its
  // angle, far beyond the round-off of both formulas (about 1e-15): it cannot be the extreme.
  // The others (ties, near-ties) get the exact formula, so the result is dihedral_angles'.
  const auto [cmin, cmax] = std::minmax_element(cosine.begin(), cosine.end());
  double lo = 180, hi = 0;
  for (int e = 0; e < 6; ++e) {
    const bool low = cosine[e] <= *cmin + 1e-12, high = cosine[e] >= *cmax - 1e-12;
    if (!low && !high) continue;
    const double a = 180.0 - angle_between(n[kFaces[e][0]], n[kFaces[e][1]]);
    if (low) lo = std::min(lo, a);  // the largest normal angle: the smallest dihedral
    if (high) hi = std::max(hi, a);
  }
  return {lo, hi};
}

template <int Dim>
CellQuality cell_quality(const std::array<Vec<Dim>, Dim + 1>& p) {
  if constexpr (Dim == 2)
    return triangle_quality(p);
  else
    return tet_quality(p);
}

template <int Dim>
CellQuality cell_quality(const SimplexMesh<Dim>& m, std::size_t c) {
  if (c >= m.cells.size())
    throw InputError("cell " + std::to_string(c) + " does not exist: the mesh has " +
                     std::to_string(m.cells.size()) + " cells");
  std::array<Vec<Dim>, Dim + 1> p;
  for (int i = 0; i <= Dim; ++i) {
    const std::uint32_t v = m.cells[c][i];
    if (v >= m.vertices.size())
      throw InputError("cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) +
                       " but the mesh has " + std::to_string(m.vertices.size()) + " vertices");
    if (!is_finite<Dim>(m.vertices[v]))
      throw InputError("cell " + std::to_string(c) + ": vertex " + std::to_string(v) + " " +
                       to_string<Dim>(m.vertices[v]) + " is not finite");
    p[i] = m.vertices[v];
  }
  return cell_quality<Dim>(p);
}

template <int Dim>
std::vector<CellQuality> cell_qualities(const SimplexMesh<Dim>& m) {
  std::vector<CellQuality> out;
  out.reserve(m.cells.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c) out.push_back(cell_quality(m, c));
  return out;
}

std::size_t Histogram::total() const {
  std::size_t t = below + above + nan;
  for (auto c : counts) t += c;
  return t;
}

Histogram histogram(std::span<const double> values, std::vector<double> edges) {
  if (edges.size() < 2)
    throw ParameterError("a histogram needs at least 2 bin edges, got " +
                         std::to_string(edges.size()));
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!std::isfinite(edges[i]))
      throw ParameterError("histogram bin edge " + std::to_string(i) + " is not finite");
    if (i > 0 && !(edges[i] > edges[i - 1]))
      throw ParameterError("histogram bin edges must increase strictly: edge " + std::to_string(i) +
                           " (" + std::to_string(edges[i]) + ") <= edge " + std::to_string(i - 1) +
                           " (" + std::to_string(edges[i - 1]) + ")");
  }
  Histogram h;
  h.counts.assign(edges.size() - 1, 0);
  for (double v : values) {
    if (std::isnan(v))
      ++h.nan;
    else if (v < edges.front())
      ++h.below;
    else if (v > edges.back())
      ++h.above;
    else if (v == edges.back())
      ++h.counts.back();
    else
      ++h.counts[std::upper_bound(edges.begin(), edges.end(), v) - edges.begin() - 1];
  }
  h.edges = std::move(edges);
  return h;
}

std::vector<double> uniform_edges(double w, double hi) {
  if (!(w > 0) || !std::isfinite(w) || !(hi > 0) || !std::isfinite(hi))
    throw ParameterError(
        "uniform histogram bins need a positive finite width and upper end, got "
        "width " +
        std::to_string(w) + " and upper end " + std::to_string(hi));
  const double n = std::ceil(hi / w - 1e-9);
  if (n > 1e6) throw ParameterError("too many histogram bins: " + std::to_string(n));
  std::vector<double> edges;
  const auto bins = std::max<std::size_t>(1, static_cast<std::size_t>(n));
  for (std::size_t i = 0; i <= bins; ++i) edges.push_back(static_cast<double>(i) * w);
  edges.back() = std::max(edges.back(), hi);  // rounding must not leave hi outside
  return edges;
}

template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& m, const QualityParams& params) {
  return quality_report(m, params, {});
}

template <int Dim>
QualityReport quality_report(const SimplexMesh<Dim>& m, const QualityParams& params,
                             const std::function<void(std::size_t, const CellQuality&)>& each) {
  if (!(params.angle_bin_width > 0) || !(params.angle_bin_width <= 180))
    throw ParameterError("angle_bin_width must be in (0, 180] degrees, got " +
                         std::to_string(params.angle_bin_width));
  QualityReport r;
  r.dim = Dim;
  r.vertices = m.vertices.size();
  r.cells = m.cells.size();
  std::vector<double> min_angles;
  min_angles.reserve(m.cells.size());
  double sum_min = 0, sum_rr = 0;
  // Blocks of cells: their qualities computed in parallel (each cell on its own), then taken in
  // cell order on this thread (the callback, the sums and the extremes: the serial result; so
  // `each` is called in cell order on the calling thread).
  constexpr std::size_t kBlock = 1 << 16;
  std::vector<CellQuality> block(std::min(kBlock, m.cells.size()));
  for (std::size_t b0 = 0; b0 < m.cells.size(); b0 += kBlock) {
    const std::size_t nb = std::min(kBlock, m.cells.size() - b0);
    parallel::for_chunks(nb, 1024, [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) block[i] = cell_quality(m, b0 + i);
    });
    for (std::size_t i = 0; i < nb; ++i) {
      const std::size_t c = b0 + i;
      const CellQuality& q = block[i];
      if (each) each(c, q);
      if (q.orientation == 0) ++r.degenerate;
      if (q.orientation < 0) ++r.inverted;
      if (c == 0 || q.min_angle < r.min_angle) {
        r.min_angle = q.min_angle;
        r.worst_cell = c;
      }
      r.max_angle = std::max(r.max_angle, q.max_angle);
      r.min_radius_ratio = c == 0 ? q.radius_ratio : std::min(r.min_radius_ratio, q.radius_ratio);
      r.max_aspect_ratio = std::max(r.max_aspect_ratio, q.aspect_ratio);
      r.max_radius_edge_ratio = std::max(r.max_radius_edge_ratio, q.radius_edge_ratio);
      sum_min += q.min_angle;
      sum_rr += q.radius_ratio;
      min_angles.push_back(q.min_angle);
    }
  }
  if (!m.cells.empty()) {
    r.mean_min_angle = sum_min / static_cast<double>(m.cells.size());
    r.mean_radius_ratio = sum_rr / static_cast<double>(m.cells.size());
  }
  r.min_angle_histogram =
      histogram(min_angles, uniform_edges(params.angle_bin_width, kBestMinAngle<Dim>));
  return r;
}

template CellQuality cell_quality<2>(const std::array<Vec<2>, 3>&);
template CellQuality cell_quality<3>(const std::array<Vec<3>, 4>&);
template CellQuality cell_quality<2>(const SimplexMesh<2>&, std::size_t);
template CellQuality cell_quality<3>(const SimplexMesh<3>&, std::size_t);
template std::vector<CellQuality> cell_qualities<2>(const SimplexMesh<2>&);
template std::vector<CellQuality> cell_qualities<3>(const SimplexMesh<3>&);
template QualityReport quality_report<2>(const SimplexMesh<2>&, const QualityParams&);
template QualityReport quality_report<3>(const SimplexMesh<3>&, const QualityParams&);
template QualityReport quality_report<2>(
    const SimplexMesh<2>&, const QualityParams&,
    const std::function<void(std::size_t, const CellQuality&)>&);
template QualityReport quality_report<3>(
    const SimplexMesh<3>&, const QualityParams&,
    const std::function<void(std::size_t, const CellQuality&)>&);

}  // namespace treemesh::mesh
