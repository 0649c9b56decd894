// `treemesh cull` as a user runs it: the visible tetrahedra of a cube mesh, counted against a
// brute-force classification of every tetrahedron's box, the same with both indexes, the
// visibility CellData, and clear errors for bad frustums and bad options.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_run.h"
#include "support/temp_dir_test.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/tree/frustum.h"
#include "treemesh/tree/object_bounds.h"

namespace {

using namespace treemesh;

using CliRun = treemesh::testing::CliResult;

class LooseCullCli : public treemesh::testing::TempDirTest {
 protected:
  CliRun run(const std::string& args) { return treemesh::testing::run_cli("cull " + args, path("stderr.txt")); }

  /// An n^3 grid of unit cubes, each cut into 6 tetrahedra (Kuhn), written as cube.vtu.
  std::string cube_mesh(int n) {
    mesh::TetMesh m;
    auto vid = [n](int i, int j, int k) { return std::uint32_t((k * (n + 1) + j) * (n + 1) + i); };
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) m.vertices.push_back({double(i), double(j), double(k)});
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          std::array<std::uint32_t, 8> c;
          for (int b = 0; b < 8; ++b) c[b] = vid(i + (b & 1), j + ((b >> 1) & 1), k + (b >> 2));
          const int paths[6][2] = {{1, 2}, {1, 4}, {2, 1}, {2, 4}, {4, 1}, {4, 2}};
          for (const auto& pth : paths) {
            const int a = pth[0], b = a | pth[1];
            std::array<std::uint32_t, 4> t{c[0], c[a], c[b], c[7]};
            // Positive orientation.
            const auto& p0 = m.vertices[t[0]];
            auto d = [&](int q) {
              const auto& p = m.vertices[t[q]];
              return Vec<3>{p[0] - p0[0], p[1] - p0[1], p[2] - p0[2]};
            };
            const Vec<3> u = d(1), v = d(2), w = d(3);
            const double det = u[0] * (v[1] * w[2] - v[2] * w[1]) -
                               u[1] * (v[0] * w[2] - v[2] * w[0]) +
                               u[2] * (v[0] * w[1] - v[1] * w[0]);
            if (det < 0) std::swap(t[1], t[2]);
            m.cells.push_back(t);
            m.cell_region.push_back(0);
          }
        }
    cells_ = m;
    const std::string f = path("cube.vtu");
    io::MeshWriteOptions opt;
    opt.boundary_file = false;
    opt.quality_data = false;
    io::write_mesh<3>(m, f, opt);
    return f;
  }

  mesh::TetMesh cells_;
};

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

TEST_F(LooseCullCli, writes_exactly_the_tetrahedra_whose_boxes_are_in_view_with_both_indexes) {
  const std::string in = cube_mesh(8);
  // Brute force: the same frustum, every tetrahedron's box.
  tree::Camera<3> cam;
  cam.eye = {-3, 4, 4};
  cam.target = {4, 4, 4};
  cam.up = {0, 0, 1};
  cam.fov_deg = 30;
  cam.near = 4;
  cam.far = 9;
  const tree::Frustum<3> f = tree::Frustum<3>::from_camera(cam);
  std::size_t want = 0, want_fully = 0;
  for (const auto& c : cells_.cells) {
    const std::array<Vec<3>, 4> p{cells_.vertices[c[0]], cells_.vertices[c[1]],
                                  cells_.vertices[c[2]], cells_.vertices[c[3]]};
    const tree::Visibility v = f.classify(tree::points_box<3>(p));
    want += v != tree::Visibility::not_visible;
    want_fully += v == tree::Visibility::fully;
  }
  ASSERT_GT(want, 0u);
  ASSERT_LT(want, cells_.cells.size());
  ASSERT_GT(want_fully, 0u);
  for (const std::string index : {"loose", "plain"}) {
    const std::string out = path("visible_" + index + ".vtu");
    const CliRun r = run(in + " --eye -3,4,4 --target 4,4,4 --up 0,0,1 --fov 30 --near 4 --far 9 -o " +
                      out + " --index " + index);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find(std::to_string(want) + " visible"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("node boxes tested"), std::string::npos) << r.out;
    const mesh::TetMesh v = io::read_mesh<3>(out);
    EXPECT_EQ(v.cells.size(), want);
    std::stringstream text;
    text << std::ifstream(out).rdbuf();
    EXPECT_NE(text.str().find("Name=\"visibility\""), std::string::npos);
    // One visibility value per cell: 1 (partly) or 2 (fully).
    const std::string vs = text.str().substr(text.str().find("Name=\"visibility\""));
    const std::string values = vs.substr(vs.find('\n') + 1, vs.find("</DataArray>") - vs.find('\n') - 1);
    EXPECT_EQ(count(values, "2\n"), want_fully);
    EXPECT_EQ(count(values, "1\n"), want - want_fully);
  }
}

TEST_F(LooseCullCli, json_reports_counts_and_nodes_tested) {
  const std::string in = cube_mesh(4);
  const CliRun r = run(in + " --eye 2,2,10 --target 2,2,0 --up 0,1,0 -o " + path("v.vtu") +
                    " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"command\": \"cull\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"nodes_tested\""), std::string::npos) << r.out;
  // Looking down at the whole cube from above with the default far plane: everything visible.
  EXPECT_NE(r.out.find("\"visible\": " + std::to_string(cells_.cells.size())), std::string::npos)
      << r.out;
}

TEST_F(LooseCullCli, bad_frustums_and_options_are_usage_errors_and_write_nothing) {
  const std::string in = cube_mesh(2);
  const std::string out = path("v.vtu");
  struct Case {
    std::string args, message;
  } cases[] = {
      {"--eye 0,0,-5 --target 0,0,0 --near 5 --far 1", "near"},
      {"--eye 0,0,-5 --target 0,0,0 --fov 0", "field of view"},
      {"--eye 0,0,-5 --target 0,0,-5", "coincide"},
      {"--eye 0,0,-5 --target 0,0,0 --up 0,0,1", "parallel"},
      {"--eye 0,0 --target 0,0,0", "--eye"},
      {"--eye 0,0,x --target 0,0,0", "--eye"},
      {"--eye 0,0,-5 --target 0,0,0 --index kd", "--index"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(in + " " + c.args + " -o " + out);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::ifstream(out).good()) << c.args;
  }
  const CliRun missing = run(path("none.vtu") + " --eye 0,0,-5 --target 0,0,0 -o " + out);
  EXPECT_EQ(missing.code, 4) << missing.err;
}

}  // namespace
