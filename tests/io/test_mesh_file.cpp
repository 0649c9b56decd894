// Mesh files (io/mesh_file.h): a small 2D mesh (two regions, boundary markers, an interior
// constraint) and a small 3D one (a Kuhn-split box) written in every format, read back by
// read_mesh (exactly equal) and by an independent reader, meshio (run through python3; those
// tests skip when meshio is missing), files that meshio and hand-written text produce read by
// read_mesh, and every error path, with its message and the promise that nothing is left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/temp_dir_test.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/mesh_file.h"

namespace treemesh::io {
namespace {

namespace fs = std::filesystem;
using mesh::SimplexMesh;

// ---- sample meshes ------------------------------------------------------------------------------

/// Two squares [0, 0.1] x [0, 0.7] (region 0) and [0.1, 0.3] x [0, 0.7] (region 1), two
/// triangles each, listed with the regions interleaved; the boundary with markers 1 (bottom),
/// 2 (right), 3 (top), 4 (left), interleaved, and the interface (1, 4) as marker 5.
///
///   3 ---- 4 ---- 5
///   | r0  /| r1  /|
///   |   /  |   /  |
///   0 ---- 1 ---- 2
SimplexMesh<2> sample2() {
  SimplexMesh<2> m;
  m.vertices = {{0, 0}, {0.1, 0}, {0.3, 0}, {0, 0.7}, {0.1, 0.7}, {0.3, 0.7}};
  m.cells = {{0, 1, 4}, {1, 2, 5}, {0, 4, 3}, {1, 5, 4}};
  m.cell_region = {0, 1, 0, 1};
  m.boundary = {{0, 1}, {2, 5}, {1, 2}, {5, 4}, {3, 0}, {4, 3}, {1, 4}};
  m.boundary_marker = {1, 2, 1, 3, 4, 3, 5};
  return m;
}

double det3(const SimplexMesh<3>& m, const std::array<std::uint32_t, 4>& c) {
  const auto& a = m.vertices[c[0]];
  std::array<Vec<3>, 3> e;
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) e[i][k] = m.vertices[c[i + 1]][k] - a[k];
  return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
         e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
         e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
}

/// The box [0, 0.1] x [0, 0.3] x [0, 0.7] split into the 6 Kuhn tetrahedra (regions 0, 1
/// alternating), the 12 boundary faces oriented outward with marker 1 + the side (x-, x+, y-,
/// y+, z-, z+ -> 1..6).
SimplexMesh<3> sample3() {
  SimplexMesh<3> m;
  const double size[3] = {0.1, 0.3, 0.7};
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) m.vertices.push_back({i * size[0], j * size[1], k * size[2]});
  static constexpr int kPerm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                      {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : kPerm) {
    std::array<int, 3> c{0, 0, 0};
    std::array<std::uint32_t, 4> t{0, 0, 0, 0};
    for (int s = 0; s < 3; ++s) {
      ++c[p[s]];
      t[s + 1] = static_cast<std::uint32_t>(c[0] + 2 * c[1] + 4 * c[2]);
    }
    if (det3(m, t) < 0) std::swap(t[0], t[1]);
    m.cell_region.push_back(static_cast<int>(m.cells.size() % 2));
    m.cells.push_back(t);
  }
  // Boundary: faces whose three vertices share a coordinate at 0 or at the box's size.
  for (const auto& t : m.cells)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<std::uint32_t, 3> f;
      int n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != skip) f[n++] = t[i];
      for (int a = 0; a < 3; ++a)
        for (int side = 0; side < 2; ++side) {
          const double x = side * size[a];
          if (m.vertices[f[0]][a] != x || m.vertices[f[1]][a] != x || m.vertices[f[2]][a] != x)
            continue;
          if (det3(m, {f[0], f[1], f[2], t[skip]}) > 0) std::swap(f[1], f[2]);  // outward
          m.boundary.push_back(f);
          m.boundary_marker.push_back(1 + 2 * a + side);
        }
    }
  return m;
}

template <int Dim>
SimplexMesh<Dim> sample() {
  if constexpr (Dim == 2)
    return sample2();
  else
    return sample3();
}

template <int Dim>
void expect_same_mesh(const SimplexMesh<Dim>& a, const SimplexMesh<Dim>& b,
                      const std::string& what) {
  EXPECT_EQ(a.vertices, b.vertices) << what;
  EXPECT_EQ(a.cells, b.cells) << what;
  EXPECT_EQ(a.cell_region, b.cell_region) << what;
  EXPECT_EQ(a.boundary, b.boundary) << what;
  EXPECT_EQ(a.boundary_marker, b.boundary_marker) << what;
}

// ---- meshio -------------------------------------------------------------------------------------

bool have_meshio() {
  static const bool ok = std::system("python3 -c 'import meshio' > /dev/null 2>&1") == 0;
  return ok;
}

/// What meshio read: points (x, y, z; z = 0 when it gave 2 columns), cell blocks, cell data per
/// block, field data.
struct MeshioMesh {
  std::vector<std::array<double, 3>> points;
  std::vector<std::string> block_type;
  std::vector<std::vector<std::vector<long>>> block_cells;
  std::map<std::string, std::vector<std::vector<double>>> data;  // name -> block -> values
  std::map<std::string, std::vector<int>> field;
  std::map<std::string, std::vector<double>> point_data;  // name -> values
};

constexpr const char* kMeshioScript = R"(import sys
import meshio
m = meshio.read(sys.argv[1])
print("points", len(m.points))
for p in m.points:
    print("pt", *([repr(float(x)) for x in p] + ["0.0"] * (3 - len(p))))
for i, b in enumerate(m.cells):
    print("block", i, b.type, len(b.data))
    for c in b.data:
        print("cell", i, *[int(v) for v in c])
for name, blocks in m.cell_data.items():
    for i, d in enumerate(blocks):
        print("data", name, i, *[repr(float(x)) for x in d.ravel()])
for name, v in m.field_data.items():
    print("field", name, *[int(x) for x in v])
for name, d in m.point_data.items():
    print("pdata", name, *[repr(float(x)) for x in d.ravel()])
