// The `treemesh mesh` and `treemesh quality` commands as a user runs them: exit codes, messages
// on stderr, output files in every format read back with io::read_mesh to the --stats counts,
// regions and markers kept, no output left behind on any error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_run.h"
#include "support/paths.h"
#include "support/temp_dir_test.h"
#include "treemesh/io/mesh_file.h"

namespace {

namespace fs = std::filesystem;
using treemesh::mesh::TriMesh;

using Result = treemesh::testing::CliResult;

std::string slurp(const std::string& path) {
  std::stringstream s;
  s << std::ifstream(path, std::ios::binary).rdbuf();
  return s.str();
}

/// Runs the CLI with `args`; stderr goes through `err_file`, which must lie outside the
/// directory whose contents a test counts.
Result run(const std::string& args, const std::string& err_file) {
  return treemesh::testing::run_cli(args, err_file);
}

// --- A small JSON reader: enough to flatten the CLI's JSON into "a.b.c" -> raw value text
// (strings unquoted, arrays as "key[i]"), and to fail on malformed text.
class FlatJson {
 public:
  explicit FlatJson(const std::string& text) : s_(text) {
    skip();
    value("");
    skip();
    if (pos_ != s_.size()) fail("trailing text");
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  std::string str(const std::string& key) const {
    const auto it = values_.find(key);
    return it == values_.end() ? "<missing " + key + ">" : it->second;
  }
  double num(const std::string& key) const {
    const auto it = values_.find(key);
    if (it == values_.end()) return std::nan("");
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    return *end == '\0' && !it->second.empty() ? v : std::nan("");
  }
  bool flag(const std::string& key) const { return str(key) == "true"; }

 private:
  void fail(const std::string& what) {
    if (error_.empty()) error_ = what + " at offset " + std::to_string(pos_);
    pos_ = s_.size();
  }
  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool eat(char c) {
    skip();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  std::string string() {
    if (!eat('"')) {
      fail("expected a string");
      return {};
    }
    std::string o;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\' && pos_ + 1 < s_.size()) ++pos_;
      o += s_[pos_++];
    }
    if (!eat('"')) fail("unterminated string");
    return o;
  }
  void value(const std::string& key) {
    skip();
    if (pos_ >= s_.size()) return fail("expected a value");
    const std::string prefix = key.empty() ? "" : key + ".";
    if (eat('{')) {
      if (eat('}')) return;
      do {
        const std::string k = string();
        if (!eat(':')) return fail("expected ':'");
        value(prefix + k);
      } while (eat(','));
      if (!eat('}')) fail("expected '}'");
    } else if (eat('[')) {
      if (eat(']')) return;
      std::size_t i = 0;
      do value(key + "[" + std::to_string(i++) + "]");
      while (eat(','));
      if (!eat(']')) fail("expected ']'");
    } else if (s_[pos_] == '"') {
      values_[key] = string();
    } else {
      const std::size_t b = pos_;
      while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                  std::string("+-.").find(s_[pos_]) != std::string::npos))
        ++pos_;
      const std::string tok = s_.substr(b, pos_ - b);
      char* end = nullptr;
      std::strtod(tok.c_str(), &end);
      if (tok.empty() || (tok != "true" && tok != "false" && tok != "null" && *end != '\0'))
        return fail("bad literal '" + tok + "'");
      values_[key] = tok;
    }
  }

  std::string s_;
  std::size_t pos_ = 0;
  std::string error_;
  std::map<std::string, std::string> values_;
};

// --- Inputs.

// Unit square (markers 3..6) with a quadrilateral hole (marker 7); nothing octilinear, so the
// hybrid mesher (templates + strip) runs. Area 1 - 0.1225.
const char* kSquareWithHole = R"(# unit square with a hole
8 2 0 1
1 0 0 1
2 1 0 1
3 1 1 1
4 0 1 1
5 0.3 0.35 2
6 0.7 0.3 2
7 0.65 0.7 2
8 0.35 0.65 2
8 1
1 1 2 3
2 2 3 4
3 3 4 5
4 4 1 6   # left side
5 5 6 7
6 6 7 7
7 7 8 7
8 8 5 7
1
1 0.5 0.5
)";
const double kSquareWithHoleArea = 1 - 0.1225;

// A 2.3 x 1.05 rectangle cut by the interior segment x = 1.1 (marker 9) into region 1 (area bound
// 0.01) and region 2 (area bound 0.1); sides: bottom 1, right 2, top 3, left 4.
const char* kRegions = R"(6 2 0 0
1 0 0
2 1.1 0
3 2.3 0
4 2.3 1.05
5 1.1 1.05
6 0 1.05
7 1
1 1 2 1
2 2 3 1
3 3 4 2
4 4 5 3
5 5 6 3
6 6 1 4
7 2 5 9
0
2
1 0.5 0.5 1 0.01
2 1.7 0.5 2 0.1
)";

// Octilinear with integer coordinates: a 16 x 16 square with the corner (16, 16) cut at 45
// degrees and a 4 x 4 hole. Exact mode: every angle 45 or 90. Area 256 - 32 - 16.
const char* kOctilinear = R"(9 2 0 0
1 0 0
2 16 0
3 16 8
4 8 16
5 0 16
6 4 4
7 8 4
8 8 8
9 4 8
9 0
1 1 2
2 2 3
3 3 4
4 4 5
5 5 1
6 6 7
7 7 8
8 8 9
9 9 6
1
1 6 6
)";
const double kOctilinearArea = 208;

// --- Mesh helpers.

double area(const TriMesh& m, const TriMesh::Cell& c) {
  const auto &a = m.vertices[c[0]], &b = m.vertices[c[1]], &d = m.vertices[c[2]];
  return 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
}

double total_area(const TriMesh& m) {
  double s = 0;
  for (const auto& c : m.cells) s += area(m, c);
  return s;
}

double max_edge(const TriMesh& m) {
  double l = 0;
  for (const auto& c : m.cells)
    for (int i = 0; i < 3; ++i) {
      const auto &a = m.vertices[c[i]], &b = m.vertices[c[(i + 1) % 3]];
      l = std::max(l, std::hypot(b[0] - a[0], b[1] - a[1]));
    }
  return l;
}

/// The file that read_mesh reads for an output written as `out` (BASE.node for .node).
struct Format {
  const char* ext;
  std::vector<std::string> files;  // the suffixes written besides the base name
};
const std::vector<Format> kFormats = {{".vtu", {".vtu", "_boundary.vtu", ".pvd"}},
                                      {".msh", {".msh"}},
                                      {".node", {".node", ".ele", ".edge"}},
                                      {".mesh", {".mesh"}}};

class CliMesh : public treemesh::testing::TempDirTest {
 protected:
  Result run(const std::string& args) const {
    return ::run(args, dir().string() + ".stderr");
  }
  std::size_t files_in_dir() const {
    return std::distance(fs::directory_iterator(dir()), fs::directory_iterator());
  }
  FlatJson json(const std::string& name) const { return FlatJson(slurp(path(name))); }

