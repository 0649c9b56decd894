// Invariance of the 3D mesher (mesh3d/mesh3d.h) under random rigid motions and scalings of the
// bundled models meshes/torus.off and meshes/bracket.off: every transformed copy gives a
// conforming mesh whose dihedral angles stay in the preset's proven range and whose boundary
// stays within the model's Hausdorff bound (in finest sides) of the transformed surface; under
// rotations, translations of up to 100 model sizes and power-of-two scalings from 2^-30 to 2^30
// (which keep the finest side the same fraction of the model) the tet count stays within 10% of
// the untransformed model's (measured: torus 0.3%, bracket 4.2%). Arbitrary scale factors change
// that fraction (the finest side is a power of two in model units, mesh3d.h), so there only
// validity is asserted.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "support/paths.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"

namespace treemesh::mesh {
namespace {

struct Motion {
  std::array<std::array<double, 3>, 3> rot;
  double scale = 1;
  Vec<3> shift{0, 0, 0};
  Vec<3> operator()(const Vec<3>& p) const {
    Vec<3> q;
    for (int i = 0; i < 3; ++i)
      q[i] = scale * (rot[i][0] * p[0] + rot[i][1] * p[1] + rot[i][2] * p[2]) + shift[i];
    return q;
  }
};

/// A uniformly random rotation (a normalised Gaussian quaternion), `scale`, and a shift of up
/// to 100 model sizes (`size`, after scaling) in each axis.
Motion random_motion(std::mt19937_64& rng, double scale, double size) {
  std::normal_distribution<double> g;
  double q[4], n = 0;
  for (auto& x : q) {
    x = g(rng);
    n += x * x;
  }
  n = std::sqrt(n);
  for (auto& x : q) x /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  Motion m;
  m.rot = {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
            {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
            {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
  m.scale = scale;
  std::uniform_real_distribution<double> u(-100, 100);
  for (auto& s : m.shift) s = u(rng) * size * scale;
  return m;
}

TriangleSurface moved(TriangleSurface s, const Motion& m) {
  for (auto& v : s.vertices) v = m(v);
  return s;
}

/// Meshes `s` at finest side `h`; checks validity, the proven range and the (sampled) Hausdorff
/// distance to the surface, at most `max_distance` finest sides; returns the tet count.
std::size_t mesh_and_check(const TriangleSurface& s, double h, double max_distance,
                           const std::string& what) {
  SCOPED_TRACE(what);
  Mesh3dParams p;
  p.min_size = h;
  Mesh3dStats st;
  const TetMesh m = mesh_surface(s, p, &st);
  const auto conf = is_conforming(m);
  EXPECT_TRUE(conf.ok) << conf.message;
  const auto q = quality_report(m);
  EXPECT_GE(q.min_angle, p.stuffing.preset.min_dihedral - 1e-6);
  EXPECT_LE(q.max_angle, p.stuffing.preset.max_dihedral + 1e-6);
  const auto d = boundary_distance(m, s);
  EXPECT_LE(d.hausdorff(), max_distance * st.finest_side)
      << "mesh -> input " << d.mesh_to_input << ", input -> mesh " << d.input_to_mesh;
  return m.cells.size();
}

struct Model {
  const char* file;
  double size;          // bounding-box extent
  double h;             // finest side (a power of two)
  double max_distance;  // Hausdorff bound, finest sides (measured: torus 0.09, bracket 0.91)
};

class Invariance : public ::testing::TestWithParam<Model> {};

TEST_P(Invariance, rigid_motions_and_power_of_two_scalings_keep_the_mesh_within_bounds) {
  const Model& model = GetParam();
  const TriangleSurface s =
      io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/" + model.file);
  const std::size_t base = mesh_and_check(s, model.h, model.max_distance, "untransformed");
  std::mt19937_64 rng(17);
  std::uniform_int_distribution<int> k(-30, 30);
  for (int i = 0; i < 6; ++i) {
    const double scale = i == 0 ? 1.0 : std::ldexp(1.0, k(rng));
    const Motion m = random_motion(rng, scale, model.size);
    const std::size_t n = mesh_and_check(
        moved(s, m), model.h * scale, model.max_distance,
        "motion " + std::to_string(i) + ", scale 2^" + std::to_string(std::ilogb(scale)));
    EXPECT_NEAR(double(n), double(base), 0.10 * double(base)) << "motion " << i;
  }
}

TEST_P(Invariance, arbitrary_scalings_stay_valid) {
  const Model& model = GetParam();
  const TriangleSurface s =
      io::read_surface(std::string(treemesh::testing::source_dir()) + "/meshes/" + model.file);
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> e(-8, 8);
  for (int i = 0; i < 3; ++i) {
    const double scale = std::pow(10.0, e(rng));
    const Motion m = random_motion(rng, scale, model.size);
    mesh_and_check(moved(s, m), model.h * scale, model.max_distance,
                   "scale " + std::to_string(scale));
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, Invariance,
                         ::testing::Values(Model{"torus.off", 2.7, 0.0625, 0.15},
                                           Model{"bracket.off", 2.0, 0.0625, 1.25}),
                         [](const auto& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace treemesh::mesh
