// Isosurface stuffing (stuffing/stuffing.h) on uniform and graded BCC lattices: spheres, tori and
// random blobs must give conforming meshes with a closed, consistently oriented boundary
// (is_conforming), the expected topology (Euler characteristic of the boundary), a volume close
// to the shape's, and every dihedral angle inside the preset's proven range. Stress tests with
// arbitrary cutting functions (random signs, cut fractions at the warp thresholds) check the
// range where it is hardest to hold.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/geometry/tet_boundary.h"
#include "treemesh/lattice/bcc_lattice.h"
#include "treemesh/stuffing/stuffing.h"
#include "treemesh/tree/balance.h"

namespace treemesh::stuffing {
namespace {

using tree::Octree;

/// A uniform octree of depth d over the unit cube.
Octree uniform_tree(int d) {
  auto t = Octree::build(std::vector<Vec<3>>{}, {0, 0, 0}, 1.0, {.capacity = 1, .max_depth = d});
  std::vector<tree::NodeId> stack{t.root()};
  while (!stack.empty()) {
    const auto n = stack.back();
    stack.pop_back();
    if (t.node(n).level >= d) continue;
    const auto first = t.split(n);
    for (int s = 0; s < 8; ++s) stack.push_back(first + s);
  }
  return t;
}

/// An octree at depth d in a band of +-2 finest cells around the zero set of `sdf` (a signed
/// distance, negative inside), coarser elsewhere, face+edge balanced.
template <class Sdf>
Octree band_tree(int d, Sdf sdf) {
  auto t = Octree::build(std::vector<Vec<3>>{}, {0, 0, 0}, 1.0, {.capacity = 1, .max_depth = d});
  const double hf = std::ldexp(1.0, -d);
  std::vector<tree::NodeId> stack{t.root()};
  while (!stack.empty()) {
    const auto n = stack.back();
    stack.pop_back();
    if (t.node(n).level >= d) continue;
    const Box<3> b = t.cell(n);
    const Vec<3> c{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1]), 0.5 * (b.lo[2] + b.hi[2])};
    const double h = b.hi[0] - b.lo[0];
    if (std::abs(sdf(c)) > 0.5 * std::sqrt(3.0) * h + 3 * hf) continue;
    const auto first = t.split(n);
    for (int s = 0; s < 8; ++s) stack.push_back(first + s);
  }
  tree::balance(t, {.kind = tree::BalanceKind::face_edge});
  return t;
}

struct Result {
  mesh::TetMesh m;
  StuffingStats st;
  double min_dihedral = 180, max_dihedral = 0, volume = 0;
  long euler = 0;
};

Result run(const Octree& t, const Field& f, const Preset& preset = kMinDihedralSafe) {
  const auto lat = lattice::graded_bcc_lattice(t);
  const double unit = 0.5 * t.side(t.depth());
  Result r;
  StuffingParams p;
  p.preset = preset;
  r.m = stuff(lat, t.cell(t.root()).lo, unit, f, p, &r.st);
  for (const auto& c : r.m.cells) {
    const auto a = mesh::dihedral_angles(r.m.vertices[c[0]], r.m.vertices[c[1]],
                                         r.m.vertices[c[2]], r.m.vertices[c[3]]);
    r.min_dihedral = std::min(r.min_dihedral, *std::min_element(a.begin(), a.end()));
    r.max_dihedral = std::max(r.max_dihedral, *std::max_element(a.begin(), a.end()));
    const auto q = mesh::cell_quality<3>({r.m.vertices[c[0]], r.m.vertices[c[1]],
                                          r.m.vertices[c[2]], r.m.vertices[c[3]]});
    r.volume += q.measure;
  }
  // Euler characteristic of the boundary surface: V - E + F.
  std::set<std::uint32_t> bv;
  std::set<std::pair<std::uint32_t, std::uint32_t>> be;
  for (const auto& f3 : r.m.boundary)
    for (int i = 0; i < 3; ++i) {
      bv.insert(f3[i]);
      be.insert(std::minmax(f3[i], f3[(i + 1) % 3]));
    }
  r.euler = long(bv.size()) - long(be.size()) + long(r.m.boundary.size());
  return r;
}

