// Element quality check/quality.h): the measures on the shapes whose values are known in closed
// form (equilateral, right isosceles, regular and corner tetrahedra, slivers), degenerate and
// inverted cells, invariance under scaling and vertex order, a check of the dihedral angles
// against an independent formula, histograms and the mesh report, and every error path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/check/quality.h"

namespace treemesh::mesh {
namespace {

constexpr double kTol = 1e-9;
const double kInf = std::numeric_limits<double>::infinity();

/// Expects `f` to throw E whose message contains every word.
template <class E, class F>
void expect_throw_with(F&& f, std::initializer_list<const char*> words) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const char* w : words) EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

/// The regular simplex of edge length 1, positively oriented.
template <int Dim>
std::array<Vec<Dim>, Dim + 1> regular_simplex() {
  if constexpr (Dim == 2) {
    return {Vec<2>{0, 0}, Vec<2>{1, 0}, Vec<2>{0.5, std::sqrt(3.0) / 2}};
  } else {
    const double s = 1.0 / (2.0 * std::sqrt(2.0));  // corners of a cube, edge sqrt(2) * 2s = 1
    return {Vec<3>{s, s, s}, Vec<3>{-s, s, -s}, Vec<3>{s, -s, -s}, Vec<3>{-s, -s, s}};
  }
}

template <int Dim>
SimplexMesh<Dim> mesh_of(const std::vector<std::array<Vec<Dim>, Dim + 1>>& cells) {
  SimplexMesh<Dim> m;
  for (const auto& c : cells) {
    typename SimplexMesh<Dim>::Cell ids;
    for (int i = 0; i <= Dim; ++i) {
      ids[i] = static_cast<std::uint32_t>(m.vertices.size());
      m.vertices.push_back(c[i]);
    }
    m.cells.push_back(ids);
    m.cell_region.push_back(0);
  }
  return m;
}

template <class T>
class QualityBothDims : public ::testing::Test {};
template <int D>
struct QualityDim {
  static constexpr int value = D;
};
using QualityDims = ::testing::Types<QualityDim<2>, QualityDim<3>>;
TYPED_TEST_SUITE(QualityBothDims, QualityDims);

TYPED_TEST(QualityBothDims, the_regular_simplex_scores_the_ideal_values) {
  constexpr int D = TypeParam::value;
  const auto p = regular_simplex<D>();
  const CellQuality q = cell_quality<D>(p);
  EXPECT_EQ(q.orientation, 1);
  EXPECT_NEAR(q.min_angle, kBestMinAngle<D>, kTol);
  EXPECT_NEAR(q.max_angle, kBestMinAngle<D>, kTol);
  EXPECT_NEAR(q.radius_ratio, 1.0, kTol);
  EXPECT_NEAR(q.aspect_ratio, 1.0, kTol);
  EXPECT_NEAR(q.radius_edge_ratio, D == 2 ? 1 / std::sqrt(3.0) : std::sqrt(6.0) / 4, kTol);
  EXPECT_NEAR(q.measure, D == 2 ? std::sqrt(3.0) / 4 : 1 / (6 * std::sqrt(2.0)), kTol);
}

TYPED_TEST(QualityBothDims, measures_ignore_scale_translation_and_vertex_order) {
  constexpr int D = TypeParam::value;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    std::array<Vec<D>, D + 1> p;
    for (auto& v : p)
      for (auto& x : v) x = u(rng);
    const CellQuality q = cell_quality<D>(p);
    if (q.degenerate()) continue;
    ASSERT_GE(q.radius_ratio, 0.0);
    ASSERT_LE(q.radius_ratio, 1.0);
    ASSERT_GE(q.aspect_ratio, 1.0);
    ASSERT_LE(q.min_angle, kBestMinAngle<D>);
    ASSERT_LE(q.min_angle, q.max_angle);
    // Scaled by 1000, moved, and with two vertices swapped (which flips the orientation).
    auto r = p;
    for (auto& v : r)
      for (auto& x : v) x = 1000 * x + 12.5;
    std::swap(r[0], r[1]);
    const CellQuality s = cell_quality<D>(r);
    EXPECT_EQ(s.orientation, -q.orientation);
    EXPECT_NEAR(s.min_angle, q.min_angle, 1e-7);
    EXPECT_NEAR(s.max_angle, q.max_angle, 1e-7);
    EXPECT_NEAR(s.radius_ratio, q.radius_ratio, 1e-9 * std::max(1.0, q.radius_ratio));
    EXPECT_NEAR(s.aspect_ratio / q.aspect_ratio, 1.0, 1e-9);
    EXPECT_NEAR(s.radius_edge_ratio / q.radius_edge_ratio, 1.0, 1e-9);
    EXPECT_NEAR(s.measure, -1e3 * (D == 2 ? 1e3 : 1e6) * q.measure,
                1e-6 * std::abs(s.measure));
  }
}

