// The smoothing pass mesh3d/tet_smoothing.h) on meshes of the 3D mesher: a sphere, two tori (one
// built in code, meshes/torus.off), a random bumpy shape, a strongly graded sphere, and a mesh
// with interior vertices pushed off their places. After every run, checked independently of the
// smoother: the smallest dihedral angle (quality_report) did not drop, the largest did not rise,
// no tet is inverted or degenerate, is_conforming holds, cells and boundary triangles are the
// same, and every boundary vertex is on the input surface (point-triangle distance to the
// nearest triangle of the SurfaceIndex).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "support/paths.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/mesh3d/tet_smoothing.h"
#include "treemesh/surface/surface_index.h"
#include "treemesh/tree/triangle_index.h"

namespace treemesh::mesh {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A closed surface from a (u, v) grid, u periodic with nu steps; `poles` closes v at both ends
/// with a vertex each (sphere-like), otherwise v is periodic too (torus-like).
template <class F>
TriangleSurface grid_surface(int nu, int nv, bool poles, F point) {
  TriangleSurface s;
  const int rows = poles ? nv - 1 : nv;  // rings of nu vertices
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * kPi * i / nu;
      const double v = poles ? kPi * (j + 1) / nv : 2 * kPi * j / nv;
      s.vertices.push_back(point(u, v));
    }
  auto id = [&](int i, int j) { return std::uint32_t(((j + rows) % rows) * nu + (i + nu) % nu); };
  for (int j = 0; j < (poles ? rows - 1 : rows); ++j)
    for (int i = 0; i < nu; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  if (poles) {
    const auto north = std::uint32_t(s.vertices.size());
    s.vertices.push_back(point(0, 0));
    const auto south = std::uint32_t(s.vertices.size());
    s.vertices.push_back(point(0, kPi));
    for (int i = 0; i < nu; ++i) {
      s.triangles.push_back({north, id(i + 1, 0), id(i, 0)});
      s.triangles.push_back({south, id(i, rows - 1), id(i + 1, rows - 1)});
    }
  }
  s.triangle_tag.assign(s.triangles.size(), 0);
  return s;
}

/// Radius r(u, v) around the origin (u longitude, v colatitude).
template <class R>
TriangleSurface radial_surface(int nu, int nv, R radius) {
  return grid_surface(nu, nv, true, [&](double u, double v) {
    const double r = radius(u, v);
    return Vec<3>{r * std::sin(v) * std::cos(u), r * std::sin(v) * std::sin(u), r * std::cos(v)};
  });
}

TriangleSurface torus(double big, double small, int nu, int nv) {
  return grid_surface(nu, nv, false, [&](double u, double v) {
    const double w = big + small * std::cos(v);
    return Vec<3>{w * std::cos(u), w * std::sin(u), small * std::sin(v)};
  });
}

/// A star-shaped blob: radius 1 plus a few random smooth bumps.
TriangleSurface random_blob(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> amp(-0.12, 0.12), phase(0, 2 * kPi);
  struct Bump {
    double a, p, q;
    int k, l;
  };
  std::vector<Bump> bumps;
  for (int i = 0; i < 5; ++i) bumps.push_back({amp(rng), phase(rng), phase(rng), 1 + i % 3, 1 + i / 2});
  return radial_surface(96, 64, [&](double u, double v) {
    double r = 1;
    for (const auto& b : bumps) r += b.a * std::sin(b.k * u + b.p) * std::cos(b.l * v + b.q);
    return r;
  });
}

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Per vertex, its distance to the surface when it is on a boundary triangle (nearest triangle
/// by the index, then the point-triangle distance of triangle_index.h), else infinity.
std::vector<double> boundary_distances(const TetMesh& m, const TriangleSurface& s,
                                       const SurfaceIndex& index) {
  std::vector<double> d(m.vertices.size(), kInf);
  for (const auto& f : m.boundary)
    for (auto v : f) {
      const auto& t = s.triangles[index.nearest_triangle(m.vertices[v])];
      const tree::Triangle3 tri{s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]};
      d[v] = std::sqrt(tree::point_triangle_squared_distance(m.vertices[v], tri));
    }
  return d;
}

struct Outcome {
  QualityReport before, after;
  TetSmoothStats st;
};

/// Smooths a copy of m and checks every invariant; returns the measured qualities.
Outcome smooth_and_check(const TetMesh& m, const TriangleSurface& s, const char* name,
                         const TetSmoothParams& p = {}) {
  const SurfaceIndex index(s);
  TetMesh out = m;
  Outcome r;
  r.before = quality_report(m);
  smooth_tets(out, &s, &index, p, &r.st);
  r.after = quality_report(out);
  EXPECT_EQ(r.after.inverted, 0u) << name;
  EXPECT_EQ(r.after.degenerate, 0u) << name;
  EXPECT_GE(r.after.min_angle, r.before.min_angle) << name;
  if (p.keep_max_dihedral) {
    EXPECT_LE(r.after.max_angle, r.before.max_angle) << name;
  }
  const auto conf = is_conforming(out);
  EXPECT_TRUE(conf.ok) << name << ": " << conf.message;
  EXPECT_EQ(out.cells, m.cells) << name;
  EXPECT_EQ(out.boundary, m.boundary) << name;
  EXPECT_EQ(out.boundary_marker, m.boundary_marker) << name;
  EXPECT_EQ(out.cell_region, m.cell_region) << name;
  const Box<3> bb = index.bbox();
  const double tol = 1e-9 * std::sqrt(squared_distance<3>(bb.lo, bb.hi));
  // Boundary vertices on the surface stay on it; the others (faces a manifold repair exposed)
  // do not move.
  const auto before = boundary_distances(m, s, index), after = boundary_distances(out, s, index);
  std::size_t on = 0;
  for (std::size_t v = 0; v < before.size(); ++v) {
    if (before[v] <= tol) {
      ++on;
      EXPECT_LE(after[v], tol) << name << ": vertex " << v;
    } else if (before[v] < kInf) {
      EXPECT_EQ(out.vertices[v], m.vertices[v]) << name << ": vertex " << v;
    }
  }
  EXPECT_EQ(on, r.st.surface_vertices) << name;
  // The stats agree with the independent measure.
  EXPECT_NEAR(r.st.min_dihedral_before, r.before.min_angle, 1e-9) << name;
  EXPECT_NEAR(r.st.min_dihedral_after, r.after.min_angle, 1e-9) << name;
  EXPECT_NEAR(r.st.max_dihedral_after, r.after.max_angle, 1e-9) << name;
  std::printf("%-14s tets %7zu  min %.4f -> %.4f  max %.4f -> %.4f  moved %zu (%zu boundary) "
              "in %zu + %zu passes, %.3f s\n",
              name, m.cells.size(), r.before.min_angle, r.after.min_angle, r.before.max_angle,
              r.after.max_angle, r.st.moved, r.st.boundary_moved, r.st.passes_run,
              r.st.max_passes_run, r.st.seconds);
  return r;
}

TetMesh mesh_of(const TriangleSurface& s, double min_size, double max_size = 0) {
  Mesh3dParams p;
  p.min_size = min_size;
  p.max_size = max_size;
  return mesh_surface(s, p);
}

TEST(TetSmoothing, sphere_min_dihedral_rises) {
  const auto s = radial_surface(64, 48, [](double, double) { return 1.0; });
  const auto r = smooth_and_check(mesh_of(s, 0.2), s, "sphere");
  EXPECT_GT(r.after.min_angle, r.before.min_angle + 5.0);  // measured: 19.0 -> 33.6
  EXPECT_GT(r.st.boundary_moved, 0u);
  EXPECT_EQ(r.st.fixed_vertices, 0u);
}

TEST(TetSmoothing, tori_in_code_and_from_file) {
  const auto s = torus(1.0, 0.35, 96, 48);
  const TetMesh m = mesh_of(s, 0.1);
  const auto r = smooth_and_check(m, s, "torus");
  EXPECT_GT(r.after.min_angle, r.before.min_angle);
  EXPECT_LT(r.after.max_angle, r.before.max_angle - 1.0);  // measured: 146.03 -> 141.43
  // The max phase lowers the largest angle without giving up any of the minimum.
  TetSmoothParams only_min;
  only_min.reduce_max = false;
  const auto r1 = smooth_and_check(m, s, "torus min", only_min);
  EXPECT_EQ(r1.st.max_moves, 0u);
  EXPECT_GT(r.st.max_moves, 0u);
  EXPECT_GE(r.after.min_angle, r1.after.min_angle);
  EXPECT_LE(r.after.max_angle, r1.after.max_angle);
  const auto f =
      io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/torus.off");
  smooth_and_check(mesh_of(f, 0), f, "torus.off");
}

TEST(TetSmoothing, random_blobs) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto s = random_blob(seed);
    const std::string name = "blob " + std::to_string(seed);
    const auto r = smooth_and_check(mesh_of(s, 0.15), s, name.c_str());
    EXPECT_GT(r.after.min_angle, r.before.min_angle);
  }
}