void expect_valid(const Result& r, const Preset& preset) {
  const auto conf = mesh::is_conforming(r.m);
  EXPECT_TRUE(conf.ok) << conf.message;
  EXPECT_GT(r.m.cells.size(), 0u);
  EXPECT_GE(r.min_dihedral, preset.min_dihedral - 1e-6);
  EXPECT_LE(r.max_dihedral, preset.max_dihedral + 1e-6);
}

TEST(Stuffing, spheres_on_uniform_lattices) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> off(-0.03, 0.03);
  for (int d : {3, 4, 5}) {
    for (int k = 0; k < 3; ++k) {
      const Vec<3> c{0.5 + off(rng), 0.5 + off(rng), 0.5 + off(rng)};
      const double R = 0.3;
      Field f;
      f.value = [&](const Vec<3>& p) {
        return R - std::sqrt((p[0] - c[0]) * (p[0] - c[0]) + (p[1] - c[1]) * (p[1] - c[1]) +
                             (p[2] - c[2]) * (p[2] - c[2]));
      };
      SCOPED_TRACE("depth " + std::to_string(d) + " sphere " + std::to_string(k));
      const Result r = run(uniform_tree(d), f);
      expect_valid(r, kMinDihedralSafe);
      EXPECT_EQ(r.euler, 2);
      const double exact = 4.0 / 3.0 * M_PI * R * R * R;
      EXPECT_NEAR(r.volume, exact, (d == 3 ? 0.15 : 0.05) * exact);
    }
  }
}

TEST(Stuffing, torus_has_euler_characteristic_zero) {
  Field f;
  f.value = [](const Vec<3>& p) {
    const double x = p[0] - 0.5, y = p[1] - 0.5, z = p[2] - 0.5;
    const double q = std::sqrt(x * x + y * y) - 0.25;
    return 0.1 - std::sqrt(q * q + z * z);
  };
  const Result r = run(uniform_tree(5), f);
  expect_valid(r, kMinDihedralSafe);
  EXPECT_EQ(r.euler, 0);
  const double exact = 2 * M_PI * M_PI * 0.25 * 0.1 * 0.1;
  EXPECT_NEAR(r.volume, exact, 0.05 * exact);
}

TEST(Stuffing, graded_lattice_keeps_the_uniform_bound) {
  const auto sdf = [](const Vec<3>& p) {
    return std::sqrt((p[0] - 0.47) * (p[0] - 0.47) + (p[1] - 0.52) * (p[1] - 0.52) +
                     (p[2] - 0.5) * (p[2] - 0.5)) - 0.31;
  };
  for (int d : {5, 6}) {
    SCOPED_TRACE("depth " + std::to_string(d));
    const Octree t = band_tree(d, sdf);
    Field f;
    f.value = [&](const Vec<3>& p) { return -sdf(p); };
    const Result r = run(t, f);
    expect_valid(r, kMinDihedralSafe);
    EXPECT_EQ(r.euler, 2);
    const double exact = 4.0 / 3.0 * M_PI * 0.31 * 0.31 * 0.31;
    EXPECT_NEAR(r.volume, exact, 0.03 * exact);
    // Graded: fewer tets than the uniform lattice of the same depth would give.
    EXPECT_LT(t.leaf_count(), std::size_t(1) << (3 * d));
  }
}

