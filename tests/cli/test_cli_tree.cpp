// The `treemesh tree` command as a user runs it: exit codes, messages, outputs, no partial files.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_run.h"
#include "support/paths.h"

namespace {

namespace fs = std::filesystem;

using Result = treemesh::testing::CliResult;  // out: stdout and stderr together

Result run(const std::string& args) { return treemesh::testing::run_cli(args); }

class CliTree : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("treemesh-cli-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name, const std::string& content) {
    const auto p = dir_ / name;
    std::ofstream(p) << content;
    return p.string();
  }
  std::string path(const std::string& name) { return (dir_ / name).string(); }
  std::size_t files_in_dir() {
    return std::distance(fs::directory_iterator(dir_), fs::directory_iterator());
  }
  fs::path dir_;
};

TEST_F(CliTree, writes_tree_points_and_stats_and_reports_checks) {
  const auto in = std::string(treemesh::testing::source_dir()) + "/meshes/clustered2d.xyz";
  const auto r = run("tree " + in + " -o " + path("t.vtu") + " --balance corner --stats " +
                     path("t.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("is_valid ok, is_balanced ok"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("paraview"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(path("t.vtu")));
  EXPECT_TRUE(fs::exists(path("t_points.vtu")));
  EXPECT_TRUE(fs::exists(path("t.pvd")));
  EXPECT_NE(r.out.find("paraview " + path("t.pvd")), std::string::npos) << r.out;
  std::stringstream js;
  js << std::ifstream(path("t.json")).rdbuf();
  for (const char* key : {"\"is_valid\": true", "\"is_balanced\": true", "\"points\": 2000",
                          "\"balance\": \"corner\"", "\"seconds\""})
    EXPECT_NE(js.str().find(key), std::string::npos) << key << " in " << js.str();
  // The VTU is VTK XML with hexahedra/quads and the two CellData arrays.
  std::stringstream vtu;
  vtu << std::ifstream(path("t.vtu")).rdbuf();
  EXPECT_NE(vtu.str().find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(vtu.str().find("Name=\"level\""), std::string::npos);
  EXPECT_NE(vtu.str().find("Name=\"point_count\""), std::string::npos);
}

TEST_F(CliTree, usage_errors_exit_2) {
  const auto in = file("p.xyz", "0 0\n1 1\n");
  EXPECT_EQ(run("tree " + in).code, 2);                                    // no -o
  EXPECT_EQ(run("tree " + in + " -o " + path("o.vtu") + " -k 0").code, 2);  // capacity 0
  EXPECT_EQ(run("tree " + in + " -o " + path("o.vtu") + " --balance edgy").code, 2);
  EXPECT_EQ(run("tree " + in + " -o " + path("o.vtu") + " --max-depth 99").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  const auto r = run("tree " + in + " -o " + path("o.vtu") + " --max-depth 60");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cannot be represented"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("o.vtu")));
}

TEST_F(CliTree, invalid_input_exits_3_naming_file_and_line_and_writes_nothing) {
  const auto nan = file("nan.xyz", "0 0\n1 1\nnan 2\n");
  auto r = run("tree " + nan + " -o " + path("o.vtu"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("nan.xyz:3"), std::string::npos) << r.out;
  const auto same = file("same.xyz", "1 1\n1 1\n1 1\n");
  r = run("tree " + same + " -o " + path("o.vtu"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("identical"), std::string::npos) << r.out;
  const auto empty = file("empty.xyz", "# nothing\n");
  r = run("tree " + empty + " -o " + path("o.vtu"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_FALSE(fs::exists(path("o.vtu")));
  EXPECT_FALSE(fs::exists(path("o_points.vtu")));
  EXPECT_EQ(files_in_dir(), 3u);  // only the three inputs: no temporary left behind
}

TEST_F(CliTree, io_errors_exit_4) {
  auto r = run("tree " + path("missing.xyz") + " -o " + path("o.vtu"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("missing.xyz"), std::string::npos) << r.out;
  const auto in = file("p.xyz", "0 0\n1 1\n");
  r = run("tree " + in + " -o " + path("no/such/dir/o.vtu"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_EQ(files_in_dir(), 1u);
  // A --stats file that cannot be written: refused before any work, no tree files left behind.
  r = run("tree " + in + " -o " + path("o.vtu") + " --stats " + path("no/dir/s.json"));
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("does not exist"), std::string::npos) << r.out;
  EXPECT_EQ(files_in_dir(), 1u);
}

}  // namespace