TEST(TetSmoothing, graded_sphere) {
  // Fine band (side 1/16), five levels coarser inside: transition tets of every kind.
  const auto s = radial_surface(96, 64, [](double, double) { return 1.0; });
  const auto m = mesh_of(s, 1.0 / 16);
  const auto r = smooth_and_check(m, s, "graded sphere");
  EXPECT_GT(r.after.min_angle, r.before.min_angle);
}

/// One interior vertex in three of m moved at random (tets kept positive and above 5 degrees).
TetMesh pushed(TetMesh m) {
  std::vector<char> on_boundary(m.vertices.size(), 0);
  for (const auto& f : m.boundary)
    for (auto v : f) on_boundary[v] = 1;
  std::vector<std::vector<std::uint32_t>> star(m.vertices.size());
  for (std::uint32_t t = 0; t < m.cells.size(); ++t)
    for (auto v : m.cells[t]) star[v].push_back(t);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (std::uint32_t v = 0; v < m.vertices.size(); v += 3) {
    if (on_boundary[v]) continue;
    const auto keep = m.vertices[v];
    for (auto& c : m.vertices[v]) c += u(rng);
    for (auto t : star[v])
      if (const auto q = cell_quality(m, t); q.orientation != 1 || q.min_angle < 5) {
        m.vertices[v] = keep;
        break;
      }
  }
  return m;
}