TEST(Stuffing, every_preset_holds_its_range_on_random_cutting_functions) {
  // The bound holds for any cutting function: random signs per vertex (some exact zeros) and
  // cut fractions placed at or near the warp thresholds, as the spec's stress suites do.
  for (const Preset& preset : {kMinDihedralSafe, kMaxDihedralSafe, kMinDihedralUnsafe, kMaxDihedralUnsafe}) {
    double lo = 180, hi = 0;
    for (unsigned seed = 1; seed <= 6; ++seed) {
      std::mt19937_64 rng(seed * 7919 + preset.alpha_short * 1e5);
      std::map<std::array<double, 3>, double> values;
      std::uniform_real_distribution<double> u(0, 1);
      const Octree t = uniform_tree(4);
      const auto lat = lattice::graded_bcc_lattice(t);
      const double h = t.side(4);
      for (const auto& p : lat.vertices) {
        const double x = u(rng);
        // The outermost cells (whose half pyramids are not BCC tets) stay outside.
        double edge = 1;
        for (int a = 0; a < 3; ++a) edge = std::min({edge, p[a], 1 - p[a]});
        values[{p[0], p[1], p[2]}] = edge <= 0.5 * h ? -1.0 : x < 0.05 ? 0.0 : (x < 0.55 ? 1.0 : -1.0);
      }
      const double al = preset.alpha_long, as = preset.alpha_short;
      const double choices[] = {al, as, 1 - al, 1 - as, al - 1e-7, as - 1e-7, al + 1e-7, as + 1e-7,
                                1 - al + 1e-7, 1 - as + 1e-7, 1e-9, 1 - 1e-9, 0.5};
      Field f;
      f.value = [&](const Vec<3>& p) { return values.at({p[0], p[1], p[2]}); };
      // stuff() calls the field from several threads at once (stuffing.h): the cut is a hash of
      // the edge's ends, not a shared generator (a data race UBSan caught in the sanitizer stage).
      f.cut = [&, seed](const Vec<3>& in, const Vec<3>& out) {
        std::uint64_t h = seed * 0x9E3779B97F4A7C15ull;
        for (const Vec<3>* q : {&in, &out})
          for (double x : *q) {
            h ^= std::bit_cast<std::uint64_t>(x) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
            h = (h ^ (h >> 31)) * 0xBF58476D1CE4E5B9ull;
          }
        h ^= h >> 29;
        const auto k = h % 16;
        return k < 13 ? choices[k] : (static_cast<double>(h >> 11) + 0.5) * 0x1p-53;
      };
      StuffingParams p;
      p.preset = preset;
      StuffingStats st;
      const mesh::TetMesh m = stuff(lat, {0, 0, 0}, 0.5 * t.side(4), f, p, &st);
      for (const auto& c : m.cells) {
        const auto a = mesh::dihedral_angles(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]],
                                             m.vertices[c[3]]);
        lo = std::min(lo, *std::min_element(a.begin(), a.end()));
        hi = std::max(hi, *std::max_element(a.begin(), a.end()));
        const auto q = mesh::cell_quality<3>({m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]],
                                              m.vertices[c[3]]});
        ASSERT_EQ(q.orientation, 1) << preset.name;
      }
    }
    SCOPED_TRACE(preset.name);
    RecordProperty(std::string(preset.name) + "_range", std::to_string(lo) + " " + std::to_string(hi));
    std::printf("  %s: measured [%.4f, %.4f], proven [%.4f, %.4f]\n", preset.name, lo, hi,
                preset.min_dihedral, preset.max_dihedral);
    EXPECT_GE(lo, preset.min_dihedral - 1e-6);
    EXPECT_LE(hi, preset.max_dihedral + 1e-6);
  }
}