  /// Runs `treemesh mesh IN -o BASE.EXT --stats BASE.EXT.json ARGS` for every format: exit 0,
  /// every output file there, the stats valid and consistent with the file read back. Returns
  /// the meshes read back, in kFormats order, and the last stats.
  std::vector<TriMesh> mesh_all_formats(const std::string& in, const std::string& args,
                                        double min_angle_at_least) {
    std::vector<TriMesh> meshes;
    for (const auto& f : kFormats) {
      SCOPED_TRACE(f.ext);
      const std::string out = path(std::string("out") + f.ext);
      const std::string stats = out + ".json";
      const auto r = run("mesh " + in + " -o " + out + " --stats " + stats + " " + args);
      EXPECT_EQ(r.code, 0) << r.out << r.err;
      EXPECT_NE(r.out.find("is_conforming ok, respects_input ok"), std::string::npos) << r.out;
      // A .vtu opens in ParaView as its collection (volume + boundary); .msh and .mesh in Gmsh
      // (ParaView 5.11 reads neither); TetGen's files get no hint.
      if (f.ext == std::string(".vtu"))
        EXPECT_NE(r.out.find("Open in ParaView: paraview " + path("out.pvd") + "\n"),
                  std::string::npos)
            << r.out;
      else if (f.ext == std::string(".node"))
        EXPECT_EQ(r.out.find("Open in"), std::string::npos) << r.out;
      else
        EXPECT_NE(r.out.find("Open in Gmsh: gmsh " + out + "\n"), std::string::npos) << r.out;
      for (const auto& suffix : f.files)
        EXPECT_TRUE(fs::exists(path("out" + suffix))) << "out" << suffix;
      const FlatJson j(slurp(stats));
      EXPECT_TRUE(j.ok()) << j.error() << "\n" << slurp(stats);
      EXPECT_EQ(j.str("command"), "mesh");
      EXPECT_TRUE(j.flag("checked"));
      EXPECT_TRUE(j.flag("is_conforming")) << j.str("is_conforming_message");
      EXPECT_TRUE(j.flag("respects_input")) << j.str("respects_input_message");
      EXPECT_GE(j.num("quality.min_angle"), min_angle_at_least);
      EXPECT_EQ(j.num("quality.degenerate"), 0);
      EXPECT_EQ(j.num("quality.inverted"), 0);
      for (std::size_t i = 0; i < f.files.size(); ++i)
        EXPECT_EQ(j.str("outputs[" + std::to_string(i) + "]"), path("out" + f.files[i]));
      EXPECT_FALSE(j.has("outputs[" + std::to_string(f.files.size()) + "]"));
      const TriMesh m = treemesh::io::read_mesh<2>(out);
      EXPECT_EQ(double(m.vertices.size()), j.num("vertices"));
      EXPECT_EQ(double(m.cells.size()), j.num("triangles"));
      EXPECT_EQ(double(m.boundary.size()), j.num("boundary_edges"));
      EXPECT_EQ(double(m.cells.size()), j.num("quality.cells"));
      meshes.push_back(m);
    }
    return meshes;
  }
};

// --- mesh: good inputs.

TEST_F(CliMesh, square_with_hole_in_every_format_reads_back_to_the_stats) {
  const auto in = write("hole.poly", kSquareWithHole);
  const auto meshes = mesh_all_formats(in, "", 30.0);
  const FlatJson j = json("out.mesh.json");
  EXPECT_EQ(j.str("exact"), "false");
  EXPECT_EQ(j.num("input_pslg.vertices"), 8);
  EXPECT_EQ(j.num("input_pslg.segments"), 8);
  EXPECT_EQ(j.num("input_pslg.holes"), 1);
  EXPECT_EQ(j.num("small_input_angles.count"), 0);
  EXPECT_GT(j.num("strip_triangles"), 0);
  std::set<int> markers;
  for (const auto& m : meshes) {
    EXPECT_NEAR(total_area(m), kSquareWithHoleArea, 1e-12);  // the hole stays empty
    EXPECT_EQ(m.vertices, meshes[0].vertices);               // every format, the same mesh
    EXPECT_EQ(m.cells, meshes[0].cells);
    markers.insert(m.boundary_marker.begin(), m.boundary_marker.end());
  }
  EXPECT_EQ(markers, (std::set<int>{3, 4, 5, 6, 7}));
}

TEST_F(CliMesh, max_size_bounds_every_edge) {
  const auto in = write("hole.poly", kSquareWithHole);
  const auto meshes = mesh_all_formats(in, "--max-size 0.05", 30.0);
  EXPECT_EQ(json("out.msh.json").num("max_size"), 0.05);
  EXPECT_LE(max_edge(meshes[1]), 0.05);
  EXPECT_GT(meshes[1].cells.size(), 500u);
}

TEST_F(CliMesh, regions_area_bounds_and_markers_survive_in_every_format) {
  const auto in = write("regions.poly", kRegions);
  const auto meshes = mesh_all_formats(in, "", 30.0);
  EXPECT_EQ(json("out.vtu.json").num("input_pslg.regions"), 2);
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    SCOPED_TRACE(kFormats[k].ext);
    const TriMesh& m = meshes[k];
    EXPECT_NEAR(total_area(m), 2.3 * 1.05, 1e-12);
    ASSERT_EQ(m.cell_region.size(), m.cells.size());
    std::size_t wrong_region = 0, too_big = 0;
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      double cx = 0;
      for (auto v : m.cells[c]) cx += m.vertices[v][0] / 3;
      const int region = cx < 1.1 ? 1 : 2;
      wrong_region += m.cell_region[c] != region;
      too_big += area(m, m.cells[c]) > (region == 1 ? 0.01 : 0.1) * (1 + 1e-12);
    }
    EXPECT_EQ(wrong_region, 0u);
    EXPECT_EQ(too_big, 0u);
    // Each boundary edge carries the marker of the input segment it lies on.
    ASSERT_EQ(m.boundary_marker.size(), m.boundary.size());
    std::size_t wrong_marker = 0;
    std::set<int> seen;
    for (std::size_t e = 0; e < m.boundary.size(); ++e) {
      const auto &a = m.vertices[m.boundary[e][0]], &b = m.vertices[m.boundary[e][1]];
      int marker = -1;
      if (a[1] == 0 && b[1] == 0) marker = 1;
      if (a[0] == 2.3 && b[0] == 2.3) marker = 2;
      if (a[1] == 1.05 && b[1] == 1.05) marker = 3;
      if (a[0] == 0 && b[0] == 0) marker = 4;
      if (a[0] == 1.1 && b[0] == 1.1) marker = 9;
      wrong_marker += m.boundary_marker[e] != marker;
      seen.insert(m.boundary_marker[e]);
    }
    EXPECT_EQ(wrong_marker, 0u);
    EXPECT_EQ(seen, (std::set<int>{1, 2, 3, 4, 9}));
  }
  // The files themselves, not only our reader: Gmsh physical groups (tag = id + 1, named) and
  // Triangle's region attribute / edge marker columns.
  const std::string msh = slurp(path("out.msh"));
  for (const char* name : {"2 2 \"region_1\"", "2 3 \"region_2\"", "1 2 \"marker_1\"",
                           "1 10 \"marker_9\""})
    EXPECT_NE(msh.find(name), std::string::npos) << name;
  const auto last_columns = [](const std::string& text) {
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // the "# ..." comment
    std::getline(lines, line);  // the header
    std::set<std::string> last;
    while (std::getline(lines, line)) {
      std::istringstream f(line);
      std::string tok, prev;
      while (f >> tok) prev = tok;
      if (!prev.empty()) last.insert(prev);
    }
    return last;
  };
  EXPECT_EQ(last_columns(slurp(path("out.ele"))), (std::set<std::string>{"1", "2"}));
  EXPECT_EQ(last_columns(slurp(path("out.edge"))),
            (std::set<std::string>{"1", "2", "3", "4", "9"}));
}