if len(sys.argv) > 2:
    meshio.write(sys.argv[2], m, **eval(sys.argv[3]))
)";

/// Runs python3 with `script` on `args`; returns stdout, or fails with stderr.
std::string run_python(const fs::path& dir, const std::string& script, const std::string& args) {
  const fs::path py = dir / "script.py", out = dir / "script.out", err = dir / "script.err";
  std::ofstream(py) << script;
  const std::string cmd =
      "python3 " + py.string() + " " + args + " > " + out.string() + " 2> " + err.string();
  const int rc = std::system(cmd.c_str());
  std::ifstream o(out), e(err);
  std::stringstream so, se;
  so << o.rdbuf();
  se << e.rdbuf();
  EXPECT_EQ(rc, 0) << cmd << "\n" << se.str();
  return so.str();
}

/// Reads `path` with meshio; with `write_to`, meshio also writes what it read there with the
/// keyword arguments `kwargs` (a Python dict literal).
MeshioMesh meshio_read(const fs::path& dir, const std::string& path,
                       const std::string& write_to = "", const std::string& kwargs = "{}") {
  std::string args = "'" + path + "'";
  if (!write_to.empty()) args += " '" + write_to + "' \"" + kwargs + "\"";
  std::istringstream in(run_python(dir, kMeshioScript, args));
  MeshioMesh m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "pt") {
      std::array<double, 3> p{};
      for (auto& x : p) s >> x;
      m.points.push_back(p);
    } else if (key == "block") {
      std::size_t i, n;
      std::string type;
      s >> i >> type >> n;
      m.block_type.push_back(type);
      m.block_cells.emplace_back();
    } else if (key == "cell") {
      std::size_t i;
      s >> i;
      std::vector<long> c;
      for (long v; s >> v;) c.push_back(v);
      m.block_cells.at(i).push_back(c);
    } else if (key == "data") {
      std::string name;
      std::size_t i;
      s >> name >> i;
      auto& blocks = m.data[name];
      blocks.resize(std::max(blocks.size(), i + 1));
      for (double v; s >> v;) blocks[i].push_back(v);
    } else if (key == "field") {
      std::string name;
      s >> name;
      for (int v; s >> v;) m.field[name].push_back(v);
    } else if (key == "pdata") {
      std::string name;
      s >> name;
      for (double v; s >> v;) m.point_data[name].push_back(v);
    }
  }
  return m;
}

/// (type, vertices, tag values...) of every cell meshio read, as a multiset; the tags are the
/// cell data arrays named in `names`, in that order.
std::multiset<std::string> meshio_cells(const MeshioMesh& m,
                                        const std::vector<std::string>& names) {
  std::multiset<std::string> out;
  for (std::size_t b = 0; b < m.block_type.size(); ++b)
    for (std::size_t c = 0; c < m.block_cells[b].size(); ++c) {
      std::ostringstream s;
      s << m.block_type[b];
      for (long v : m.block_cells[b][c]) s << ' ' << v;
      for (const auto& n : names) {
        const auto it = m.data.find(n);
        s << " | " << (it == m.data.end() ? std::nan("") : it->second.at(b).at(c));
      }
      out.insert(s.str());
    }
  return out;
}

/// The same for our mesh: cells with `cell_tags(region)` and facets with `facet_tags(marker)`.
template <int Dim, class CT, class FT>
std::multiset<std::string> our_cells(const SimplexMesh<Dim>& m, CT cell_tags, FT facet_tags,
                                     bool facets = true) {
  std::multiset<std::string> out;
  auto add = [&](const char* type, const auto& vs, const std::vector<double>& tags) {
    std::ostringstream s;
    s << type;
    for (auto v : vs) s << ' ' << v;
    for (double t : tags) s << " | " << t;
    out.insert(s.str());
  };
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    add(Dim == 2 ? "triangle" : "tetra", m.cells[c], cell_tags(m.cell_region[c]));
  if (facets)
    for (std::size_t b = 0; b < m.boundary.size(); ++b)
      add(Dim == 2 ? "line" : "triangle", m.boundary[b], facet_tags(m.boundary_marker[b]));
  return out;
}

template <int Dim>
void expect_points(const MeshioMesh& r, const SimplexMesh<Dim>& m) {
  ASSERT_EQ(r.points.size(), m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(r.points[v][a], a < Dim ? m.vertices[v][a] : 0.0) << v;
}

// ---- fixture ------------------------------------------------------------------------------------

class MeshFiles : public treemesh::testing::TempDirTest {
 protected:
  /// The names of the files in the directory (the meshio helper's excepted), sorted.
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir())) {
      const std::string n = e.path().filename().string();
      if (n.rfind("script.", 0) != 0) out.push_back(n);
    }
    std::sort(out.begin(), out.end());
    return out;
  }
};

template <class T>
class MeshIoBothDims : public MeshFiles {};
template <int D>
struct MeshIoDim {
  static constexpr int value = D;
};
using MeshIoDims = ::testing::Types<MeshIoDim<2>, MeshIoDim<3>>;
TYPED_TEST_SUITE(MeshIoBothDims, MeshIoDims);

class MeshIo : public MeshFiles {};

template <class E, class F>
std::string expect_throw_with(F&& f, std::initializer_list<const char*> words) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const char* w : words)
      EXPECT_NE(msg.find(w), std::string::npos) << "'" << w << "' not in: " << msg;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
  return {};
}

// ---- round trips --------------------------------------------------------------------------------

TYPED_TEST(MeshIoBothDims, the_samples_conform) {
  constexpr int D = TypeParam::value;
  const auto v = mesh::is_conforming(sample<D>());
  EXPECT_TRUE(v.ok) << v.message;
}

TYPED_TEST(MeshIoBothDims, every_format_reads_back_exactly) {
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  for (const char* ext : {".vtu", ".msh", ".node", ".mesh"}) {
    const std::string p = this->path(std::string("out") + ext);
    write_mesh(m, p);
    expect_same_mesh(read_mesh<D>(p), m, ext);
    EXPECT_EQ(mesh_file_dimension(p), D) << ext;
  }
  expect_same_mesh(read_mesh<D>(this->path("out.ele")), m, ".ele");
  std::vector<std::string> expected{"out_boundary.vtu", D == 2 ? "out.edge" : "out.face",
                                    "out.ele",          "out.mesh",
                                    "out.msh",          "out.node",
                                    "out.pvd",          "out.vtu"};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(this->files(), expected);
}