TYPED_TEST(QualityBothDims, a_degenerate_simplex_gets_the_degenerate_values) {
  constexpr int D = TypeParam::value;
  std::array<Vec<D>, D + 1> p{};
  // All corners on the line x = y (= z): collinear and coplanar.
  for (int i = 0; i <= D; ++i)
    for (int a = 0; a < D; ++a) p[i][a] = 0.1 * (i * i + 1);
  const CellQuality q = cell_quality<D>(p);
  EXPECT_TRUE(q.degenerate());
  EXPECT_EQ(q.min_angle, 0.0);
  EXPECT_EQ(q.max_angle, 180.0);
  EXPECT_EQ(q.radius_ratio, 0.0);
  EXPECT_EQ(q.aspect_ratio, kInf);
  EXPECT_EQ(q.radius_edge_ratio, kInf);
  // Coincident corners too.
  std::array<Vec<D>, D + 1> same{};
  EXPECT_TRUE(cell_quality<D>(same).degenerate());
  EXPECT_EQ(cell_quality<D>(same).max_angle, 180.0);
}

TYPED_TEST(QualityBothDims, the_report_counts_degenerate_and_inverted_cells_and_finds_the_worst) {
  constexpr int D = TypeParam::value;
  auto good = regular_simplex<D>();
  auto inverted = good;
  std::swap(inverted[0], inverted[1]);
  auto flat = good;
  flat[D] = flat[0];  // a repeated corner
  auto thin = good;
  for (auto& x : thin[D]) x *= 0.2;  // pulled towards the origin: smaller angles
  const auto m = mesh_of<D>({good, inverted, thin, flat, good});
  const QualityReport r = quality_report(m);
  EXPECT_EQ(r.dim, D);
  EXPECT_EQ(r.cells, 5u);
  EXPECT_EQ(r.vertices, 5u * (D + 1));
  EXPECT_EQ(r.degenerate, 1u);
  EXPECT_EQ(r.inverted, 1u);
  EXPECT_EQ(r.worst_cell, 3u);
  EXPECT_EQ(r.min_angle, 0.0);
  EXPECT_EQ(r.max_angle, 180.0);
  EXPECT_EQ(r.min_radius_ratio, 0.0);
  EXPECT_EQ(r.max_aspect_ratio, kInf);
  const double thin_min = cell_quality<D>(thin).min_angle;
  EXPECT_NEAR(r.mean_min_angle, (3 * kBestMinAngle<D> + thin_min) / 5, 1e-9);
  // Histogram: bins of 5 degrees up to 60 (2D) / 75 (3D); every cell counted once.
  const Histogram& h = r.min_angle_histogram;
  ASSERT_EQ(h.counts.size(), D == 2 ? 12u : 15u);
  EXPECT_EQ(h.edges.front(), 0.0);
  EXPECT_EQ(h.edges.back(), D == 2 ? 60.0 : 75.0);
  EXPECT_EQ(h.total(), 5u);
  EXPECT_EQ(h.below + h.above + h.nan, 0u);
  EXPECT_EQ(h.counts[0], 1u);                                                // the flat one
  auto bin = [&](double x) { return std::min(h.counts.size() - 1, static_cast<std::size_t>(x / 5)); };
  EXPECT_EQ(h.counts[bin(kBestMinAngle<D>)], 3u);  // [55, 60] or [70, 75]
  EXPECT_EQ(h.counts[bin(thin_min)], 1u);
}

