// `treemesh mesh --threads N` (issue 12): the files written are the same, byte for byte, for
// every thread count (3D .vtu and .msh, the exact boundary, a 2D .poly), and a bad count is a
// usage error that names the flag.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"

namespace {

using treemesh::testing::run_cli;

std::string slurp(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path, std::ios::binary).rdbuf();
  return s.str();
}

std::string bundled(const std::string& name) {
  return std::string(treemesh::testing::source_dir()) + "/meshes/" + name;
}

class CliThreads : public treemesh::testing::TempDirTest {
 protected:
  /// Meshes `input` with `args` into OUT_<threads><ext> for each thread count and compares every
  /// file written (the mesh, and for .vtu its _boundary.vtu) with the one-thread run's.
  void expect_same_files(const std::string& input, const std::string& args,
                         const std::string& ext) {
    auto files = [&](int t) {
      const std::string base = path("out_" + std::to_string(t));
      std::vector<std::string> f{base + ext};
      if (ext == ".vtu") f.push_back(base + "_boundary.vtu");
      return f;
    };
    for (int t : {1, 2, 3, 8}) {
      const auto r = run_cli("mesh " + input + " -o " + files(t)[0] + " " + args +
                                 " --quiet --threads " + std::to_string(t),
                             path("err.txt"));
      ASSERT_EQ(r.code, 0) << r.err;
    }
    for (int t : {2, 3, 8})
      for (std::size_t k = 0; k < files(1).size(); ++k) {
        const std::string one = slurp(files(1)[k]), other = slurp(files(t)[k]);
        ASSERT_GT(one.size(), 1000u) << files(1)[k];
        EXPECT_TRUE(one == other) << files(t)[k] << " differs from " << files(1)[k];
      }
  }
};

TEST_F(CliThreads, TorusVtuIsTheSameForEveryThreadCount) {
  expect_same_files(bundled("torus.off"), "--min-size 0.0625", ".vtu");
}

TEST_F(CliThreads, TorusMshIsTheSameForEveryThreadCount) {
  expect_same_files(bundled("torus.off"), "--min-size 0.0625", ".msh");
}

TEST_F(CliThreads, ExactDuctIsTheSameForEveryThreadCount) {
  expect_same_files(bundled("duct.obj"), "--boundary exact --min-size 0.0625", ".vtu");
}

TEST_F(CliThreads, PolyIsTheSameForEveryThreadCount) {
  expect_same_files(bundled("octilinear.poly"), "", ".vtu");
}

TEST_F(CliThreads, BadThreadCountIsAUsageError) {
  for (const std::string bad : {"-1", "1025", "two"}) {
    const auto r =
        run_cli("mesh " + bundled("torus.off") + " -o " + path("x.vtu") + " --threads " + bad,
                path("err.txt"));
    EXPECT_EQ(r.code, 2) << bad;
    EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
    EXPECT_FALSE(std::ifstream(path("x.vtu")).good());
  }
}

}  // namespace