TYPED_TEST(MeshIoBothDims, names_of_regions_and_markers_travel_to_every_format) {
  constexpr int D = TypeParam::value;
  auto m = sample<D>();
  m.region_names = {{0, "solid"}, {1, "fluid \"hot\""}};
  m.marker_names = {{1, "bottom"}, {3, "top lid"}};
  // .vtu: the names ('"' -> '_'), back from FieldData.
  write_mesh(m, this->path("n.vtu"));
  const auto v = read_mesh<D>(this->path("n.vtu"));
  EXPECT_EQ(v.region_names, (std::map<int, std::string>{{0, "solid"}, {1, "fluid _hot_"}}));
  EXPECT_EQ(v.marker_names, m.marker_names);
  // .msh: every tag is a physical group; the named ones keep their names ('"' -> '_'), the
  // others get region_r / marker_k.
  write_mesh(m, this->path("n.msh"));
  const auto g = read_mesh<D>(this->path("n.msh"));
  EXPECT_EQ(g.region_names, (std::map<int, std::string>{{0, "solid"}, {1, "fluid _hot_"}}));
  std::map<int, std::string> markers;
  for (int k : m.boundary_marker) markers[k] = mesh::marker_name(m, k);
  markers[1] = "bottom";
  markers[3] = "top lid";
  EXPECT_EQ(g.marker_names, markers);
  // .node and .mesh: the comment name table (for people; not read back).
  write_mesh(m, this->path("n.node"));
  write_mesh(m, this->path("n.mesh"));
  const auto text = [&](const std::string& name) {
    std::ifstream f(this->path(name));
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  const std::string facets = text(D == 2 ? "n.edge" : "n.face"), ele = text("n.ele");
  const std::string medit = text("n.mesh");
  EXPECT_NE(facets.find("# marker 1 \"bottom\"\n# marker 3 \"top lid\"\n"), std::string::npos);
  EXPECT_NE(ele.find("# region 0 \"solid\"\n# region 1 \"fluid _hot_\"\n"), std::string::npos);
  EXPECT_NE(medit.find("# region 1 \"fluid _hot_\"\n# marker 1 \"bottom\""), std::string::npos);
  expect_same_mesh(read_mesh<D>(this->path("n.node")), m, "named .node");
  expect_same_mesh(read_mesh<D>(this->path("n.mesh")), m, "named .mesh");
  if (!have_meshio()) return;
  // meshio: the .msh names as field data; the .vtu with its string FieldData still reads.
  const MeshioMesh r = meshio_read(this->dir(), this->path("n.msh"));
  EXPECT_EQ(r.field.at("bottom"), (std::vector<int>{2, D - 1}));
  const MeshioMesh rv = meshio_read(this->dir(), this->path("n.vtu"));
  expect_points(rv, m);
  EXPECT_EQ(rv.field.at("bottom"), (std::vector<int>{1, D - 1}));  // the same names in .vtu
  EXPECT_EQ(rv.field.at("solid"), (std::vector<int>{0, D}));
}

TYPED_TEST(MeshIoBothDims, each_format_writes_its_files_and_no_temporaries) {
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  const std::string facet = D == 2 ? "a.edge" : "a.face";
  write_mesh(m, this->path("a.node"));
  write_mesh(m, this->path("b.vtu"));
  std::vector<std::string> expected{"a.ele", "a.node", "b.pvd", "b.vtu", "b_boundary.vtu", facet};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(this->files(), expected);
  for (const auto& f : this->files()) fs::remove(this->path(f));
  write_mesh(m, this->path("a.ELE"), {.boundary_file = false});
  write_mesh(m, this->path("b.vtu"), {.boundary_file = false, .quality_data = false});
  EXPECT_EQ(this->files(), (std::vector<std::string>{"a.ele", "a.node", "b.vtu"}));
  // Without the boundary file, a .vtu reads back without boundary.
  const auto r = read_mesh<D>(this->path("b.vtu"));
  EXPECT_EQ(r.cells, m.cells);
  EXPECT_TRUE(r.boundary.empty());
}

TYPED_TEST(MeshIoBothDims, empty_meshes_round_trip) {
  constexpr int D = TypeParam::value;
  const SimplexMesh<D> m;
  for (const char* ext : {".vtu", ".msh", ".node", ".mesh"}) {
    const std::string p = this->path(std::string("empty") + ext);
    write_mesh(m, p);
    expect_same_mesh(read_mesh<D>(p), m, ext);
  }
}

// ---- meshio -------------------------------------------------------------------------------------

TYPED_TEST(MeshIoBothDims, meshio_reads_the_vtu_and_its_cell_data) {
  if (!have_meshio()) GTEST_SKIP() << "python3 with meshio is not available";
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  const std::string p = this->path("m.vtu");
  write_mesh(m, p);
  const MeshioMesh r = meshio_read(this->dir(), p);
  expect_points(r, m);
  ASSERT_EQ(r.block_type, (std::vector<std::string>{D == 2 ? "triangle" : "tetra"}));
  ASSERT_EQ(r.block_cells[0].size(), m.cells.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    EXPECT_EQ(r.block_cells[0][c], std::vector<long>(m.cells[c].begin(), m.cells[c].end()));
  ASSERT_EQ(r.data.count("region"), 1u);
  ASSERT_EQ(r.data.count("min_angle"), 1u);
  ASSERT_EQ(r.data.count("max_angle"), 1u);
  ASSERT_EQ(r.data.count("quality"), 1u);
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const auto q = mesh::cell_quality(m, c);
    EXPECT_EQ(r.data.at("region")[0].at(c), m.cell_region[c]);
    EXPECT_EQ(r.data.at("min_angle")[0].at(c), q.min_angle);
    EXPECT_EQ(r.data.at("max_angle")[0].at(c), q.max_angle);
    EXPECT_EQ(r.data.at("quality")[0].at(c), q.radius_ratio);
  }
  const MeshioMesh b = meshio_read(this->dir(), this->path("m_boundary.vtu"));
  expect_points(b, m);
  ASSERT_EQ(b.block_type, (std::vector<std::string>{D == 2 ? "line" : "triangle"}));
  ASSERT_EQ(b.block_cells[0].size(), m.boundary.size());
  for (std::size_t f = 0; f < m.boundary.size(); ++f) {
    EXPECT_EQ(b.block_cells[0][f], std::vector<long>(m.boundary[f].begin(), m.boundary[f].end()));
    EXPECT_EQ(b.data.at("marker")[0].at(f), m.boundary_marker[f]);
  }
}

// The caller's integer arrays (MeshWriteOptions::vtu_arrays), raw and compressed: meshio reads
// them with their values and types' range (an Int64 beyond 2^31), read_mesh still reads the mesh.
TYPED_TEST(MeshIoBothDims, the_vtu_carries_the_callers_cell_and_point_arrays) {
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  std::vector<std::int32_t> rank(m.cells.size());
  std::vector<std::int64_t> gid(m.vertices.size());
  for (std::size_t c = 0; c < rank.size(); ++c) rank[c] = 7 - static_cast<int>(c);
  for (std::size_t v = 0; v < gid.size(); ++v) gid[v] = (std::int64_t{1} << 33) + 3 * v;
  for (const bool compress : {false, true}) {
    MeshWriteOptions o;
    o.compress = compress;
    o.vtu_arrays = {{"rank", false, &rank, nullptr}, {"gid", true, nullptr, &gid}};
    const std::string p = this->path(compress ? "z.vtu" : "r.vtu");
    write_mesh(m, p, o);
    const auto back = read_mesh<D>(p);
    EXPECT_EQ(back.cells, m.cells);
    EXPECT_EQ(back.cell_region, m.cell_region);
    EXPECT_EQ(back.boundary_marker, m.boundary_marker);
    if (!have_meshio()) continue;
    const MeshioMesh r = meshio_read(this->dir(), p);
    ASSERT_EQ(r.data.count("rank"), 1u) << compress;
    ASSERT_EQ(r.point_data.count("gid"), 1u) << compress;
    EXPECT_EQ(r.data.at("rank")[0], std::vector<double>(rank.begin(), rank.end()));
    EXPECT_EQ(r.point_data.at("gid"), std::vector<double>(gid.begin(), gid.end()));
    EXPECT_EQ(r.data.count("region"), 1u);
  }
}

TEST_F(MeshIo, bad_vtu_arrays_are_refused_and_write_nothing) {
  const auto m = sample<3>();
  std::vector<std::int32_t> short_one(m.cells.size() - 1), ok(m.cells.size());
  MeshWriteOptions o;
  o.vtu_arrays = {{"rank", false, &short_one, nullptr}};
  expect_throw_with<InputError>([&] { write_mesh(m, path("a.vtu"), o); },
                                {"rank", "values for", "cells"});
  o.vtu_arrays = {{"region", false, &ok, nullptr}};
  expect_throw_with<ParameterError>([&] { write_mesh(m, path("a.vtu"), o); }, {"region"});
  o.vtu_arrays = {{"rank", false, &ok, nullptr}, {"rank", false, &ok, nullptr}};
  expect_throw_with<ParameterError>([&] { write_mesh(m, path("a.vtu"), o); }, {"repeated"});
  o.vtu_arrays = {{"rank", false, nullptr, nullptr}};
  expect_throw_with<ParameterError>([&] { write_mesh(m, path("a.vtu"), o); }, {"exactly one"});
  EXPECT_TRUE(files().empty());
}

TYPED_TEST(MeshIoBothDims, meshio_reads_the_msh_tags_as_physical_and_geometrical) {
  if (!have_meshio()) GTEST_SKIP() << "python3 with meshio is not available";
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  const std::string p = this->path("m.msh");
  write_mesh(m, p);
  const MeshioMesh r = meshio_read(this->dir(), p);
  expect_points(r, m);
  auto plus1 = [](int t) { return std::vector<double>{t + 1.0, t + 1.0}; };
  EXPECT_EQ(meshio_cells(r, {"gmsh:physical", "gmsh:geometrical"}), our_cells(m, plus1, plus1));
  // Physical names: region_r -> [r + 1, Dim], marker_k -> [k + 1, Dim - 1].
  std::map<std::string, std::vector<int>> names;
  for (int reg : m.cell_region) names["region_" + std::to_string(reg)] = {reg + 1, D};
  for (int k : m.boundary_marker) names["marker_" + std::to_string(k)] = {k + 1, D - 1};
  EXPECT_EQ(r.field, names);
}

TYPED_TEST(MeshIoBothDims, meshio_reads_the_medit_refs) {
  if (!have_meshio()) GTEST_SKIP() << "python3 with meshio is not available";
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  const std::string p = this->path("m.mesh");
  write_mesh(m, p);
  const MeshioMesh r = meshio_read(this->dir(), p);
  expect_points(r, m);
  auto same = [](int t) { return std::vector<double>{double(t)}; };
  EXPECT_EQ(meshio_cells(r, {"medit:ref"}), our_cells(m, same, same));
}

TYPED_TEST(MeshIoBothDims, meshio_reads_the_tetgen_files_in_3d) {
  constexpr int D = TypeParam::value;
  if (D == 2) GTEST_SKIP() << "meshio reads .node/.ele only in 3D (TetGen): 'Need 3D points'";
  if (!have_meshio()) GTEST_SKIP() << "python3 with meshio is not available";
  const auto m = sample<D>();
  write_mesh(m, this->path("m.node"));
  for (const char* name : {"m.node", "m.ele"}) {
    const MeshioMesh r = meshio_read(this->dir(), this->path(name));
    expect_points(r, m);
    auto same = [](int t) { return std::vector<double>{double(t)}; };
    EXPECT_EQ(meshio_cells(r, {"tetgen:ref"}), our_cells(m, same, same, false)) << name;
  }
}

TYPED_TEST(MeshIoBothDims, read_mesh_reads_what_meshio_writes) {
  if (!have_meshio()) GTEST_SKIP() << "python3 with meshio is not available";
  constexpr int D = TypeParam::value;
  const auto m = sample<D>();
  // meshio re-writes our .msh (keeping the physical and geometrical tags) in MSH 4.1 and 2.2,
  // our .vtu (its own encoding) and our .mesh.
  write_mesh(m, this->path("ours.msh"));
  write_mesh(m, this->path("ours.vtu"), {.boundary_file = false});
  write_mesh(m, this->path("ours.mesh"));
  struct Case {
    const char* from;
    const char* to;
    const char* kwargs;
    bool facets;
  };
  for (const Case& c :
       {Case{"ours.msh", "theirs41.msh", "{'file_format': 'gmsh', 'binary': False}", true},
        Case{"ours.msh", "theirs22.msh", "{'file_format': 'gmsh22', 'binary': False}", true},
        Case{"ours.vtu", "theirs.vtu", "{}", false},
        Case{"ours.mesh", "theirs.mesh", "{}", true}}) {
    meshio_read(this->dir(), this->path(c.from), this->path(c.to), c.kwargs);
    const auto r = read_mesh<D>(this->path(c.to));
    EXPECT_EQ(mesh_file_dimension(this->path(c.to)), D) << c.to;
    EXPECT_EQ(r.vertices, m.vertices) << c.to;
    auto same = [](int t) { return std::vector<double>{double(t)}; };
    EXPECT_EQ(our_cells(r, same, same, c.facets), our_cells(m, same, same, c.facets)) << c.to;
  }
}

// ---- foreign text files -------------------------------------------------------------------------

TEST_F(MeshIo, reads_msh_2_2_with_physical_tags_in_element_number_order) {
  const std::string p =
      write("a.msh",
            "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
            "$PhysicalNames\n2\n1 3 \"wall\"\n2 7 \"fluid domain\"\n$EndPhysicalNames\n"
            "$Nodes\n4\n10 0 0 0\n20 1 0 0\n30 1 1 0\n40 0 1 0\n$EndNodes\n"
            "$Elements\n5\n"
            "7 2 2 8 1 10 30 40\n"  // triangle, physical 8 -> region 7
            "5 2 2 7 1 10 20 30\n"  // triangle, physical 7 -> region 6
            "3 15 2 0 1 10\n"       // a point: skipped
            "9 1 2 3 4 10 20\n"     // line, physical 3 -> marker 2
            "8 1 1 0 20 30\n"       // line, no physical, elementary 0 -> 0
            "$EndElements\n");
  const auto m = read_mesh<2>(p);
  EXPECT_EQ(m.vertices, (std::vector<Vec<2>>{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_EQ(m.cells, (std::vector<SimplexMesh<2>::Cell>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.cell_region, (std::vector<int>{6, 7}));
  EXPECT_EQ(m.boundary, (std::vector<SimplexMesh<2>::Facet>{{1, 2}, {0, 1}}));
  EXPECT_EQ(m.boundary_marker, (std::vector<int>{0, 2}));
  EXPECT_EQ(mesh_file_dimension(p), 2);
}

TEST_F(MeshIo, reads_triangle_files_numbered_from_0_with_attributes_and_comments) {
  write(
      "t.node",
      "# a Triangle .node\n4 2 1 1\n0 0 0 3.5 1\n1 1 0 0 1\n  2 1 1 0 0 # a comment\n3 0 1 0 1\n");
  write("t.ele", "2 3 2\n0 0 1 2 4.0 9\n1 0 2 3 -2 9\n");
  write("t.edge", "3 1\n0 0 1 5\n1 1 2 0\n2 3 0 6\n");
  const auto m = read_mesh<2>(path("t.node"));
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.cells, (std::vector<SimplexMesh<2>::Cell>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(m.cell_region, (std::vector<int>{4, -2}));
  EXPECT_EQ(m.boundary, (std::vector<SimplexMesh<2>::Facet>{{0, 1}, {1, 2}, {3, 0}}));
  EXPECT_EQ(m.boundary_marker, (std::vector<int>{5, 0, 6}));
  // Without the .edge file there is no boundary.
  fs::remove(path("t.edge"));
  EXPECT_TRUE(read_mesh<2>(path("t.ele")).boundary.empty());
  EXPECT_EQ(mesh_file_dimension(path("t.ele")), 2);
}

TEST_F(MeshIo, reads_medit_files_with_unknown_sections) {
  const std::string p = write("a.mesh",
                              "MeshVersionFormatted 1\n# comment\nDimension\n3\n"
                              "Vertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n"
                              "Corners\n2\n1 2\n"
                              "Tetrahedra\n1\n1 2 3 4 8\n"
                              "RequiredVertices\n1\n3\n"
                              "Triangles\n1\n1 3 2 4\n"
                              "End\n");
  const auto m = read_mesh<3>(p);
  EXPECT_EQ(m.cells, (std::vector<SimplexMesh<3>::Cell>{{0, 1, 2, 3}}));
  EXPECT_EQ(m.cell_region, (std::vector<int>{8}));
  EXPECT_EQ(m.boundary, (std::vector<SimplexMesh<3>::Facet>{{0, 2, 1}}));
  EXPECT_EQ(m.boundary_marker, (std::vector<int>{4}));
  EXPECT_EQ(mesh_file_dimension(p), 3);
}

TEST_F(MeshIo, the_dimension_of_triangle_files_depends_on_z) {
  const std::string flat = write("flat.mesh",
                                 "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n"
                                 "0 0 0 0\n1 0 0 0\n0 1 0 0\nTriangles\n1\n1 2 3 0\nEnd\n");
  EXPECT_EQ(mesh_file_dimension(flat), 2);
  EXPECT_EQ(read_mesh<2>(flat).vertices, (std::vector<Vec<2>>{{0, 0}, {1, 0}, {0, 1}}));
  const std::string bent = write("bent.mesh",
                                 "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n"
                                 "0 0 0 0\n1 0 0 0\n0 1 0.5 0\nTriangles\n1\n1 2 3 0\nEnd\n");
  expect_throw_with<InputError>([&] { mesh_file_dimension(bent); },
                                {"bent.mesh", "triangle surface in 3D", "z varies from 0 to 0.5"});
  expect_throw_with<InputError>([&] { read_mesh<2>(bent); },
                                {"z coordinates vary from 0 to 0.5", "not a 2D mesh"});
  expect_throw_with<InputError>([&] { read_mesh<3>(bent); },
                                {"has no tetrahedra, only 1 triangles"});
}

// ---- errors -------------------------------------------------------------------------------------

TEST_F(MeshIo, an_unknown_extension_is_a_parameter_error) {
  const auto m = sample2();
  expect_throw_with<ParameterError>(
      [&] { write_mesh(m, path("x.obj")); },
      {"cannot write", "x.obj", "unknown mesh extension '.obj'", ".vtu, .msh, .node, .ele, .mesh"});
  expect_throw_with<ParameterError>([&] { read_mesh<2>(path("x")); },
                                    {"cannot read", "unknown mesh extension ''"});
  expect_throw_with<ParameterError>([&] { mesh_file_dimension(path("x.stl")); }, {"'.stl'"});
  EXPECT_TRUE(files().empty());
}

TEST_F(MeshIo, a_missing_directory_is_an_io_error_and_leaves_nothing) {
  const auto m = sample3();
  for (const char* ext : {".vtu", ".msh", ".node", ".mesh"}) {
    const std::string p = path(std::string("nowhere/out") + ext);
    expect_throw_with<IoError>([&] { write_mesh(m, p); },
                               {"cannot write", "nowhere", "does not exist"});
  }
  EXPECT_TRUE(files().empty());
}

TEST_F(MeshIo, a_failing_second_file_leaves_the_first_unwritten) {
  const auto m = sample2();
  fs::create_directory(path("x_boundary.vtu"));
  expect_throw_with<IoError>([&] { write_mesh(m, path("x.vtu")); },
                             {"cannot write", "x_boundary.vtu", "is a directory"});
  fs::create_directory(path("y.edge"));
  expect_throw_with<IoError>([&] { write_mesh(m, path("y.node")); }, {"y.edge", "is a directory"});
  EXPECT_EQ(files(), (std::vector<std::string>{"x_boundary.vtu", "y.edge"}));
  // Without the boundary file the same targets are fine.
  write_mesh(m, path("x.vtu"), {.boundary_file = false});
  write_mesh(m, path("y.node"), {.boundary_file = false});
  EXPECT_EQ(files(),
            (std::vector<std::string>{"x.vtu", "x_boundary.vtu", "y.edge", "y.ele", "y.node"}));
}

TEST_F(MeshIo, an_unwritable_file_is_an_io_error) {
  if (::geteuid() == 0) {
    // Root writes anywhere; a path through a regular file fails for everyone.
    write("file", "x");
    expect_throw_with<IoError>([&] { write_mesh(sample2(), path("file/out.msh")); },
                               {"cannot write"});
  } else {
    fs::create_directory(path("ro"));
    fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec);
    expect_throw_with<IoError>([&] { write_mesh(sample2(), path("ro/out.msh")); },
                               {"cannot write", "ro/out.msh"});
    fs::permissions(path("ro"), fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(path("ro")));
  }
}

TEST_F(MeshIo, unusable_meshes_are_input_errors_and_write_nothing) {
  auto m = sample2();
  m.cells[2][1] = 40;
  expect_throw_with<InputError>(
      [&] { write_mesh(m, path("a.vtu")); },
      {"cannot write", "a.vtu", "cell 2 refers to vertex 40", "6 vertices"});
  m = sample2();
  m.boundary[3][0] = 6;
  expect_throw_with<InputError>([&] { write_mesh(m, path("a.mesh")); },
                                {"boundary facet 3 refers to vertex 6"});
  m = sample2();
  m.cell_region.pop_back();
  expect_throw_with<InputError>([&] { write_mesh(m, path("a.node")); },
                                {"cell_region has 3 entries for 4 cells"});
  m = sample2();
  m.vertices[1][1] = std::nan("");
  expect_throw_with<InputError>([&] { write_mesh(m, path("a.msh")); }, {"vertex 1", "not finite"});
  m = sample2();
  m.cell_region[3] = -1;
  expect_throw_with<InputError>(
      [&] { write_mesh(m, path("a.msh")); },
      {"cell 3 has region -1", ".msh tags (region + 1) must be positive"});
  m = sample2();
  m.boundary_marker[0] = -5;
  expect_throw_with<InputError>([&] { write_mesh(m, path("a.msh")); },
                                {"boundary facet 0 has marker -5"});
  EXPECT_TRUE(files().empty());
  // Negative regions are fine where the format allows them.
  m = sample2();
  m.cell_region[3] = -1;
  write_mesh(m, path("neg.mesh"));
  EXPECT_EQ(read_mesh<2>(path("neg.mesh")).cell_region, m.cell_region);
}

TEST_F(MeshIo, reading_a_missing_file_is_an_io_error) {
  for (const char* name : {"none.vtu", "none.msh", "none.node", "none.mesh"})
    expect_throw_with<IoError>([&] { read_mesh<2>(path(name)); }, {"cannot open", name});
  write("only.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  expect_throw_with<IoError>([&] { read_mesh<2>(path("only.node")); }, {"cannot open", "only.ele"});
}

TEST_F(MeshIo, malformed_files_are_parse_errors_with_the_line) {
  auto expect_parse = [&](const std::string& name, const std::string& content, std::size_t line,
                          std::initializer_list<const char*> words) {
    const std::string p = write(name, content);
    try {
      read_mesh<2>(p);
      ADD_FAILURE() << "no exception for " << name;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.file(), p);
      EXPECT_EQ(e.line(), line) << e.what();
      for (const char* w : words)
        EXPECT_NE(std::string(e.what()).find(w), std::string::npos)
            << "'" << w << "' not in: " << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": expected ParseError, got: " << e.what();
    }
  };
  expect_parse("bin22.msh", "$MeshFormat\n2.2 1 8\n", 2,
               {"binary .msh files are not supported but in MSH 4.1"});
  expect_parse("bin41.msh", "$MeshFormat\n4.1 1 8\n", 2, {"expected the byte-order int"});
  expect_parse("big.msh", std::string("$MeshFormat\n4.1 1 8\n\0\0\0\1\n", 25), 2,
               {"big-endian byte order is not supported"});
  expect_parse("bin4.msh", "$MeshFormat\n4.1 1 4\n", 2, {"data size 4 is not supported"});
  expect_parse("v40.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n", 2,
               {"MSH version 4 is not supported", "4.1 and 2.2"});
  expect_parse("node.msh",
               "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n2\n1 0 0 0\n2 1 0 0\n$EndNodes\n"
               "$Elements\n1\n1 1 0 1 3\n$EndElements\n",
               11, {"element 1 refers to node 3", "not in $Nodes"});
  expect_parse("short.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n", 6,
               {"unexpected end of file"});
  expect_parse("num.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 zero 0\n", 6,
               {"expected a node coordinate (a number), got 'zero'"});
  write("bad.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  expect_parse("bad.ele", "# triangles\n1 3 0\n1 1 2 4\n", 3,
               {"element 1 refers to vertex 4", "numbered 1 to 3"});
  write("seq.ele", "0 3 0\n");
  expect_parse("seq.node", "3 2 0 0\n1 0 0\n3 1 0\n2 0 1\n", 3,
               {"vertex number 3 out of sequence"});
  write("quad.node", "3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n");
  expect_parse("quad.ele", "1 6 0\n1 1 2 3 1 2 3\n", 1,
               {"elements with 6 nodes are not supported"});
  expect_parse("x.mesh",
               "MeshVersionFormatted 2\nDimension 2\nVertices\n1\n0 0 0\nTriangles\n1\n1 1 2 0\n",
               8, {"triangle refers to vertex 2", "numbered 1 to 1"});
  expect_parse("nan.mesh", "MeshVersionFormatted 2\nDimension 2\nVertices\n1\nnan 0 0\n", 5,
               {"vertex coordinate is not finite"});
}

// Found by tests/fuzz/fuzz_mesh_msh: the ASCII .msh reader has no comment character, and a NUL
// byte ended every token before it was read, so skipping to $EndMeshFormat never advanced (the
// reader hung; before the fix this test does not end).
TEST_F(MeshIo, a_nul_byte_in_an_ascii_msh_is_a_parse_error_not_a_hang) {
  const std::string p = write("nul.msh", std::string("$MeshFormat\n4.1 0 8\n\0\n", 22));
  expect_throw_with<ParseError>([&] { (void)mesh_file_dimension(p); },
                                {"nul.msh:3:", "unexpected end of file, expected $EndMeshFormat"});
  const std::string q = write("nul22.msh", std::string("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"
                                                       "$Nodes\n1\n1 0 \0 0\n",
                                                       52));
  expect_throw_with<ParseError>([&] { (void)read_mesh<3>(q); },
                                {"nul22.msh:6:", "expected a node coordinate (a number)"});
}

/// Found by fuzz_mesh_msh: an announced node count of billions in a 100-byte file made the
/// reader reserve it (tens of GB: std::bad_alloc or the out-of-memory killer) before the file ran
/// out. Now a reader reserves at most what the rest of the file can hold.
TEST_F(MeshIo, a_huge_announced_count_is_a_parse_error_not_an_allocation) {
  const std::string nodes = "$Nodes\n4000000000\n1 0 0 0\n2 1 0 0\n$EndNodes\n";
  const std::string a = write("huge22.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + nodes);
  expect_throw_with<ParseError>([&] { (void)read_mesh<3>(a); }, {"huge22.msh:", "node"});
  const std::string b = write("huge41.msh",
                              "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                              "$Nodes\n1 4000000000 1 4000000000\n3 1 0 2\n1\n2\n0 0 0\n1 0 0\n"
                              "$EndNodes\n");
  expect_throw_with<ParseError>([&] { (void)read_mesh<3>(b); }, {"huge41.msh:"});
  // A block that announces more node tags than the file holds (fuzz_surface_msh, stop 13).
  const std::string block = write("hugeblock41.msh",
                                  "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n"
                                  "$Nodes\n1 2 1 2\n2 1 0 4000000000\n1\n2\n0 0 0\n"
                                  "1 0 0\n$EndNodes\n");
  expect_throw_with<ParseError>([&] { (void)read_mesh<3>(block); }, {"hugeblock41.msh:"});
  const std::string c = write("huge.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n"
                                           "4000000000\n0 0 0 1\n1 0 0 1\nEnd\n");
  expect_throw_with<ParseError>([&] { (void)read_mesh<3>(c); }, {"huge.mesh:"});
  write("huge.node", "4000000000 3 0 0\n1 0 0 0\n2 1 0 0\n");
  write("huge.ele", "0 4 0\n");
  expect_throw_with<ParseError>([&] { (void)read_mesh<3>(path("huge.node")); }, {"huge.node:"});
}

TEST_F(MeshIo, files_of_the_other_dimension_or_other_cells_are_input_errors) {
  write_mesh(sample3(), path("three.msh"));
  write_mesh(sample2(), path("two.vtu"));
  expect_throw_with<InputError>([&] { read_mesh<2>(path("three.msh")); },
                                {"three.msh is a 3D mesh (6 tetrahedra)"});
  expect_throw_with<InputError>([&] { read_mesh<3>(path("two.vtu")); },
                                {"two.vtu has no tetrahedra, only 4 triangles"});
  const std::string quads = write("quads.msh",
                                  "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n"
                                  "2 1 0 0\n3 1 1 0\n4 0 1 0\n$EndNodes\n$Elements\n1\n"
                                  "1 3 2 1 1 1 2 3 4\n$EndElements\n");
  EXPECT_EQ(mesh_file_dimension(quads), 2);
  expect_throw_with<InputError>([&] { read_mesh<2>(quads); },
                                {"1 Gmsh elements of type 3 of dimension 2", "only triangles"});
}

TEST_F(MeshIo, a_broken_vtu_is_an_input_error_and_vtk_prints_nothing) {
  const std::string p = write("broken.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"Unstru");
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  std::string msg;
  try {
    read_mesh<2>(p);
  } catch (const InputError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    msg = std::string("wrong type: ") + e.what();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_NE(msg.find("broken.vtu: not a readable VTK XML UnstructuredGrid file"), std::string::npos)
      << msg;
  EXPECT_EQ(err, "");
  EXPECT_EQ(out, "");
}

// Found by tests/fuzz/fuzz_mesh_vtu: VTK 9.1's reader crashed (SIGSEGV in vtkXMLDataReader::
// ReadPieceData) on a CellData array shorter than NumberOfCells in a piece without PointData, on
// two CellData arrays of one name, and on a short String array of PointData; an unknown array
// type made it print. The first file is the minimized reproducer.
TEST_F(MeshIo, a_vtu_with_short_or_repeated_arrays_is_an_input_error_not_a_crash) {
  auto vtu = [&](const char* name, const std::string& cells, const std::string& data) {
    return write(name,
                 "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n"
                 "<UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"" +
                     cells +
                     "\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
                     "format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n<Cells>\n"
                     "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3"
                     "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4"
                     "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10"
                     "</DataArray></Cells>\n" +
                     data + "\n</Piece></UnstructuredGrid></VTKFile>\n");
  };
  const std::string region =
      "<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">0</DataArray>";
  ::testing::internal::CaptureStderr();
  expect_throw_with<InputError>(
      [&] { read_mesh<3>(vtu("crash.vtu", "2", "<CellData>" + region + "</CellData>")); },
      {"crash.vtu: not a readable VTK XML UnstructuredGrid file",
       "Cannot read cell data array \"region\" from CellData", "may be too short"});
  expect_throw_with<InputError>(
      [&] { read_mesh<3>(vtu("twice.vtu", "1", "<CellData>" + region + region + "</CellData>")); },
      {"twice.vtu: piece 0 has two CellData arrays named \"region\""});
  expect_throw_with<InputError>(
      [&] {
        read_mesh<3>(vtu("type.vtu", "1",
                         "<CellData><DataArray type=\"Foo\" Name=\"x\" format=\"ascii\">0"
                         "</DataArray></CellData>"));
      },
      {"type.vtu: CellData array \"x\" has unknown type \"Foo\""});
  // A negative NumberOfCells crashed VTK (SIGSEGV in SetupOutputData); a huge one made it print
  // and allocate (fuzz_mesh_vtu, stop 13).
  const std::string cell_data = "<CellData>" + region + "</CellData>";
  expect_throw_with<InputError>([&] { read_mesh<3>(vtu("negative.vtu", "-1", cell_data)); },
                                {"negative.vtu: piece 0 has NumberOfCells=\"-1\"", "not a count"});
  expect_throw_with<InputError>(
      [&] { read_mesh<3>(vtu("huge.vtu", "9000000000000000000", cell_data)); },
      {"huge.vtu: piece 0 has NumberOfCells=\"9000000000000000000\"",
       "more than this file can hold"});
  // Points of two components: VTK's vtkPoints logged its complaint to stderr itself (its
  // logger, not the reader's error event); now refused before VTK sees them. A number of
  // components beyond an int made VTK look up a name per component for minutes (the
  // minimized reproducer of fuzz_mesh_vtu, stop 27, has 91 digits).
  std::string two = vtu("two.vtu", "1", cell_data);
  std::string text;
  {
    std::ifstream in(two);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find("NumberOfComponents=\"3\""), 22, "NumberOfComponents=\"2\"");
  write("two.vtu", text);
  expect_throw_with<InputError>(
      [&] { read_mesh<3>(two); },
      {"two.vtu: Points array has NumberOfComponents=\"2\": a point has 3"});
  {
    std::string many = text;
    const std::string digits(91, '1');
    many.replace(many.find("NumberOfComponents=\"2\""), 22,
                 "NumberOfComponents=\"" + digits + "\"");
    write("many.vtu", many);
    const std::string said = "many.vtu: Points array has NumberOfComponents=\"" + digits + "\"";
    expect_throw_with<InputError>([&] { (void)mesh_file_dimension(path("many.vtu")); },
                                  {said.c_str(), "a point has 3"});
    std::string cells = vtu("cells.vtu", "1",
                            "<CellData><DataArray type=\"Int32\" Name=\"region\" "
                            "NumberOfComponents=\"" +
                                digits + "\" format=\"ascii\">0</DataArray></CellData>");
    expect_throw_with<InputError>([&] { read_mesh<3>(cells); },
                                  {"cells.vtu: CellData array \"region\" has NumberOfComponents",
                                   "not a count in [1, 1024]"});
  }
  // A cell type VTK does not know (20): named, where it was taken for a 2D mesh before.
  const std::string two_components = "NumberOfComponents=\"2\"", type10 = "format=\"ascii\">10<";
  text.replace(text.find(two_components), two_components.size(), "NumberOfComponents=\"3\"");
  text.replace(text.find(type10), type10.size(), "format=\"ascii\">20<");
  write("type20.vtu", text);
  expect_throw_with<InputError>([&] { read_mesh<3>(path("type20.vtu")); },
                                {"type20.vtu: cell 0 has cell type 20, which is no VTK cell type"});
  expect_throw_with<InputError>([&] { (void)mesh_file_dimension(path("type20.vtu")); },
                                {"type20.vtu: cell 0 has cell type 20"});
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  // Point arrays are not read (nothing uses them), so a short String one does no harm.
  const auto m = read_mesh<3>(vtu("string.vtu", "1",
                                  "<PointData><DataArray type=\"String\" Name=\"s\" "
                                  "format=\"ascii\">0</DataArray></PointData><CellData>" +
                                      region + "</CellData>"));
  EXPECT_EQ(m.cells.size(), 1u);
}

TEST_F(MeshIo, a_boundary_vtu_of_another_mesh_is_an_input_error) {
  write_mesh(sample2(), path("a.vtu"));
  write_mesh(sample3(), path("b.vtu"));
  fs::rename(path("b_boundary.vtu"), path("a_boundary.vtu"));
  expect_throw_with<InputError>([&] { read_mesh<2>(path("a.vtu")); },
                                {"a_boundary.vtu has 8 points but its mesh file has 6"});
}

}  // namespace
}  // namespace treemesh::io