TEST(TetSmoothing, pushed_interior_vertices_come_back) {
  // Interior vertices moved at random: the smoother must win back much of the quality.
  const auto s = radial_surface(64, 48, [](double, double) { return 1.0; });
  const TetMesh m = pushed(mesh_of(s, 0.2));
  const auto r = smooth_and_check(m, s, "pushed");
  EXPECT_GT(r.after.min_angle, r.before.min_angle + 10.0);  // measured: 5.1 -> 32.8
  EXPECT_GT(r.after.mean_min_angle, r.before.mean_min_angle);
  // The same with every pushed vertex fixed but one in ten: those stay, the rest still gains.
  TetSmoothParams p;
  for (std::uint32_t v = 0; v < m.vertices.size(); v += 3)
    if (v % 30 != 0) p.fixed.push_back(v);
  TetMesh out = m;
  TetSmoothStats st;
  smooth_tets(out, &s, nullptr, p, &st);
  for (auto v : p.fixed) EXPECT_EQ(out.vertices[v], m.vertices[v]) << v;
  EXPECT_GE(quality_report(out).min_angle, r.before.min_angle);
  EXPECT_GT(st.moved, 0u);
  p.fixed.push_back(std::uint32_t(m.vertices.size()));
  EXPECT_THROW(smooth_tets(out, &s, nullptr, p), ParameterError);
}

TEST(TetSmoothing, without_a_surface_the_boundary_stays) {
  const auto s = radial_surface(48, 32, [](double, double) { return 1.0; });
  const TetMesh m = mesh_of(s, 0.2);
  TetMesh out = m;
  TetSmoothStats st;
  TetSmoothParams p;
  std::size_t reports = 0;
  p.progress = [&](const ProgressEvent& e) {
    EXPECT_TRUE(e.stage == "smooth" || e.stage == "smooth max") << e.stage;
    EXPECT_LE(e.done, e.total);
    ++reports;
  };
  smooth_tets(out, nullptr, nullptr, p, &st);
  EXPECT_GE(reports, st.passes_run + st.max_passes_run);  // at least the end of every pass
  EXPECT_GT(st.moved, 0u);                // interior vertices still move
  for (const auto& f : m.boundary)
    for (auto v : f) EXPECT_EQ(out.vertices[v], m.vertices[v]);
  EXPECT_GE(quality_report(out).min_angle, quality_report(m).min_angle);
  EXPECT_EQ(st.surface_vertices, 0u);
  EXPECT_GT(st.fixed_vertices, 0u);
  EXPECT_TRUE(is_conforming(out).ok);
}