/// A random shape of disjoint spheres and tori (random centres, radii, axes), each at least
/// `gap` from the others and from the unit cube's faces, resolved by at least four cells of
/// side h (radius, tube radius, hole): what stuffing's topology and volume guarantees need.
struct RandomShape {
  struct Part {
    bool torus;
    Vec<3> c, axis;  // axis: the torus's (unit)
    double R, r;     // sphere: radius R; torus: R to the tube's centre, tube radius r
  };
  std::vector<Part> parts;
  /// Signed distance to the part, negative inside (exact for spheres and tori).
  static double distance(const Part& q, const Vec<3>& p) {
    const Vec<3> d{p[0] - q.c[0], p[1] - q.c[1], p[2] - q.c[2]};
    if (!q.torus) return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - q.R;
    const double z = d[0] * q.axis[0] + d[1] * q.axis[1] + d[2] * q.axis[2];
    const double rho = std::sqrt(std::max(0.0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - z * z));
    return std::sqrt((rho - q.R) * (rho - q.R) + z * z) - q.r;
  }
  /// The union's signed distance (exact outside, a bound inside: parts are disjoint).
  double operator()(const Vec<3>& p) const {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& q : parts) d = std::min(d, distance(q, p));
    return d;
  }
  double volume() const {
    double v = 0;
    for (const auto& q : parts)
      v += q.torus ? 2 * M_PI * M_PI * q.R * q.r * q.r : 4.0 / 3.0 * M_PI * q.R * q.R * q.R;
    return v;
  }
  /// V - E + F of the boundary: 2 a sphere, 0 a torus.
  long euler() const {
    long e = 0;
    for (const auto& q : parts) e += q.torus ? 0 : 2;
    return e;
  }
  static RandomShape draw(std::mt19937_64& rng, double h) {
    std::uniform_real_distribution<double> u(0, 1);
    const double gap = 3 * h;
    RandomShape s;
    const int want = 1 + static_cast<int>(rng() % 3);
    for (int tries = 0; tries < 200 && static_cast<int>(s.parts.size()) < want; ++tries) {
      Part q;
      q.torus = rng() % 3 == 0;
      if (q.torus) {
        q.r = (4 + 3 * u(rng)) * h;
        q.R = q.r + (4 + 6 * u(rng)) * h;
        const double phi = 2 * M_PI * u(rng), ct = 2 * u(rng) - 1, st = std::sqrt(1 - ct * ct);
        q.axis = {st * std::cos(phi), st * std::sin(phi), ct};
      } else {
        q.R = (4 + 8 * u(rng)) * h;
        q.r = 0;
      }
      const double extent = q.torus ? q.R + q.r : q.R;
      for (int a = 0; a < 3; ++a) q.c[a] = extent + gap + u(rng) * (1 - 2 * (extent + gap));
      if (extent + gap > 0.5) continue;
      bool apart = true;  // bounding spheres apart by the gap
      for (const auto& o : s.parts) {
        const double oe = o.torus ? o.R + o.r : o.R;
        double dd = 0;
        for (int a = 0; a < 3; ++a) dd += (q.c[a] - o.c[a]) * (q.c[a] - o.c[a]);
        apart = apart && std::sqrt(dd) > extent + oe + gap;
      }
      if (apart) s.parts.push_back(q);
    }
    return s;
  }
};

