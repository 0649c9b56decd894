// `treemesh solve` as a user runs it: a mesh made by `treemesh mesh`, solved for the linear
// (patch test) and sine problems with P1 and P2, the JSON results, the .vtu with the three
// point fields (read back for P1), and the exit codes and messages of bad meshes and options.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli_run.h"
#include "support/temp_dir_test.h"
#include "treemesh/io/mesh_file.h"

namespace {

using CliRun = treemesh::testing::CliResult;

class CliSolve : public treemesh::testing::TempDirTest {
 protected:
  /// Runs the CLI with `args` (stderr to a file beside the test directory).
  CliRun run(const std::string& args) const {
    return treemesh::testing::run_cli(args, dir().string() + ".stderr");
  }

  /// The unit square meshed by `treemesh mesh` with --max-size h, as OUT.
  std::string square(double h, const std::string& out) const {
    const std::string poly = write("square.poly",
                                   "4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n4 0 1 1\n"
                                   "4 1\n1 1 2 1\n2 2 3 1\n3 3 4 1\n4 4 1 1\n0\n");
    const CliRun r = run("mesh " + poly + " -q -s " + std::to_string(h) + " -o " + path(out));
    EXPECT_EQ(r.code, 0) << r.err;
    return path(out);
  }
};

/// The number after "KEY": in flat JSON text (NaN when absent).
double json_number(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\":");
  if (p == std::string::npos) return std::nan("");
  return std::strtod(json.c_str() + p + key.size() + 3, nullptr);
}