TEST(Quality, equilateral_and_right_isosceles_triangles) {
  const auto a = triangle_angles({0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2});
  for (double x : a) EXPECT_NEAR(x, 60.0, kTol);
  const auto b = triangle_angles({0, 0}, {1, 0}, {0, 1});
  EXPECT_NEAR(b[0], 90.0, kTol);
  EXPECT_NEAR(b[1], 45.0, kTol);
  EXPECT_NEAR(b[2], 45.0, kTol);
  const CellQuality q = cell_quality<2>({Vec<2>{0, 0}, Vec<2>{1, 0}, Vec<2>{0, 1}});
  EXPECT_EQ(q.orientation, 1);
  EXPECT_NEAR(q.min_angle, 45.0, kTol);
  EXPECT_NEAR(q.max_angle, 90.0, kTol);
  EXPECT_NEAR(q.measure, 0.5, kTol);
  // r = (2 - sqrt 2) / 2, R = sqrt(2) / 2.
  const double r = (2 - std::sqrt(2.0)) / 2, R = std::sqrt(2.0) / 2;
  EXPECT_NEAR(q.radius_ratio, 2 * r / R, kTol);
  EXPECT_NEAR(q.radius_ratio, 2 * (std::sqrt(2.0) - 1), kTol);
  EXPECT_NEAR(q.aspect_ratio, std::sqrt(2.0) / (2 * std::sqrt(3.0) * r), kTol);
  EXPECT_NEAR(q.radius_edge_ratio, R / 1.0, kTol);
}

TEST(Quality, angles_of_needles_and_caps_are_accurate) {
  // A needle with a 1e-6 radian angle and a cap with a 180 - 1e-6 degree angle.
  const double e = 1e-6;
  const auto n = triangle_angles({0, 0}, {1, 0}, {1, std::tan(e)});
  EXPECT_NEAR(n[0], e * 180 / std::numbers::pi, 1e-15);
  const auto c = triangle_angles({-1, 0}, {1, 0}, {0, 1e-8});
  EXPECT_NEAR(c[2], 180.0 - 2 * std::atan(1e-8) * 180 / std::numbers::pi, 1e-12);
  for (const auto& t : {n, c}) EXPECT_NEAR(t[0] + t[1] + t[2], 180.0, 1e-12);
  // A clockwise triangle has the same angles, and an exact orientation of -1.
  const CellQuality q = cell_quality<2>({Vec<2>{0, 0}, Vec<2>{0, 1}, Vec<2>{1, 0}});
  EXPECT_EQ(q.orientation, -1);
  EXPECT_NEAR(q.min_angle, 45.0, kTol);
  EXPECT_NEAR(q.measure, -0.5, kTol);
}