TEST(TetSmoothing, the_max_phase_floor_keeps_every_tet_at_min_of_it_and_where_it_was) {
  // The max phase alone (the min phase visits no vertex with target_angle 1e-3): with
  // max_phase_floor F no tet's smallest angle ends below min(F, its start); without, the
  // phase trades some below F down to the mesh's minimum.
  const auto s = radial_surface(64, 48, [](double, double) { return 1.0; });
  const TetMesh m = pushed(mesh_of(s, 0.2));
  const auto below = [&](double floor) {
    TetSmoothParams p;
    p.target_angle = 1e-3;
    p.max_target_angle = 100;
    p.max_phase_floor = floor;
    TetMesh out = m;
    TetSmoothStats st;
    smooth_tets(out, &s, nullptr, p, &st);
    EXPECT_GT(st.max_moves, 0u);
    std::size_t n = 0;
    // To 1e-6 degrees: the smoother's dihedral cosines and cell_quality's angles differ by
    // up to 1.6e-7 degrees here.
    for (std::size_t t = 0; t < m.cells.size(); ++t)
      n += cell_quality(out, t).min_angle < std::min(25.0, cell_quality(m, t).min_angle) - 1e-6;
    return n;
  };
  EXPECT_EQ(below(25), 0u);
  EXPECT_GT(below(0), 0u);
}

TEST(TetSmoothing, the_max_phase_may_trade_the_minimum_down_to_max_phase_min_angle) {
  // Tets whose smallest and largest angles are pinned together: without a trade the max phase
  // cannot lower the largest below where the min phase's minimum holds it; with
  // max_phase_min_angle T it may give the minimum back down to max(T, the start's minimum).
  const auto s = torus(1.0, 0.35, 96, 48);
  const TetMesh m = mesh_of(s, 0.1);
  TetSmoothParams keep;
  keep.max_target_angle = 120;
  const auto r0 = smooth_and_check(m, s, "torus no trade", keep);
  TetSmoothParams trade = keep;
  trade.max_phase_min_angle = 25;
  const auto r1 = smooth_and_check(m, s, "torus trade 25", trade);
  EXPECT_GE(r1.after.min_angle, std::max(25.0, r1.before.min_angle) - 1e-6);
  EXPECT_LT(r1.after.min_angle, r0.after.min_angle);      // it did trade
  EXPECT_LT(r1.after.max_angle, r0.after.max_angle - 3);  // measured: 137.03 -> 120.00
  // A trade floor below the start's minimum is the start's minimum.
  TetSmoothParams low = keep;
  low.max_phase_min_angle = 1;
  const auto r2 = smooth_and_check(m, s, "torus trade 1", low);
  EXPECT_GE(r2.after.min_angle, r2.before.min_angle - 1e-9);
}

TEST(TetSmoothing, refuses_bad_input_and_parameters) {
  TetMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.cells = {{0, 2, 1, 3}};  // negative
  m.cell_region = {0};
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr), InputError);
  m.cells = {{0, 1, 2, 4}};
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr), InputError);
  m.cells = {{0, 1, 2, 3}};
  TetSmoothParams p;
  p.target_angle = 0;
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr, p), ParameterError);
  p = {};
  p.passes = -1;
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr, p), ParameterError);
  p = {};
  p.max_phase_floor = 60;
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr, p), ParameterError);
  p = {};
  p.max_phase_min_angle = 60;
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr, p), ParameterError);
  p.max_phase_min_angle = -1;
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr, p), ParameterError);
  p = {};
  p.max_target_angle = 180;
  EXPECT_THROW(smooth_tets(m, nullptr, nullptr, p), ParameterError);
  // One tet: every vertex on the boundary, none on a surface: nothing moves.
  TetSmoothStats st;
  smooth_tets(m, nullptr, nullptr, {}, &st);
  EXPECT_EQ(st.moved, 0u);
  EXPECT_EQ(st.fixed_vertices, 4u);
}

// The corpus numbers of docs/mesh3d.md: run with --gtest_also_run_disabled_tests, models from
// TREEMESH_SMOOTH_MODELS (space separated, default bunny fandisk armadillo).
TEST(TetSmoothing, DISABLED_corpus) {
  const auto root = std::filesystem::path(treemesh::testing::shared_dir()) / "corpus" / "surfaces";
  const char* env = std::getenv("TREEMESH_SMOOTH_MODELS");
  std::string list = env ? env : "bunny.off fandisk.off armadillo.off";
  std::size_t at = 0;
  while (at < list.size()) {
    const auto end = std::min(list.find(' ', at), list.size());
    const std::string name = list.substr(at, end - at);
    at = end + 1;
    if (name.empty()) continue;
    const auto s = io::read_surface((root / name).string());
    const auto t0 = std::chrono::steady_clock::now();
    const auto m = mesh_surface(s);
    std::printf("%s: meshed in %.2f s\n", name.c_str(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    smooth_and_check(m, s, name.c_str());
  }
}

}  // namespace
}  // namespace treemesh::mesh
