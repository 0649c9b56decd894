// ParaView-friendly outputs (io/vtk_collection.h): secondary files with one dot in the name, and
// the .pvd collection that write_mesh and write_tree_vtu put beside a .vtu: its blocks name
// files that exist, relative to the collection, and it appears with the .vtu files or not at
// all.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/vtk_collection.h"
#include "treemesh/io/vtu_tree_writer.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::io {
namespace {

namespace fs = std::filesystem;

class VtkCollection : public treemesh::testing::TempDirTest {
 protected:
  std::string text(const std::string& name) const {
    std::stringstream ss;
    ss << std::ifstream(path(name)).rdbuf();
    return ss.str();
  }
  /// (name, file) of every DataSet of the collection `name`, in order, with its part number
  /// checked to be its position.
  std::vector<std::pair<std::string, std::string>> blocks(const std::string& name) const {
    const std::string x = text(name);
    EXPECT_NE(x.find("<VTKFile type=\"Collection\""), std::string::npos) << x;
    std::vector<std::pair<std::string, std::string>> out;
    const std::regex ds(
        R"re(<DataSet timestep="0" part="(\d+)" name="([^"]*)" file="([^"]*)"/>)re");
    for (auto it = std::sregex_iterator(x.begin(), x.end(), ds); it != std::sregex_iterator();
         ++it) {
      EXPECT_EQ(std::stoul((*it)[1]), out.size());
      out.emplace_back((*it)[2], (*it)[3]);
    }
    return out;
  }
  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir())) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  }
};

mesh::SimplexMesh<2> two_triangles() {
  mesh::SimplexMesh<2> m;
  m.vertices = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  m.cells = {{0, 1, 2}, {0, 2, 3}};
  m.cell_region = {0, 0};
  m.boundary = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  m.boundary_marker = {1, 2, 3, 4};
  m.marker_names = {{1, "bottom"}, {3, "top"}};
  return m;
}

TEST(VtkCollectionNames, secondary_files_have_one_dot_so_paraview_sees_only_vtu) {
  EXPECT_EQ(boundary_vtu_path_for("out/a.vtu"), "out/a_boundary.vtu");
  EXPECT_EQ(boundary_vtu_path_for("out/a.VTU"), "out/a_boundary.vtu");
  EXPECT_EQ(boundary_vtu_path_for("a.b.vtu"), "a.b_boundary.vtu");  // the user's dots stay
  EXPECT_EQ(boundary_vtu_path_for("noext"), "noext_boundary.vtu");
  EXPECT_EQ(points_path_for("out/t.vtu"), "out/t_points.vtu");
  EXPECT_EQ(collection_path_for("out/t.vtu"), "out/t.pvd");
  EXPECT_EQ(collection_path_for("out/t"), "out/t.pvd");
  for (const auto& p : {boundary_vtu_path_for("d/m.vtu"), points_path_for("d/t.vtu")}) {
    const std::string name = fs::path(p).filename().string();
    EXPECT_EQ(name.find('.'), name.rfind('.')) << p;
  }
}

TEST(VtkCollectionNames, names_and_files_are_xml_escaped) {
  const std::string x = collection_xml("d/c.pvd", {{"a<b>&\"c\"", "d/x&y.vtu"}});
  EXPECT_NE(x.find("name=\"a&lt;b&gt;&amp;&quot;c&quot;\""), std::string::npos) << x;
  EXPECT_NE(x.find("file=\"x&amp;y.vtu\""), std::string::npos) << x;
}

TEST_F(VtkCollection, a_mesh_vtu_comes_with_its_boundary_and_a_collection_of_both) {
  const auto m = two_triangles();
  write_mesh(m, path("m.vtu"));
  EXPECT_EQ(files(), (std::vector<std::string>{"m.pvd", "m.vtu", "m_boundary.vtu"}));
  const auto b = blocks("m.pvd");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], (std::pair<std::string, std::string>{"volume", "m.vtu"}));
  EXPECT_EQ(b[1], (std::pair<std::string, std::string>{"boundary", "m_boundary.vtu"}));
  // The boundary file is the one read_mesh pairs with the mesh: markers and names come back.
  const auto r = read_mesh<2>(path("m.vtu"));
  EXPECT_EQ(r.boundary_marker, m.boundary_marker);
  EXPECT_EQ(r.marker_names, m.marker_names);
}

TEST_F(VtkCollection, without_the_boundary_file_or_the_option_there_is_no_collection) {
  write_mesh(two_triangles(), path("a.vtu"), {.boundary_file = false});
  write_mesh(two_triangles(), path("b.vtu"), {.collection_file = false});
  EXPECT_EQ(files(), (std::vector<std::string>{"a.vtu", "b.vtu", "b_boundary.vtu"}));
}

TEST_F(VtkCollection, a_collection_that_cannot_be_written_leaves_no_vtu_behind) {
  fs::create_directory(path("m.pvd"));
  try {
    write_mesh(two_triangles(), path("m.vtu"));
    ADD_FAILURE() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("m.pvd"), std::string::npos) << e.what();
  }
  EXPECT_EQ(files(), (std::vector<std::string>{"m.pvd"}));
}

TEST_F(VtkCollection, a_tree_with_points_gets_a_collection_of_leaves_and_points) {
  const std::vector<Vec<2>> pts{{0.1, 0.1}, {0.2, 0.15}, {0.9, 0.8}};
  const auto t = tree::Quadtree::build(pts);
  write_tree_vtu(t, path("t.vtu"), points_path_for(path("t.vtu")));
  EXPECT_EQ(files(), (std::vector<std::string>{"t.pvd", "t.vtu", "t_points.vtu"}));
  const auto b = blocks("t.pvd");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], (std::pair<std::string, std::string>{"leaves", "t.vtu"}));
  EXPECT_EQ(b[1], (std::pair<std::string, std::string>{"points", "t_points.vtu"}));
  write_tree_vtu(t, path("u.vtu"), "");
  EXPECT_FALSE(fs::exists(path("u.pvd")));
}

}  // namespace
}  // namespace treemesh::io