TEST(Quality, regular_and_corner_tetrahedra_have_the_known_dihedral_angles) {
  const auto p = regular_simplex<3>();
  for (double x : dihedral_angles(p[0], p[1], p[2], p[3]))
    EXPECT_NEAR(x, std::acos(1.0 / 3) * 180 / std::numbers::pi, kTol);  // 70.5288
  EXPECT_NEAR(kBestMinAngle<3>, 70.52877936550931, 1e-12);
  // The corner tetrahedron: 90 degrees at the three edges through the origin, arccos(1/sqrt 3)
  // = 54.7356 at the three others. Edges in the order (0,1) (0,2) (0,3) (1,2) (1,3) (2,3).
  const auto d = dihedral_angles({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  const double other = std::acos(1 / std::sqrt(3.0)) * 180 / std::numbers::pi;
  for (int e = 0; e < 3; ++e) EXPECT_NEAR(d[e], 90.0, kTol) << e;
  for (int e = 3; e < 6; ++e) EXPECT_NEAR(d[e], other, kTol) << e;
  const CellQuality q = cell_quality<3>({Vec<3>{0, 0, 0}, Vec<3>{1, 0, 0}, Vec<3>{0, 1, 0},
                                         Vec<3>{0, 0, 1}});
  EXPECT_EQ(q.orientation, 1);
  EXPECT_NEAR(q.measure, 1.0 / 6, kTol);
  EXPECT_NEAR(q.min_angle, other, kTol);
  EXPECT_NEAR(q.max_angle, 90.0, kTol);
  // r = 1 / (3 + sqrt 3), R = sqrt(3) / 2.
  const double r = 1 / (3 + std::sqrt(3.0)), R = std::sqrt(3.0) / 2;
  EXPECT_NEAR(q.radius_ratio, 3 * r / R, kTol);
  EXPECT_NEAR(q.aspect_ratio, std::sqrt(2.0) / (2 * std::sqrt(6.0) * r), kTol);
  EXPECT_NEAR(q.radius_edge_ratio, R / 1.0, kTol);
}

TEST(Quality, dihedral_angles_agree_with_the_acos_of_the_face_normals) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  auto sub = [](const Vec<3>& a, const Vec<3>& b) { return Vec<3>{a[0] - b[0], a[1] - b[1], a[2] - b[2]}; };
  auto dot = [](const Vec<3>& a, const Vec<3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  for (int trial = 0; trial < 100; ++trial) {
    std::array<Vec<3>, 4> p;
    for (auto& v : p)
      for (auto& x : v) x = u(rng);
    const auto d = dihedral_angles(p[0], p[1], p[2], p[3]);
    static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    for (int e = 0; e < 6; ++e) {
      // Project the two other vertices onto the plane normal to the edge; the dihedral angle is
      // the angle between the projections.
      const int i = kEdges[e][0], j = kEdges[e][1];
      int k = -1, l = -1;
      for (int v = 0; v < 4; ++v)
        if (v != i && v != j) (k < 0 ? k : l) = v;
      const Vec<3> axis = sub(p[j], p[i]);
      auto project = [&](const Vec<3>& x) {
        const Vec<3> w = sub(x, p[i]);
        const double t = dot(w, axis) / dot(axis, axis);
        return Vec<3>{w[0] - t * axis[0], w[1] - t * axis[1], w[2] - t * axis[2]};
      };
      const Vec<3> a = project(p[k]), b = project(p[l]);
      const double c = dot(a, b) / std::sqrt(dot(a, a) * dot(b, b));
      EXPECT_NEAR(d[e], std::acos(std::clamp(c, -1.0, 1.0)) * 180 / std::numbers::pi, 1e-6)
          << "trial " << trial << " edge " << e;
    }
    // The six dihedral angles of a tetrahedron sum to between 360 and 540 degrees.
    double sum = 0;
    for (double x : d) sum += x;
    EXPECT_GT(sum, 360.0 - 1e-9);
    EXPECT_LT(sum, 540.0 + 1e-9);
  }
}

TEST(Quality, dihedral_extremes_are_the_same_doubles_as_the_min_and_max_of_the_six) {
  // Random tets, tets with tied angles (regular, lattice corners and BCC tets, scaled and
  // translated off the integers), slivers and needles: bit for bit the min and max of
  // dihedral_angles.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::array<Vec<3>, 4>> tets;
  for (int i = 0; i < 20000; ++i)
    tets.push_back({{{u(rng), u(rng), u(rng)},
                     {u(rng), u(rng), u(rng)},
                     {u(rng), u(rng), u(rng)},
                     {u(rng), u(rng), u(rng)}}});
  const double s = 0.1234567, o = 3.7;
  for (int i = 0; i < 200; ++i) {
    const double k = s * (1 + i), t = o * i;
    tets.push_back({{{t, t, t}, {t + k, t, t}, {t, t + k, t}, {t, t, t + k}}});  // a corner
    tets.push_back({{{t + k, t + k, t + k},
                     {t - k, t - k, t + k},
                     {t - k, t + k, t - k},
                     {t + k, t - k, t - k}}});  // regular
    tets.push_back(
        {{{t, t, t}, {t + 2 * k, t, t}, {t + k, t + k, t + k}, {t + k, t + k, t - k}}});  // BCC
    tets.push_back(
        {{{t, t, t}, {t + k, t, t}, {t, t + k, t}, {t + k, t + k, t + 1e-9 * k}}});  // sliver
    tets.push_back(
        {{{t, t, t}, {t + k, 0, t}, {t, t + 1e-8 * k, t}, {t, t, t + 1e-8 * k}}});  // needle
  }
  for (const auto& p : tets) {
    const auto a = dihedral_angles(p[0], p[1], p[2], p[3]);
    const auto [lo, hi] = dihedral_extremes(p[0], p[1], p[2], p[3]);
    EXPECT_EQ(lo, *std::min_element(a.begin(), a.end()));
    EXPECT_EQ(hi, *std::max_element(a.begin(), a.end()));
  }
}

TEST(Quality, a_sliver_has_good_edges_but_a_tiny_radius_ratio) {
  // Four points near the corners of a square, alternately lifted by h: the classic sliver.
  const double h = 1e-3;
  const CellQuality q = cell_quality<3>(
      {Vec<3>{1, 0, 0}, Vec<3>{0, 1, h}, Vec<3>{-1, 0, 0}, Vec<3>{0, -1, h}});
  EXPECT_NE(q.orientation, 0);
  EXPECT_LT(q.min_angle, 0.2);
  EXPECT_GT(q.max_angle, 179.8);
  EXPECT_LT(q.radius_ratio, 1e-2);
  EXPECT_LT(q.radius_edge_ratio, 0.75);  // R ~ 1, shortest edge ~ sqrt 2
  EXPECT_GT(q.aspect_ratio, 100.0);
}

TEST(Quality, histogram_puts_every_value_in_exactly_one_place) {
  const std::vector<double> v{-1, 0, 5, 10, 29.9, 30, 31, std::nan(""), 19.999};
  const Histogram h = histogram(v, {0, 10, 20, 30});
  ASSERT_EQ(h.counts.size(), 3u);
  EXPECT_EQ(h.counts[0], 2u);  // 0, 5
  EXPECT_EQ(h.counts[1], 2u);  // 10, 19.999
  EXPECT_EQ(h.counts[2], 2u);  // 29.9 and 30 (the last bin is closed)
  EXPECT_EQ(h.below, 1u);
  EXPECT_EQ(h.above, 1u);
  EXPECT_EQ(h.nan, 1u);
  EXPECT_EQ(h.total(), v.size());
  EXPECT_EQ(h.edges, (std::vector<double>{0, 10, 20, 30}));
  const Histogram e = histogram({}, {0, 1});
  EXPECT_EQ(e.total(), 0u);
  EXPECT_EQ(uniform_edges(5, 60), (std::vector<double>{0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60}));
  EXPECT_EQ(uniform_edges(5, 70.5).back(), 75.0);
  EXPECT_EQ(uniform_edges(100, 60).size(), 2u);
}

TEST(Quality, bad_histogram_and_report_parameters_are_parameter_errors) {
  expect_throw_with<ParameterError>([] { histogram({}, {1}); }, {"at least 2 bin edges", "got 1"});
  expect_throw_with<ParameterError>([] { histogram({}, {0, 2, 2}); },
                                    {"increase strictly", "edge 2"});
  expect_throw_with<ParameterError>([] { histogram({}, {0, std::nan("")}); },
                                    {"edge 1", "not finite"});
  expect_throw_with<ParameterError>([] { uniform_edges(0, 60); }, {"positive finite width"});
  expect_throw_with<ParameterError>([] { uniform_edges(1e-9, 60); }, {"too many histogram bins"});
  const SimplexMesh<2> m;
  expect_throw_with<ParameterError>([&] { quality_report(m, {.angle_bin_width = -1}); },
                                    {"angle_bin_width", "(0, 180]"});
  expect_throw_with<ParameterError>([&] { quality_report(m, {.angle_bin_width = std::nan("")}); },
                                    {"angle_bin_width"});
}

TEST(Quality, the_report_of_an_empty_mesh_is_all_zero) {
  const QualityReport r = quality_report(SimplexMesh<3>{});
  EXPECT_EQ(r.dim, 3);
  EXPECT_EQ(r.cells, 0u);
  EXPECT_EQ(r.worst_cell, QualityReport::kNoCell);
  EXPECT_EQ(r.min_angle, 0.0);
  EXPECT_EQ(r.mean_radius_ratio, 0.0);
  EXPECT_EQ(r.min_angle_histogram.total(), 0u);
}

TEST(Quality, unusable_cells_are_input_errors_naming_the_cell_and_vertex) {
  SimplexMesh<2> m;
  m.vertices = {{0, 0}, {1, 0}, {0, 1}};
  m.cells = {{0, 1, 2}, {0, 1, 7}};
  m.cell_region = {0, 0};
  expect_throw_with<InputError>([&] { quality_report(m); },
                                {"cell 1 refers to vertex 7", "3 vertices"});
  expect_throw_with<InputError>([&] { cell_quality(m, 2); }, {"cell 2 does not exist", "2 cells"});
  m.cells.pop_back();
  m.cell_region.pop_back();
  m.vertices[2][1] = std::numeric_limits<double>::infinity();
  expect_throw_with<InputError>([&] { cell_qualities(m); },
                                {"cell 0", "vertex 2", "(0, inf)", "not finite"});
}

TEST(Quality, cell_qualities_lists_every_cell_in_order) {
  SimplexMesh<2> m;
  m.vertices = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  m.cells = {{0, 1, 2}, {1, 3, 2}, {0, 2, 1}};
  m.cell_region = {0, 0, 0};
  const auto q = cell_qualities(m);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_EQ(q[0].orientation, 1);
  EXPECT_EQ(q[1].orientation, 1);
  EXPECT_EQ(q[2].orientation, -1);
  for (const auto& c : q) EXPECT_NEAR(c.min_angle, 45.0, kTol);
}

}  // namespace
}  // namespace treemesh::mesh
