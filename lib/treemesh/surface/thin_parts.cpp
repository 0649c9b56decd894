// Thin walls and narrow gaps of the input surface (thin_parts.h): rays along each triangle's
// normal line from seven samples, sub-triangles where only some are thin, then an AABB tree
// over the thin (sub-)triangles for box queries.
#include "treemesh/surface/thin_parts.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "treemesh/core/parallel.h"
#include "treemesh/surface/detail/plain_triangle_tree.h"

namespace treemesh::mesh {

namespace {
using K = detail::PlainKernel;
using Triangles = detail::PlainTriangles;
using Tree = detail::PlainTriangleTree;
const auto pt = detail::plain_point;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kSamples = 7;
constexpr int kMaxSubdivision = 8;  // 4^8 sub-triangles at most per input triangle

Vec<3> mix(const Vec<3>& a, const Vec<3>& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
double dist(const Vec<3>& a, const Vec<3>& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

/// A thin piece: a triangle (or part of one) and its thickness.
struct Piece {
  Vec<3> a, b, c;
  double thickness;
  Vec<3> thinnest_at;
};

/// The pieces of one input triangle (normal n, unit) thinner than D.
class Analyser {
 public:
  Analyser(const SurfaceIndex& index, const std::vector<Vec<3>>& normals, double D)
      : index_(index), normals_(normals), D_(D) {}

  void triangle(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& n, int depth,
                std::vector<Piece>& out) const {
    const Vec<3> g{(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
    // The centroid, and the points 1/2 and 7/8 of the way from it to each corner (a needle's
    // tip or a wedge's edge is thin only near its corners).
    const Vec<3> samples[kSamples] = {g,
                                      mix(g, a, 0.5),
                                      mix(g, b, 0.5),
                                      mix(g, c, 0.5),
                                      mix(g, a, 0.875),
                                      mix(g, b, 0.875),
                                      mix(g, c, 0.875)};
    double lo = kInf, hi = 0;
    Vec<3> at = g;
    int thin = 0;
    for (const auto& p : samples) {
      const double t = thickness(p, n);
      if (t < D_) ++thin;
      if (t < lo) lo = t, at = p;
      hi = std::max(hi, t);
    }
    if (thin == 0) return;
    const double size = std::max({dist(a, b), dist(b, c), dist(c, a)});
    if (thin == kSamples) {
      out.push_back({a, b, c, hi, at});  // a wall: thin all over
      return;
    }
    if (size <= D_ || depth >= kMaxSubdivision) {
      out.push_back({a, b, c, lo, at});  // small and partly thin: its thinnest sample
      return;
    }
    const Vec<3> ab = mix(a, b, 0.5), bc = mix(b, c, 0.5), ca = mix(c, a, 0.5);
    triangle(a, ab, ca, n, depth + 1, out);
    triangle(ab, b, bc, n, depth + 1, out);
    triangle(ca, bc, c, n, depth + 1, out);
    triangle(ab, bc, ca, n, depth + 1, out);
  }

 private:
  /// The distance from p along its normal line, both ways, to a part of the surface facing it
  /// (normal more than kFacing degrees from n: the other side of a wall or gap, or of a wedge
  /// sharper than 180 - kFacing; the other face of a 90-degree crease is not thin there).
  /// +inf beyond D.
  double thickness(const Vec<3>& p, const Vec<3>& n) const {
    // Start a little off the triangle, so that it does not meet itself.
    const double eps = 1e-6 * D_;
    const double facing = std::cos(kFacing * M_PI / 180);
    const auto faces = [&](std::size_t t) {
      const Vec<3>& m = normals_[t];
      return n[0] * m[0] + n[1] * m[1] + n[2] * m[2] < facing;
    };
    double best = kInf;
    for (double dir : {1.0, -1.0}) {
      Vec<3> from, to;
      for (int k = 0; k < 3; ++k) from[k] = p[k] + dir * eps * n[k], to[k] = p[k] + dir * D_ * n[k];
      best = std::min(best, index_.nearest_hit(from, to, faces) + eps);
    }
    return best;
  }
  static constexpr double kFacing = 120;
  const SurfaceIndex& index_;
  const std::vector<Vec<3>>& normals_;
  double D_;
};
}  // namespace

struct ThinParts::Impl {
  Triangles triangles;            ///< the thin pieces
  std::vector<double> thickness;  ///< per piece
  Tree tree;
  std::size_t input_triangles = 0;  ///< input triangles with a thin piece
  double thinnest = kInf;
  Vec<3> thinnest_at{0, 0, 0};
};

ThinParts::~ThinParts() = default;

ThinParts::ThinParts(const TriangleSurface& s, const SurfaceIndex& index, double max_distance)
    : impl_(std::make_unique<Impl>()) {
  const std::size_t n = s.triangles.size();
  // Unit normals (zero for a degenerate triangle: it faces nothing).
  std::vector<Vec<3>> normals(n, Vec<3>{0, 0, 0});
  for (std::size_t t = 0; t < n; ++t) {
    const auto& tri = s.triangles[t];
    const Vec<3>&a = s.vertices[tri[0]], &b = s.vertices[tri[1]], &c = s.vertices[tri[2]];
    const Vec<3> u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    Vec<3> x{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    if (len > 0) normals[t] = {x[0] / len, x[1] / len, x[2] / len};
  }
  const Analyser analyser(index, normals, max_distance);
  constexpr std::size_t kGrain = 256;
  std::vector<std::vector<Piece>> chunks(parallel::chunk_count(n, kGrain));
  std::vector<std::size_t> touched(chunks.size(), 0);
  parallel::for_chunks(n, kGrain, [&](std::size_t begin, std::size_t end) {
    auto& out = chunks[begin / kGrain];
    for (std::size_t t = begin; t < end; ++t) {
      const auto& tri = s.triangles[t];
      const Vec<3>&a = s.vertices[tri[0]], &b = s.vertices[tri[1]], &c = s.vertices[tri[2]];
      const Vec<3>& nrm = normals[t];
      if (nrm[0] == 0 && nrm[1] == 0 && nrm[2] == 0) continue;  // degenerate: no normal line
      const std::size_t before = out.size();
      analyser.triangle(a, b, c, nrm, 0, out);
      touched[begin / kGrain] += out.size() > before;
    }
  });
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    impl_->input_triangles += touched[k];
    for (const auto& p : chunks[k]) {
      impl_->triangles.emplace_back(pt(p.a), pt(p.b), pt(p.c));
      impl_->thickness.push_back(p.thickness);
      if (p.thickness < impl_->thinnest)
        impl_->thinnest = p.thickness, impl_->thinnest_at = p.thinnest_at;
    }
  }
  if (!impl_->triangles.empty()) {
    impl_->tree.insert(impl_->triangles.begin(), impl_->triangles.end());
    impl_->tree.build();
  }
}

double ThinParts::thickness_in(const Box<3>& b) const {
  if (impl_->triangles.empty()) return kInf;
  std::vector<Tree::Primitive_id> hit;
  impl_->tree.all_intersected_primitives(detail::plain_box(b), std::back_inserter(hit));
  double best = kInf;
  for (const auto& id : hit)
    best =
        std::min(best, impl_->thickness[static_cast<std::size_t>(id - impl_->triangles.begin())]);
  return best;
}

std::size_t ThinParts::thin_triangles() const { return impl_->input_triangles; }
std::size_t ThinParts::thin_pieces() const { return impl_->triangles.size(); }
double ThinParts::thinnest() const { return impl_->thinnest; }
Vec<3> ThinParts::thinnest_at() const { return impl_->thinnest_at; }

}  // namespace treemesh::mesh