TEST_F(CliMesh, octilinear_integer_input_goes_exact) {
  const auto in = write("octi.poly", kOctilinear);
  const auto meshes = mesh_all_formats(in, "", 45.0);
  const FlatJson j = json("out.node.json");
  EXPECT_EQ(j.str("exact"), "true");
  EXPECT_NEAR(j.num("quality.min_angle"), 45, 1e-9);
  EXPECT_NEAR(j.num("quality.max_angle"), 90, 1e-9);
  EXPECT_EQ(j.num("strip_triangles"), 0);
  EXPECT_EQ(j.num("template_triangles"), j.num("triangles"));
  for (const auto& m : meshes) EXPECT_NEAR(total_area(m), kOctilinearArea, 1e-9);
  const auto r = run("mesh " + in + " -o " + path("o.msh"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("exact"), std::string::npos) << r.out;
}

TEST_F(CliMesh, order_2_writes_six_node_triangles_with_midpoints) {
  const auto in = write("octi.poly", kOctilinear);
  auto r = run("mesh " + in + " -q --order 2 -o " + path("q.msh"));
  ASSERT_EQ(r.code, 0) << r.err;
  // Gmsh MSH 4.1: node blocks, then element blocks of type 9 (6-node triangle: v0 v1 v2 e01 e12
  // e20); every midpoint node is the mean of its edge's corners.
  std::istringstream msh(slurp(path("q.msh")));
  std::string word;
  while (msh >> word && word != "$Nodes") {
  }
  std::size_t blocks = 0, count = 0, lo = 0, hi = 0;
  msh >> blocks >> count >> lo >> hi;
  std::map<std::size_t, std::array<double, 3>> xyz;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::size_t dim = 0, tag = 0, param = 0, n = 0;
    msh >> dim >> tag >> param >> n;
    std::vector<std::size_t> tags(n);
    for (auto& t : tags) msh >> t;
    for (auto t : tags) msh >> xyz[t][0] >> xyz[t][1] >> xyz[t][2];
  }
  while (msh >> word && word != "$Elements") {
  }
  msh >> blocks >> count >> lo >> hi;
  std::size_t tri6 = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::size_t dim = 0, tag = 0, type = 0, n = 0;
    msh >> dim >> tag >> type >> n;
    ASSERT_EQ(type, 9u);
    for (std::size_t e = 0; e < n; ++e) {
      std::array<std::size_t, 7> v{};
      for (auto& x : v) msh >> x;
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 2; ++c)
          EXPECT_NEAR(xyz[v[4 + k]][c], 0.5 * (xyz[v[1 + k]][c] + xyz[v[1 + (k + 1) % 3]][c]), 1e-12);
      ++tri6;
    }
  }
  EXPECT_GT(tri6, 10u);
  EXPECT_EQ(tri6, count);
  r = run("mesh " + in + " -q --order 2 -o " + path("q.vtu"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(path("q.vtu")).find("NumberOfCells=\"" + std::to_string(tri6) + "\""),
            std::string::npos);
  // Unsupported with --order 2: Medit .mesh; out-of-range orders. Nothing written.
  const auto before = files_in_dir();
  r = run("mesh " + in + " --order 2 -o " + path("q.mesh"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--order 2"), std::string::npos) << r.err;
  r = run("mesh " + in + " --order 3 -o " + path("q3.vtu"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(files_in_dir(), before);
}

TEST_F(CliMesh, point_file_every_point_is_a_vertex_inside_the_grown_box) {
  std::ostringstream text;
  for (int i = 0; i < 25; ++i)  // a deterministic scatter in [0, 3] x [0, 2]
    text << 3.0 * std::fmod(0.618034 * i, 1.0) << " " << 2.0 * std::fmod(0.414214 * i + 0.1, 1.0)
         << "\n";
  const auto in = write("pts.xyz", "# x y\n" + text.str());
  std::vector<std::array<double, 2>> xy;  // the points as the file says them
  std::istringstream back(text.str());
  for (std::array<double, 2> q; back >> q[0] >> q[1];) xy.push_back(q);
  ASSERT_EQ(xy.size(), 25u);
  const auto meshes = mesh_all_formats(in, "", 30.0);
  const FlatJson j = json("out.msh.json");
  EXPECT_EQ(j.num("input_pslg.vertices"), 25 + 4);  // the points and the box corners
  EXPECT_EQ(j.num("input_pslg.segments"), 4);
  for (const auto& m : meshes) {
    std::set<std::array<double, 2>> verts;
    for (const auto& v : m.vertices) verts.insert({v[0], v[1]});
    std::size_t missing = 0;
    for (const auto& q : xy) missing += verts.count(q) == 0;
    EXPECT_EQ(missing, 0u);
    EXPECT_EQ(std::set<int>(m.boundary_marker.begin(), m.boundary_marker.end()),
              std::set<int>{1});
  }
}

TEST_F(CliMesh, point_set_inside_a_domain_outline) {
  const auto in = write("pts.xyz", "0.1 0.2\n0.5 0.7\n0.9 0.3\n");
  const auto dom = write("dom.poly",
                         "4 2 0 0\n1 -1 -1\n2 2 -1\n3 2 2\n4 -1 2\n4 1\n1 1 2 5\n2 2 3 5\n"
                         "3 3 4 5\n4 4 1 5\n0\n");
  const auto meshes = mesh_all_formats(in, "--domain " + dom, 30.0);
  for (const auto& m : meshes) {
    EXPECT_NEAR(total_area(m), 9, 1e-12);
    EXPECT_EQ(std::set<int>(m.boundary_marker.begin(), m.boundary_marker.end()),
              std::set<int>{5});
  }
  // --domain is for point sets only.
  const auto r = run("mesh " + dom + " --domain " + dom + " -o " + path("x.msh"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--domain"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("x.msh")));
}

TEST_F(CliMesh, open_polyline_needs_convex_hull) {
  const auto in = write("open.poly", "3 2 0 0\n1 0 0\n2 1 0.1\n3 2 0.7\n2 0\n1 1 2\n2 2 3\n0\n");
  auto r = run("mesh " + in + " -o " + path("o.vtu") + " --stats " + path("o.json"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("open.poly"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--convex-hull"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 1u);
  r = run("mesh " + in + " -c -o " + path("o.vtu") + " --stats " + path("o.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const FlatJson j = json("o.json");
  EXPECT_TRUE(j.flag("is_conforming"));
  EXPECT_TRUE(j.flag("respects_input"));
  // With -c the hull edges are segments: its two thin corners, at (0, 0) and (2, 0.7), are the
  // small input angles, and no mesh that keeps them does better.
  constexpr double kDeg = 180 / 3.14159265358979323846;
  const double at_0 = (std::atan2(0.7, 2) - std::atan2(0.1, 1)) * kDeg;
  const double at_2 = (std::atan2(0.6, 1) - std::atan2(0.7, 2)) * kDeg;
  EXPECT_EQ(j.num("small_input_angles.count"), 2);
  EXPECT_NEAR(j.num("small_input_angles.smallest"), std::min(at_0, at_2), 1e-6);
  EXPECT_LE(j.num("quality.min_angle"), std::min(at_0, at_2) + 1e-6);
  EXPECT_EQ(j.num("small_input_angles.triangles_near"), j.num("triangles"));  // all of them
  EXPECT_EQ(j.num("small_input_angles.min_angle_elsewhere"), 0);             // none elsewhere
  const TriMesh m = treemesh::io::read_mesh<2>(path("o.vtu"));
  EXPECT_EQ(double(m.cells.size()), j.num("triangles"));
  EXPECT_NEAR(total_area(m), 0.25, 1e-12);  // the hull triangle (0,0) (1,0.1) (2,0.7)
  EXPECT_TRUE(fs::exists(path("o_boundary.vtu")));
  EXPECT_TRUE(fs::exists(path("o.pvd")));
}

TEST_F(CliMesh, small_input_angle_is_reported_and_quality_holds_away_from_it) {
  // The unit-ish square [0, 2]^2 with a thin spike (5.7 degrees at its tip (3, 1.05)).
  const auto in = write("spike.poly",
                        "7 2 0 0\n1 0 0\n2 2 0\n3 2 1\n4 3 1.05\n5 2 1.1\n6 2 2\n7 0 2\n"
                        "7 0\n1 1 2\n2 2 3\n3 3 4\n4 4 5\n5 5 6\n6 6 7\n7 7 1\n0\n");
  const auto meshes = mesh_all_formats(in, "", 0.0);
  const FlatJson j = json("out.vtu.json");
  const double tip = 2 * std::atan(0.05) * 180 / 3.14159265358979323846;
  EXPECT_EQ(j.num("small_input_angles.count"), 1);
  EXPECT_NEAR(j.num("small_input_angles.smallest"), tip, 1e-6);
  EXPECT_LE(j.num("quality.min_angle"), tip + 1e-6);
  EXPECT_GT(j.num("small_input_angles.triangles_near"), 0);
  EXPECT_LT(j.num("small_input_angles.triangles_near"), j.num("triangles"));
  EXPECT_GE(j.num("small_input_angles.min_angle_elsewhere"), 30);
  for (const auto& m : meshes) EXPECT_NEAR(total_area(m), 4 + 0.05, 1e-12);
  const auto r = run("mesh " + in + " -o " + path("o.msh"));
  EXPECT_NE(r.out.find("1 input angle(s) below 60 deg"), std::string::npos) << r.out;
}

// --- mesh: bad inputs and options. Each: its exit code, stderr naming the file (and line), and
// nothing written: the directory holds only the inputs (no output, stats or temporary).

struct BadCase {
  const char* name;
  const char* file;     // input file name ("" = the good square)
  const char* content;  // nullptr: do not create the input
  const char* args;     // after "mesh INPUT"; OUT = the output path, DIR = the test directory
  int code;
  std::vector<const char*> needles;  // in stderr
};

const char* kGoodSquare =
    "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n";

const std::vector<BadCase> kBadCases = {
    {"bad_number", "badnum.poly",
     "4 2 0 0\n1 0 0\n2 1 x\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n", "", 3,
     {"badnum.poly:3:", "'x'"}},
    {"too_few_fields", "few.poly",
     "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2\n3 3 4\n4 4 1\n0\n", "", 3,
     {"few.poly:8:", "segment 2"}},
    {"segment_names_missing_vertex", "missv.poly",
     "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 7\n4 4 1\n0\n", "", 3,
     {"missv.poly:9:", "vertex 7"}},
    {"crossing_segments", "cross.poly",
     "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 3\n2 2 4\n3 1 2\n4 3 4\n0\n", "", 3,
     {"cross.poly:7:", "crosses segment 2 (line 8)"}},
    {"nan_coordinate", "nan.poly",
     "4 2 0 0\n1 0 0\n2 1 0\n3 nan 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n", "", 3,
     {"nan.poly:4:", "nan"}},
    {"nan_in_point_file", "nan.xyz", "0 0\n1 1\n0.5 nan\n", "", 3, {"nan.xyz:3"}},
    {"empty_file", "empty.poly", "# only a comment\n\n", "", 3, {"empty.poly", "empty"}},
    {"empty_point_file", "empty.xyz", "", "", 3, {"empty.xyz"}},
    {"missing_input", "missing.poly", nullptr, "", 4, {"missing.poly"}},
    {"missing_output_directory", "", kGoodSquare, "-o DIR/no/such/o.vtu", 4,
     {"no/such", "does not exist"}},
    {"missing_stats_directory", "", kGoodSquare, "--stats DIR/nodir/s.json", 4,
     {"nodir", "does not exist"}},
    {"stats_path_is_a_directory", "", kGoodSquare, "--stats DIR", 4, {"cannot write"}},
    {"unknown_output_extension", "", kGoodSquare, "-o DIR/o.stl", 2, {"o.stl", ".stl"}},
    {"negative_max_size", "", kGoodSquare, "--max-size -1", 2, {"--max-size"}},
    {"nan_max_size", "", kGoodSquare, "--max-size nan", 2, {"--max-size"}},
    {"min_angle_too_large", "", kGoodSquare, "--min-angle 50", 2, {"--min-angle"}},
    // Outside the mesher's coordinate range (geometry/coordinate_range.h): refused, named.
    {"coordinates_of_1e200", "big.off",
     "OFF\n4 4 0\n0 0 0\n1e200 0 0\n0 1e200 0\n0 0 1e200\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "",
     3, {"vertex 1", "coordinate range", "1e100"}},
    {"point_set_with_an_outlier_at_1e300", "outlier.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1e300 0.5 0.5\n",
     "", 3, {"point 4", "coordinate range"}},
    {"a_micron_model_a_million_away", "far.off",
     "OFF\n4 4 0\n1e6 1e6 1e6\n1.000000000001e6 1e6 1e6\n1e6 1.000000000001e6 1e6\n1e6 1e6 1.000000000001e6\n"
     "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "", 3, {"significant digits"}},
    // The library names its parameter (min_size), the CLI adds the option.
    {"surface_smaller_than_a_cell", "tiny.off",
     "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n", "--min-size 10",
     3, {"lower min_size (--min-size)"}},
    {"nan_margin", "pts.xyz", "0 0\n1 1\n0 1\n", "--margin nan", 2, {"--margin"}},
    {"domain_for_a_poly", "", kGoodSquare, "--domain DIR/sq.poly", 2, {"--domain"}},
    {"no_output", "", kGoodSquare, "NOOUT", 2, {"--output"}},
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class CliMeshBad : public CliMesh, public ::testing::WithParamInterface<BadCase> {};

TEST_P(CliMeshBad, exits_with_its_code_names_the_file_and_writes_nothing) {
  const BadCase& c = GetParam();
  const std::string file = *c.file ? c.file : "sq.poly";
  std::size_t inputs = 0;
  if (c.content) {
    write(file, c.content);
    ++inputs;
  }
  std::string args = c.args;
  const auto subst = [&](const std::string& what, const std::string& by) {
    for (auto p = args.find(what); p != std::string::npos; p = args.find(what, p + by.size()))
      args.replace(p, what.size(), by);
  };
  subst("DIR", dir().string());
  std::string out = " -o " + path("o.vtu");
  if (args.find("-o ") != std::string::npos) out.clear();
  if (args == "NOOUT") args = out = "";
  if (args.find("--stats") == std::string::npos && !out.empty())
    out += " --stats " + path("s.json");
  const auto r = run("mesh " + path(file) + out + " " + args);
  EXPECT_EQ(r.code, c.code) << r.out << r.err;
  for (const char* n : c.needles)
    EXPECT_NE(r.err.find(n), std::string::npos) << n << " in " << r.err;
  if (c.code != 2) {
    EXPECT_NE(r.err.find("treemesh: error: "), std::string::npos) << r.err;
  }
  EXPECT_EQ(r.out, "");  // no partial summary either
  EXPECT_EQ(files_in_dir(), inputs);
}

INSTANTIATE_TEST_SUITE_P(Cases, CliMeshBad, ::testing::ValuesIn(kBadCases),
                         [](const auto& info) { return std::string(info.param.name); });

// --- quality.

class CliQuality : public CliMesh {
 protected:
  /// Meshes kRegions to out.EXT (every format) with stats; returns the stats of the .vtu run.
  FlatJson mesh_regions() {
    const auto in = write("regions.poly", kRegions);
    for (const auto& f : kFormats) {
      const auto r = run("mesh " + in + " -q -o " + path(std::string("out") + f.ext) +
                         " --stats " + path("stats.json"));
      EXPECT_EQ(r.code, 0) << r.err;
    }
    return json("stats.json");
  }
};

TEST_F(CliQuality, reports_every_format_written_by_mesh) {
  const FlatJson s = mesh_regions();
  std::ostringstream counts;
  counts << "(2D, " << s.str("vertices") << " vertices, " << s.str("triangles") << " triangles, "
         << s.str("boundary_edges") << " boundary facets)";
  char min_angle[32];
  std::snprintf(min_angle, sizeof min_angle, "min %.2f,", s.num("quality.min_angle"));
  for (const char* ext : {".vtu", ".msh", ".node", ".ele", ".mesh"}) {
    SCOPED_TRACE(ext);
    const auto r = run("quality " + path(std::string("out") + ext));
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_NE(r.out.find(counts.str()), std::string::npos) << counts.str() << " in " << r.out;
    EXPECT_NE(r.out.find(min_angle), std::string::npos) << min_angle << " in " << r.out;
    EXPECT_NE(r.out.find("is_conforming ok"), std::string::npos) << r.out;
  }
}

TEST_F(CliQuality, json_on_stdout_and_to_a_file) {
  const FlatJson s = mesh_regions();
  for (const auto& f : kFormats) {
    SCOPED_TRACE(f.ext);
    const auto r = run("quality " + path(std::string("out") + f.ext) + " --json");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const FlatJson j(r.out);  // stdout is the JSON alone
    ASSERT_TRUE(j.ok()) << j.error() << "\n" << r.out;
    EXPECT_EQ(j.str("command"), "quality");
    EXPECT_EQ(j.num("dim"), 2);
    EXPECT_TRUE(j.flag("is_conforming"));
    EXPECT_EQ(j.num("quality.cells"), s.num("triangles"));
    EXPECT_EQ(j.num("quality.vertices"), s.num("vertices"));
    EXPECT_EQ(j.num("boundary_facets"), s.num("boundary_edges"));
    // Coordinates round-trip exactly, so the angles are the same to the printed digits.
    EXPECT_EQ(j.str("quality.min_angle"), s.str("quality.min_angle"));
    EXPECT_EQ(j.str("quality.max_angle"), s.str("quality.max_angle"));
  }
  const auto r = run("quality " + path("out.msh") + " --json " + path("q.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("is_conforming ok"), std::string::npos) << r.out;  // summary too
  const FlatJson j = json("q.json");
  EXPECT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.str("quality.min_angle"), s.str("quality.min_angle"));
}

TEST_F(CliQuality, malformed_mesh_exits_3_naming_file_and_line) {
  mesh_regions();
  // A node tag that is not a number, in an otherwise good ASCII .msh: the first node reference
  // of the first element.
  ASSERT_EQ(run("mesh " + path("regions.poly") + " -q --msh-ascii -o " + path("out.msh")).code, 0);
  std::string msh = slurp(path("out.msh"));
  const auto el = msh.find("$Elements\n");
  ASSERT_NE(el, std::string::npos);
  auto p = msh.find('\n', el + 10);      // end of "numBlocks numElements min max"
  p = msh.find('\n', p + 1);             // end of the first block header
  const auto sp = msh.find(' ', p + 1);  // after the first element tag
  msh.replace(sp + 1, msh.find(' ', sp + 1) - sp - 1, "zz");
  const int line_no = int(std::count(msh.begin(), msh.begin() + long(sp), '\n')) + 1;
  write("bad.msh", msh);
  auto r = run("quality " + path("bad.msh") + " --json " + path("q.json"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("bad.msh:" + std::to_string(line_no) + ":"), std::string::npos)
      << "line " << line_no << ": " << r.err;
  EXPECT_NE(r.err.find("'zz'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("q.json")));
  // A Medit triangle naming a vertex that does not exist.
  write("bad.mesh",
        "MeshVersionFormatted 2\nDimension 2\nVertices\n3\n0 0 0\n1 0 0\n0 1 0\nTriangles\n1\n"
        "1 2 9 0\nEnd\n");
  r = run("quality " + path("bad.mesh"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("bad.mesh:10:"), std::string::npos) << r.err;
  // Triangle files: an .ele line short of a vertex.
  write("bad.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  write("bad.ele", "1 3 0\n1 1 2\n");
  r = run("quality " + path("bad.node"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("bad.ele:2"), std::string::npos) << r.err;
  // Not XML at all, and empty.
  write("bad.vtu", "garbage\n");
  r = run("quality " + path("bad.vtu"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("bad.vtu"), std::string::npos) << r.err;
  write("empty.msh", "");
  r = run("quality " + path("empty.msh"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("empty.msh"), std::string::npos) << r.err;
}

TEST_F(CliQuality, missing_file_exits_4_and_unknown_extension_2) {
  auto r = run("quality " + path("missing.msh"));
  EXPECT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_NE(r.err.find("missing.msh"), std::string::npos) << r.err;
  r = run("quality " + path("missing.node") + " --json");
  EXPECT_EQ(r.code, 4) << r.out << r.err;
  EXPECT_EQ(r.out, "");
  const auto poly = write("sq.poly", kGoodSquare);
  r = run("quality " + poly);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(r.err.find(".poly"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 1u);
}

// --bin-width NaN passed CLI11's Range check (every comparison with NaN is false), so the mesh was
// read before the library refused the width; now the command line refuses it at once (found
// while writing tests/fuzz/fuzz_cli_sizes.cpp, which holds every range to number_in).
TEST_F(CliQuality, nan_bin_width_is_a_usage_error_before_the_mesh_is_read) {
  for (const char* w : {"nan", "-nan", "inf", "0", "181"}) {
    const auto r = run("quality " + path("missing.msh") + " --bin-width " + w);
    EXPECT_EQ(r.code, 2) << w << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("--bin-width"), std::string::npos) << w << ": " << r.err;
  }
}

TEST_F(CliQuality, non_conforming_mesh_is_reported) {
  // Three triangles on one edge.
  write("nc.mesh",
        "MeshVersionFormatted 2\nDimension 2\nVertices\n5\n0 0 0\n1 0 0\n0.5 1 0\n0.5 -1 0\n"
        "0.5 2 0\nTriangles\n3\n1 2 3 0\n2 1 4 0\n1 2 5 0\nEnd\n");
  auto r = run("quality " + path("nc.mesh"));
  EXPECT_EQ(r.code, 5) << r.out << r.err;  // the validator's verdict (cli_support.h kCheckFailed)
  EXPECT_NE(r.out.find("is_conforming FAILED"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shared by 3"), std::string::npos) << r.out;
  r = run("quality " + path("nc.mesh") + " --json");
  EXPECT_EQ(r.code, 5);
  const FlatJson j(r.out);
  EXPECT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.str("is_conforming"), "false");
  EXPECT_TRUE(j.has("is_conforming_message"));
  EXPECT_EQ(j.num("quality.cells"), 3);
  r = run("quality " + path("nc.mesh") + " --no-check");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

}  // namespace

// --- mesh: 3D closed surfaces (octree + graded BCC lattice + isosurface stuffing).

namespace {
// A closed octahedron, outward, with two OBJ groups (upper and lower half).
constexpr const char* kOctahedronObj =
    "# octahedron\n"
    "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
    "g upper\n"
    "f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\n"
    "g lower\n"
    "f 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
}  // namespace

TEST_F(CliMesh, closed_surface_in_every_format_within_the_proven_range) {
  const auto in = write("octa.obj", kOctahedronObj);
  std::size_t tets = 0;
  for (const char* ext : {".vtu", ".msh", ".node", ".mesh"}) {
    SCOPED_TRACE(ext);
    const std::string out = path(std::string("oct") + ext);
    const auto r = run("mesh " + in + " -o " + out + " --min-size 0.15 --stats " + out + ".json");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("is_conforming ok"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("[9.3171, 161.6432] deg: held"), std::string::npos) << r.out;
    const FlatJson j(slurp(out + ".json"));
    ASSERT_TRUE(j.ok()) << j.error();
    EXPECT_EQ(j.num("dim"), 3);
    EXPECT_TRUE(j.flag("is_conforming"));
    EXPECT_TRUE(j.flag("within_proven_range"));
    EXPECT_GE(j.num("quality.min_angle"), 9.3171);
    EXPECT_LE(j.num("quality.max_angle"), 161.6432);
    EXPECT_EQ(j.num("finest_side"), 0.125);
    const auto m = treemesh::io::read_mesh<3>(out);
    EXPECT_EQ(double(m.cells.size()), j.num("tetrahedra"));
    EXPECT_EQ(double(m.boundary.size()), j.num("boundary_triangles"));
    if (tets) {
      EXPECT_EQ(m.cells.size(), tets);
    }
    tets = m.cells.size();
    // The two OBJ groups become two boundary tags.
    std::set<int> tags(m.boundary_marker.begin(), m.boundary_marker.end());
    EXPECT_EQ(tags.size(), 2u);
  }
  EXPECT_TRUE(fs::exists(path("oct.face")));
}

TEST_F(CliMesh, bad_surfaces_and_3d_options) {
  // An open surface: one face of the octahedron missing.
  std::string open = kOctahedronObj;
  open = open.substr(0, open.rfind("f 1 4 6"));
  const auto in = write("open.obj", open);
  auto r = run("mesh " + in + " -o " + path("o.vtu"));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("open.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hole"), std::string::npos) << r.err;
  const auto good = write("octa.obj", kOctahedronObj);
  r = run("mesh " + good + " -o " + path("o.vtu") + " --preset bogus");
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("mesh " + good + " -o " + path("o.vtu") + " --min-size -1");
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("mesh " + good + " -o " + path("o.vtu") + " --convex-hull");
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("mesh " + good + " -o " + path("o.vtu") + " --min-size 1e-9");
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("mesh " + good + " -o " + path("o.vtu") + " --thin-levels 9");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--thin-levels"), std::string::npos) << r.err;
  r = run("mesh " + good + " -o " + path("o.vtu") + " --thin-levels 1 --max-deviation -0.5");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--max-deviation"), std::string::npos) << r.err;
  // The two optional rules work through the refinement levels (and the features): without
  // them, a clear error rather than an option that silently does nothing.
  r = run("mesh " + good + " -o " + path("o.vtu") + " --max-deviation 0.3");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("needs --thin-levels"), std::string::npos) << r.err;
  r = run("mesh " + good + " -o " + path("o.vtu") + " --thin-levels 1 --close-features" +
          " --boundary smooth");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--boundary exact"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 2u);  // the inputs only: nothing half-written
  // Without --boundary a surface without groups gets the smooth boundary: the error says why.
  const std::string torus = std::string(treemesh::testing::source_dir()) + "/meshes/torus.off";
  r = run("mesh " + torus + " -o " + path("o.vtu") + " --thin-levels 1 --close-features");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("no boundary groups"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 2u);
  // The octahedron has no thin part: the summary says so, the mesh is the same.
  r = run("mesh " + good + " -o " + path("t.vtu") + " --thin-levels 2 --stats " + path("t.json"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("0 triangles (0 pieces) closer than 2 cells"), std::string::npos) << r.out;
  EXPECT_NE(slurp(path("t.json")).find("\"thin\": {\"levels\": 2"), std::string::npos);
  // Its 109.5-degree edges are creases at the default feature angle, not bends; at a feature
  // angle of 120 degrees and --max-deviation they are, and the cells along them are refined.
  r = run("mesh " + good + " -o " + path("b.vtu") +
          " --boundary exact --feature-angle 120 --thin-levels 1 --max-deviation 0.3 --stats " +
          path("b.json"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const FlatJson b = json("b.json");
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_GT(b.num("thin.deviation_splits"), 0);
  EXPECT_EQ(b.num("thin.deviation_splits"), b.num("thin.splits"));
  EXPECT_EQ(b.num("thin.max_deviation"), 0.3);
  // Its edges meet at 60 and 90 degrees in its corners only: no curves close to each other.
  r = run("mesh " + good + " -o " + path("c.vtu") +
          " --boundary exact --thin-levels 1 --close-features --stats " + path("c.json"));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const FlatJson c = json("c.json");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(c.num("thin.close_feature_pieces"), 0);
}

TEST_F(CliMesh, exact_boundary_on_the_duct_names_its_groups_and_reports_the_contract) {
  const std::string in = std::string(treemesh::testing::source_dir()) + "/meshes/duct.obj";
  const auto r = run("mesh " + in + " --boundary exact --min-size 0.0625 -o " + path("d.msh") +
                     " --stats " + path("d.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("corners 8/8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("contract "), std::string::npos) << r.out;
  const FlatJson j = json("d.json");
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.str("boundary"), "exact");
  EXPECT_EQ(j.num("exact_boundary.corners_matched"), 8);
  EXPECT_GE(j.num("exact_boundary.band_min_dihedral"), 1 - 1e-9);
  EXPECT_TRUE(j.flag("within_proven_range"));  // away from the feature band
  const std::string msh = slurp(path("d.msh"));
  for (const char* name : {"\"inlet\"", "\"outlet\"", "\"wall\""})
    EXPECT_NE(msh.find(name), std::string::npos) << name;
  // Options that do not apply.
  EXPECT_EQ(run("mesh " + in + " --boundary smooth --feature-edges x.txt -o " + path("e.vtu")).code,
            2);
  const std::string poly = write("sq.poly", "4 2 0 0\n1 0 0\n2 1 0\n3 1 1\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n");
  EXPECT_EQ(run("mesh " + poly + " --boundary exact -o " + path("p.vtu")).code, 2);
  EXPECT_EQ(run("mesh " + in + " --boundary rounded -o " + path("q.vtu")).code, 2);
}

/// Without --boundary, a surface whose groups meet along edges (the duct's inlet, outlet and
/// wall) gets the exact boundary, and the summary and the stats say it was the default; one
/// without groups or creases (torus.off) the smooth one, one with a designed part's creases
/// (bracket.off) the exact one; --boundary smooth still rounds the duct.
TEST_F(CliMesh, the_exact_boundary_is_the_default_for_surfaces_with_boundary_groups) {
  const std::string src = treemesh::testing::source_dir();
  auto r = run("mesh " + src + "/meshes/duct.obj --min-size 0.125 -o " + path("d.vtu") +
               " --stats " + path("d.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("the default for this input: 8 edges between boundary groups"),
            std::string::npos)
      << r.out;
  FlatJson j = json("d.json");
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.str("boundary"), "exact");
  EXPECT_TRUE(j.flag("boundary_by_default"));
  EXPECT_EQ(j.num("group_border_edges"), 8);
  EXPECT_TRUE(j.flag("exact_boundary.contract_ok"));
  // The issue's angle target for this input (its creases are 90 degrees: 18 / 150), held
  // exactly when the quality says so, and named in the summary.
  EXPECT_EQ(j.num("exact_boundary.target_min_dihedral"), 18);
  EXPECT_EQ(j.num("exact_boundary.target_max_dihedral"), 150);
  EXPECT_FALSE(j.flag("exact_boundary.target_by_crease"));
  EXPECT_EQ(j.flag("exact_boundary.target_held"),
            j.num("quality.min_angle") >= 18 && j.num("quality.max_angle") <= 150);
  EXPECT_NE(r.out.find("target   every tet within [18.00, 150] deg: "), std::string::npos) << r.out;
  EXPECT_EQ(run("mesh " + src + "/meshes/duct.obj --release-rounds 9 -o " + path("x.vtu")).code, 2);
  r = run("mesh " + src + "/meshes/duct.obj --min-size 0.125 --boundary smooth -o " +
          path("s.vtu") + " --stats " + path("s.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  j = json("s.json");
  EXPECT_EQ(j.str("boundary"), "smooth");
  EXPECT_FALSE(j.flag("boundary_by_default"));
  r = run("mesh " + src + "/meshes/torus.off -o " + path("t.vtu") + " --stats " + path("t.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  j = json("t.json");
  EXPECT_EQ(j.str("boundary"), "smooth");
  EXPECT_TRUE(j.flag("boundary_by_default"));
  EXPECT_EQ(j.num("group_border_edges"), 0);
  EXPECT_EQ(r.out.find("the default for this input"), std::string::npos) << r.out;
  EXPECT_EQ(j.str("boundary_reason"), "no feature curves, no boundary groups");
  // Without groups, creases spaced like a designed part's (the bracket: 14 curves, a corner
  // every 35.5 cells of them) make the exact boundary the default too (boundary_choice.h).
  r = run("mesh " + src + "/meshes/bracket.off -o " + path("b.vtu") + " --stats " + path("b.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  j = json("b.json");
  EXPECT_EQ(j.str("boundary"), "exact");
  EXPECT_TRUE(j.flag("boundary_by_default"));
  EXPECT_EQ(j.num("group_border_edges"), 0);
  EXPECT_LT(j.num("feature_corners_per_cell"), 0.25);
  EXPECT_NE(r.out.find("the default for this input: 14 feature curves, a corner every 35.5 cells"),
            std::string::npos)
      << r.out;
  EXPECT_TRUE(j.flag("exact_boundary.contract_ok"));
}

TEST_F(CliMesh, compare_with_tetgen_side_by_side) {
  const auto in = write("octa.obj", kOctahedronObj);
  const auto r = run("compare " + in + " --min-size 0.25 -o " + dir().string() + " --json " + path("c.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("tetgen -pq1.414"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("speed ratio"), std::string::npos) << r.out;
  for (const char* f : {"treemesh.vtu", "tetgen.vtu", "tetgen-matched.vtu"}) EXPECT_TRUE(fs::exists(path(f))) << f;
  EXPECT_EQ(slurp(path("dihedrals.png")).substr(0, 4), "\x89PNG");
  EXPECT_NE(r.out.find("radius ratio, % of tets per bin"), std::string::npos) << r.out;
  const FlatJson j = json("c.json");
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_GT(j.num("treemesh.tets"), 0);
  EXPECT_GT(j.num("tetgen -pq1.414.tets"), 0);
  EXPECT_GE(j.num("treemesh.quality.min_angle"), 9.3171);
  EXPECT_GT(j.num("treemesh.peak_bytes"), 0);
  double in_bins = 0;
  for (int k = 0; k < 10; ++k) in_bins += j.num("treemesh.radius_ratio_histogram[" + std::to_string(k) + "]");
  EXPECT_EQ(in_bins, j.num("treemesh.tets"));
  // TetGen's mesh read back is conforming to our validator too.
  const auto tg = treemesh::io::read_mesh<3>(path("tetgen.vtu"));
  EXPECT_EQ(double(tg.cells.size()), j.num("tetgen -pq1.414.tets"));
  EXPECT_EQ(run("compare " + in + " --tetgen 'pq;rm'").code, 2);
}

// --- mesh: 3D point sets (the enlarged box, or --domain SURFACE; --points-as-vertices).

namespace {
std::string points_xyz(int n) {
  std::ostringstream s;
  s.precision(17);
  std::uint64_t x = 12345;
  auto next = [&] { return (x = x * 6364136223846793005ull + 1442695040888963407ull) >> 11; };
  for (int i = 0; i < n; ++i) {
    double c[3];
    for (double& v : c) v = double(next() % 1000000) / 1e6;
    s << c[0] << " " << c[1] << " " << c[2] << "\n";
  }
  return s.str();
}
}  // namespace

TEST_F(CliMesh, point_set_3d_box_domain_and_points_as_vertices) {
  const auto in = write("pts.xyz", points_xyz(40));
  auto r = run("mesh " + in + " -o " + path("box.vtu") + " --stats " + path("box.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("domain: the enlarged bounding box"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("[9.3171, 161.6432] deg: held"), std::string::npos) << r.out;
  FlatJson j = json("box.json");
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.num("point_set.points"), 40);
  EXPECT_GT(j.num("point_set.point_splits"), 0);
  EXPECT_EQ(j.num("fidelity.hausdorff"), 0);  // the box's sides lie on lattice planes
  auto m = treemesh::io::read_mesh<3>(path("box.vtu"));
  EXPECT_EQ(std::set<int>(m.boundary_marker.begin(), m.boundary_marker.end()).size(), 6u);

  r = run("mesh " + in + " --points-as-vertices -o " + path("v.msh") + " --stats " + path("v.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("40 inserted"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("held by the template tets"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("cavity tets (TetGen, no bound)"), std::string::npos) << r.out;
  j = json("v.json");
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_TRUE(j.flag("is_conforming"));
  EXPECT_EQ(j.num("point_set.inserted"), 40);
  EXPECT_GT(j.num("point_set.cavity_mesh_tets"), 0);
  EXPECT_GE(j.num("point_set.template_min_dihedral"), 9.3171);
  EXPECT_GT(j.num("point_set.cavity_min_dihedral"), 0);
  m = treemesh::io::read_mesh<3>(path("v.msh"));
  std::set<std::array<double, 3>> verts(m.vertices.begin(), m.vertices.end());
  std::istringstream pts(points_xyz(40));
  std::array<double, 3> p;
  int found = 0;
  while (pts >> p[0] >> p[1] >> p[2]) found += verts.count(p) ? 1 : 0;
  EXPECT_EQ(found, 40);  // msh writes 17 significant digits: exact round trip
}

TEST_F(CliMesh, point_set_3d_inside_a_surface_and_bad_options) {
  const auto in = write("pts.xyz", points_xyz(30));
  const auto dom = write("octa.obj", kOctahedronObj);
  auto r = run("mesh " + in + " --domain " + dom + " --min-size 0.15 --points-as-vertices -o " +
               path("d.vtu") + " --stats " + path("d.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const FlatJson j = json("d.json");
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.str("point_set.domain"), dom);
  EXPECT_EQ(j.num("point_set.inserted") + j.num("point_set.outside"), 30);
  EXPECT_GT(j.num("point_set.outside"), 0);  // the cube's corners stick out of the octahedron
  // --points-as-vertices on a surface, --domain on a surface: usage errors; nothing written.
  r = run("mesh " + dom + " --points-as-vertices -o " + path("x.vtu"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--points-as-vertices"), std::string::npos) << r.err;
  r = run("mesh " + dom + " --domain " + dom + " -o " + path("x.vtu"));
  EXPECT_EQ(r.code, 2) << r.err;
  // An open domain surface: refused naming it.
  std::string open = kOctahedronObj;
  const auto bad = write("open.obj", open.substr(0, open.rfind("f 1 4 6")));
  r = run("mesh " + in + " --domain " + bad + " -o " + path("x.vtu"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("open.obj"), std::string::npos) << r.err;
  // A NaN coordinate: refused naming the line.
  const auto nan = write("nan.xyz", "0 0 0\n1 nan 1\n");
  r = run("mesh " + nan + " -o " + path("x.vtu"));
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("nan.xyz:2"), std::string::npos) << r.err;
  r = run("mesh " + in + " --smooth --points-as-vertices --stats " + path("s.json") + " -o " + path("s.vtu"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("smooth"), std::string::npos) << r.out;
  const FlatJson sj = json("s.json");
  EXPECT_GE(sj.num("smoothing.min_dihedral_after"), sj.num("smoothing.min_dihedral_before"));
  EXPECT_TRUE(sj.flag("within_proven_range"));
  r = run("mesh " + write("sq.poly", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n3 0\n1 1 2\n2 2 3\n3 3 1\n0\n") +
          " --smooth -o " + path("x.vtu"));
  EXPECT_EQ(r.code, 2) << r.err;  // --smooth is 3D only
  r = run("mesh " + in + " --cavity-tetgen 'pq;x' --points-as-vertices -o " + path("x.vtu"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(path("x.vtu")));
}

TEST_F(CliMesh, resource_limits_refuse_with_the_estimate_and_write_nothing) {
  const std::string in = std::string(treemesh::testing::source_dir()) + "/meshes/torus.off";
  const std::string out = path("t.vtu");
  auto r = run("mesh " + in + " -o " + out + " --min-size 0.05 --stats " + path("t.json"));
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const FlatJson j(slurp(path("t.json")));
  ASSERT_TRUE(j.ok()) << j.error();
  const double tets = j.num("tetrahedra"), est = j.num("estimate.tetrahedra");
  EXPECT_NEAR(est, tets, 0.25 * tets);
  EXPECT_GT(j.num("estimate.peak_bytes"), 0);
  fs::remove_all(dir());
  fs::create_directories(dir());
  // Half the tet count: refused with exit 3, naming the limit and the estimate.
  const auto half = std::to_string(static_cast<long long>(tets / 2));
  r = run("mesh " + in + " -o " + out + " --min-size 0.05 --max-tets " + half);
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("max_tets (--max-tets) = " + half), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("would have about"), std::string::npos) << r.err;
  // Twice the count: meshes.
  r = run("mesh " + in + " -o " + out + " --min-size 0.05 --quiet --max-tets " +
          std::to_string(static_cast<long long>(2 * tets)));
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  fs::remove_all(dir());
  fs::create_directories(dir());
  // A memory limit below the estimate, and one far below what a tiny cell size would need.
  r = run("mesh " + in + " -o " + out + " --min-size 0.05 --max-memory 1M");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("max_memory (--max-memory)"), std::string::npos) << r.err;
  r = run("mesh " + in + " -o " + out + " --min-size 1e-5 --max-memory 256M");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("octree refinement passed"), std::string::npos) << r.err;
  EXPECT_EQ(files_in_dir(), 0u);  // nothing written by the refused runs
  // Malformed limits are usage errors.
  for (const char* bad : {"--max-memory 12X", "--max-memory 0", "--max-memory -5G",
                          "--max-memory nan", "--max-tets -1"}) {
    r = run("mesh " + in + " -o " + out + " " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
  }
  r = run("mesh " + in + " -o " + out + " --quiet --max-memory none --max-tets 0");
  EXPECT_EQ(r.code, 0) << r.err;
}