TEST_F(CliSolve, linear_problem_is_reproduced_and_the_vtu_holds_the_fields) {
  const std::string mesh = square(0.125, "sq.vtu");
  const CliRun r =
      run("solve " + mesh + " --problem linear --tol 1e-12 -o " + path("sol.vtu") + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(json_number(r.out, "max_nodal_error"), 1e-9) << r.out;
  EXPECT_LT(json_number(r.out, "h1_error"), 1e-9) << r.out;
  EXPECT_GT(json_number(r.out, "iterations"), 0) << r.out;
  const auto m = treemesh::io::read_mesh<2>(path("sol.vtu"));
  const auto in = treemesh::io::read_mesh<2>(mesh);
  EXPECT_EQ(m.vertices.size(), in.vertices.size());
  EXPECT_EQ(m.cells.size(), in.cells.size());
  std::stringstream text;
  text << std::ifstream(path("sol.vtu")).rdbuf();
  for (const char* name : {"Name=\"u\"", "Name=\"u_exact\"", "Name=\"error\""})
    EXPECT_NE(text.str().find(name), std::string::npos) << name;
}

TEST_F(CliSolve, sine_errors_fall_with_the_mesh_size_and_p2_writes_quadratic_cells) {
  const CliRun a = run("solve " + square(0.125, "a.vtu") + " --json -");
  const CliRun b = run("solve " + square(0.0625, "b.vtu") + " --json -");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const double ratio = json_number(a.out, "l2_error") / json_number(b.out, "l2_error");
  EXPECT_GT(ratio, 3.4) << "L2 error should fall about 4x per halving";
  const CliRun p2 = run("solve " + path("a.vtu") + " --order 2 -o " + path("p2.vtu") + " --json -");
  ASSERT_EQ(p2.code, 0) << p2.err;
  EXPECT_LT(json_number(p2.out, "l2_error"), json_number(a.out, "l2_error") / 10);
  std::stringstream text;
  text << std::ifstream(path("p2.vtu")).rdbuf();
  EXPECT_NE(text.str().find("NumberOfPoints=\"" +
                            std::to_string(static_cast<long>(json_number(p2.out, "dofs"))) + "\""),
            std::string::npos);
  // The 6-node mesh itself, in Gmsh's format; --p2-mesh needs --order 2.
  const CliRun q = run("solve " + path("a.vtu") + " --order 2 --p2-mesh " + path("p2.msh"));
  ASSERT_EQ(q.code, 0) << q.err;
  std::stringstream msh;
  msh << std::ifstream(path("p2.msh")).rdbuf();
  EXPECT_NE(msh.str().find("\n2 1 9 "), std::string::npos) << "a block of type-9 triangles";
  EXPECT_EQ(run("solve " + path("a.vtu") + " --p2-mesh " + path("p1.msh")).code, 2);
  // Human-readable summary.
  const CliRun t = run("solve " + path("a.vtu"));
  EXPECT_EQ(t.code, 0);
  EXPECT_NE(t.out.find("L2 error"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("CG (incomplete Cholesky"), std::string::npos) << t.out;
}

TEST_F(CliSolve, inverted_cells_and_unreferenced_vertices_exit_3_naming_the_element) {
  write("bad.node", "5 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n5 3 3\n");
  write("bad.ele", "2 3 0\n1 1 2 3\n2 1 4 3\n");  // triangle 2 is clockwise
  CliRun r = run("solve " + path("bad.node"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("vertex 4 is used by no cell"), std::string::npos) << r.err;
  write("bad.node", "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n");
  r = run("solve " + path("bad.node") + " -o " + path("never.vtu"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("cell 1 (vertices 0 3 2) is inverted"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(path("never.vtu")).good()) << "no output on error";
}

TEST_F(CliSolve, bad_options_and_files_have_their_exit_codes) {
  const std::string mesh = square(0.25, "sq.vtu");
  CliRun r = run("solve " + mesh + " --problem cosine");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown problem 'cosine'"), std::string::npos) << r.err;
  EXPECT_EQ(run("solve " + mesh + " --order 3").code, 2);
  EXPECT_EQ(run("solve " + mesh + " --tol 0").code, 2);
  EXPECT_EQ(run("solve " + path("missing.vtu")).code, 4);
  r = run("solve " + mesh + " -o " + path("no/such/dir/out.vtu"));
  EXPECT_EQ(r.code, 4) << r.err;
  r = run("solve " + mesh + " --max-iterations 1 --tol 1e-14");
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("CG did not converge"), std::string::npos) << r.err;
}

TEST_F(CliSolve, dirichlet_groups_give_the_linear_flow_and_name_bad_groups) {
  // The unit square with segment markers 2 (x = 0), 3 (x = 1) and 1 (y = 0, 1).
  const std::string poly = write("sq.poly",
                                 "4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n4 0 1 1\n"
                                 "4 1\n1 1 2 1\n2 2 3 3\n3 3 4 1\n4 4 1 2\n0\n");
  ASSERT_EQ(run("mesh " + poly + " -q -s 0.125 -o " + path("sq.vtu")).code, 0);
  CliRun r = run("solve " + path("sq.vtu") + " --dirichlet 2=1 --dirichlet 3=0 --tol 1e-13 -o " +
                 path("u.vtu") + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json_number(r.out, "u_min"), 0, 1e-12) << r.out;
  EXPECT_NEAR(json_number(r.out, "u_max"), 1, 1e-12) << r.out;
  EXPECT_NE(r.out.find("\"problem\": \"laplace\""), std::string::npos) << r.out;
  // The values themselves: tests/fem/test_dirichlet_groups.cpp (library) and
  // tests/cli/check_duct_fem.py (this command on the rotated duct, read by meshio).
  EXPECT_EQ(treemesh::io::read_mesh<2>(path("u.vtu")).vertices.size(), 81u);
  std::stringstream text;
  text << std::ifstream(path("u.vtu")).rdbuf();
  EXPECT_NE(text.str().find("Name=\"u\""), std::string::npos);
  EXPECT_EQ(text.str().find("u_exact"), std::string::npos) << "no exact solution with groups";

  r = run("solve " + path("sq.vtu") + " --dirichlet 4=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no boundary group '4' (its groups: marker_1, marker_2, marker_3)"),
            std::string::npos)
      << r.err;
  r = run("solve " + path("sq.vtu") + " --dirichlet 2=1 --dirichlet 1=0 -o " + path("never.vtu"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("marker_1 (u = 0) and marker_2 (u = 1) meet"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(path("never.vtu")).good()) << "no output on error";
  EXPECT_EQ(run("solve " + path("sq.vtu") + " --dirichlet 2=one").code, 2);
  EXPECT_EQ(run("solve " + path("sq.vtu") + " --dirichlet 2=1 --problem sine").code, 2);
  EXPECT_EQ(run("solve " + path("sq.vtu") + " --dirichlet 2=1 --dirichlet 2=0").code, 2);
}

}  // namespace