TEST(Stuffing, random_spheres_and_tori_hold_every_guarantee) {
  // Random shapes (24; 200 with TREEMESH_SLOW=1, the ctest label slow), uniform and graded
  // lattices, the four presets in turn: a conforming mesh with a closed boundary of the shape's
  // topology, its boundary vertices on the zero set, every dihedral angle in the preset's proven
  // range, and the volume within 6% of the shape's.
  const Preset presets[] = {kMinDihedralSafe, kMaxDihedralSafe, kMinDihedralUnsafe,
                            kMaxDihedralUnsafe};
  const char* slow = std::getenv("TREEMESH_SLOW");
  const int shapes = slow && std::string(slow) == "1" ? 200 : 24;
  std::mt19937_64 rng(2026);
  int graded = 0, tori = 0;
  for (int k = 0; k < shapes; ++k) {
    const bool uniform = k % 4 == 0;
    const int d = uniform ? 5 : 6;
    const double h = std::ldexp(1.0, -d);
    const RandomShape shape = RandomShape::draw(rng, h);
    const Preset& preset = presets[k % 4];
    SCOPED_TRACE("shape " + std::to_string(k) + " (" + std::to_string(shape.parts.size()) +
                 " parts, " + (uniform ? "uniform" : "graded") + ", " + preset.name + ")");
    ASSERT_FALSE(shape.parts.empty());
    for (const auto& q : shape.parts) tori += q.torus;
    const Octree t =
        uniform ? uniform_tree(d) : band_tree(d, [&](const Vec<3>& p) { return shape(p); });
    graded += !uniform;
    Field f;
    f.value = [&](const Vec<3>& p) { return -shape(p); };
    const Result r = run(t, f, preset);
    expect_valid(r, preset);
    EXPECT_EQ(r.euler, shape.euler());
    EXPECT_NEAR(r.volume, shape.volume(), 0.06 * shape.volume());
    double worst = 0;
    for (const auto& f3 : r.m.boundary)
      for (auto v : f3) worst = std::max(worst, std::abs(shape(r.m.vertices[v])));
    EXPECT_LE(worst, 1e-9);
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_EQ(graded, shapes - (shapes + 3) / 4);
  EXPECT_GT(tori, shapes / 10);
}

/// band_tree with the band's depth a function of the place: finest(c) in [1, d] at a cell
/// centre c, so the surface crosses level transitions (graded tets) wherever finest changes.
template <class Sdf, class Finest>
Octree varying_band_tree(int d, Sdf sdf, Finest finest) {
  auto t = Octree::build(std::vector<Vec<3>>{}, {0, 0, 0}, 1.0, {.capacity = 1, .max_depth = d});
  std::vector<tree::NodeId> stack{t.root()};
  while (!stack.empty()) {
    const auto n = stack.back();
    stack.pop_back();
    const Box<3> b = t.cell(n);
    const Vec<3> c{0.5 * (b.lo[0] + b.hi[0]), 0.5 * (b.lo[1] + b.hi[1]), 0.5 * (b.lo[2] + b.hi[2])};
    const int here = finest(c);
    if (t.node(n).level >= here) continue;
    const double h = b.hi[0] - b.lo[0];
    if (std::abs(sdf(c)) > 0.5 * std::sqrt(3.0) * h + 3 * std::ldexp(1.0, -here)) continue;
    const auto first = t.split(n);
    for (int s = 0; s < 8; ++s) stack.push_back(first + s);
  }
  tree::balance(t, {.kind = tree::BalanceKind::face_edge});
  return t;
}

TEST(Stuffing, graded_surface_crossing_level_changes_gives_a_valid_mesh) {
  // The surface crosses graded tets where the band's level changes (one or two levels, across
  // planes and a ball): with graded_surface the mesh is conforming with a closed boundary of
  // the shape's topology, every tet positive, boundary vertices on the zero set, and the volume
  // within 5% of the shape's (10% with two levels). Without it the same lattice is refused.
  std::mt19937_64 rng(77);
  int steiner = 0, refused = 0, crossed = 0;
  long below = 0, all = 0;
  double worst_min = 180, worst_max = 0;
  for (int k = 0; k < 12; ++k) {
    const RandomShape shape = RandomShape::draw(rng, std::ldexp(1.0, -6));
    const int d = 6, jump = k % 3 == 2 ? 2 : 1;
    const double cut = 0.35 + 0.3 * std::uniform_real_distribution<double>(0, 1)(rng);
    const int axis = k % 3;
    auto finest = [&](const Vec<3>& c) {
      if (k % 4 == 3) {  // a finer ball
        const double r = std::hypot(c[0] - cut, c[1] - 0.5, c[2] - 0.5);
        return r < 0.2 ? d : d - jump;
      }
      return c[axis] < cut ? d : d - jump;
    };
    SCOPED_TRACE("shape " + std::to_string(k) + " (" + std::to_string(shape.parts.size()) +
                 " parts, levels " + std::to_string(d - jump) + ".." + std::to_string(d) + ")");
    const Octree t = varying_band_tree(
        d, [&](const Vec<3>& p) { return shape(p); }, finest);
    Field f;
    f.value = [&](const Vec<3>& p) { return -shape(p); };
    const auto lat = lattice::graded_bcc_lattice(t);
    const double unit = 0.5 * t.side(t.depth());
    StuffingParams p;
    p.graded_surface = true;
    StuffingStats st;
    const mesh::TetMesh m = stuff(lat, t.cell(t.root()).lo, unit, f, p, &st);
    const auto conf = mesh::is_conforming(m);
    ASSERT_TRUE(conf.ok) << conf.message;
    double volume = 0;
    for (const auto& c : m.cells) {
      const double v6 =
          mesh::volume6(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]);
      EXPECT_GT(v6, 0);
      volume += v6 / 6;
      const auto a = mesh::dihedral_angles(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]],
                                           m.vertices[c[3]]);
      worst_min = std::min(worst_min, *std::min_element(a.begin(), a.end()));
      below += *std::min_element(a.begin(), a.end()) < kMinDihedralSafe.min_dihedral;
      ++all;
      worst_max = std::max(worst_max, *std::max_element(a.begin(), a.end()));
    }
    // Parts a few finest cells wide lose more volume on the coarser side.
    EXPECT_NEAR(volume, shape.volume(), (jump == 2 ? 0.1 : 0.05) * shape.volume());
    std::set<std::uint32_t> bv;
    std::set<std::pair<std::uint32_t, std::uint32_t>> be;
    double off = 0;
    for (const auto& f3 : m.boundary)
      for (int i = 0; i < 3; ++i) {
        bv.insert(f3[i]);
        be.insert(std::minmax(f3[i], f3[(i + 1) % 3]));
        off = std::max(off, std::abs(shape(m.vertices[f3[i]])));
      }
    EXPECT_EQ(long(bv.size()) - long(be.size()) + long(m.boundary.size()), shape.euler());
    EXPECT_LE(off, 1e-9);
    crossed += st.graded_cut_tets > 0;
    steiner += static_cast<int>(st.steiner_points);
    refused += static_cast<int>(st.warps_refused);
    if (st.graded_cut_tets > 0) {
      EXPECT_THROW(stuff(lat, t.cell(t.root()).lo, unit, f), InputError);
    }
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GE(crossed, 8);
  std::printf(
      "graded surface: %d of 12 shapes cross graded tets, %d Steiner points, %d warps "
      "refused, dihedral angles [%.2f, %.2f], %ld of %ld tets below the preset's minimum\n",
      crossed, steiner, refused, worst_min, worst_max, below, all);
}

TEST(Stuffing, errors) {
  const Octree t = uniform_tree(2);
  const auto lat = lattice::graded_bcc_lattice(t);
  Field nan;
  nan.value = [](const Vec<3>&) { return std::nan(""); };
  EXPECT_THROW(stuff(lat, {0, 0, 0}, 0.125, nan), InputError);
  EXPECT_THROW(stuff(lat, {0, 0, 0}, 0.125, Field{}), ParameterError);
  // A surface through a graded (coarse) part of the lattice.
  std::vector<Vec<3>> pts{{0.01, 0.01, 0.01}, {0.011, 0.012, 0.013}, {1, 1, 1}};
  auto g = Octree::build(pts, {.capacity = 1, .max_depth = 6});
  tree::balance(g, {.kind = tree::BalanceKind::face_edge});
  Field plane;
  plane.value = [](const Vec<3>& p) { return 0.61 - p[0]; };
  EXPECT_THROW(stuff(lattice::graded_bcc_lattice(g), {0, 0, 0}, 0.5 * g.side(g.depth()), plane),
               InputError);
}

}  // namespace
}  // namespace treemesh::stuffing
