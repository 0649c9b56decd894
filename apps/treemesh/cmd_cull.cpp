// `treemesh cull MESH --eye X,Y,Z --target X,Y,Z [--up X,Y,Z] [--fov DEG] [--aspect A]
// [--near N] [--far F] -o VISIBLE.vtu [--index plain|loose] [--json [FILE]]`: frustum culling
// of a tetrahedral mesh (issue 5). Every tetrahedron's bounding box goes into a plain octree
// (smallest containing cell) or a loose octree (k = 2, direct placement); the frustum query
// (tree/object_query.h) keeps the tetrahedra whose box is not NOT visible, and they are written
// as a .vtu with Int32 CellData `visibility` (1 partly, 2 fully: the box's visibility) and
// `region`. Defaults: up (0, 0, 1), fov 45, aspect 1, near 0, far the distance from the eye to
// the farthest corner of the mesh's bounding box (nothing beyond the far plane then).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"
#include "commands.h"
#include "treemesh/core/error.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/tree/frustum.h"
#include "treemesh/tree/loose_orthtree.h"
#include "treemesh/tree/object_orthtree.h"
#include "treemesh/tree/object_query.h"

namespace treemesh::cli {

namespace {

struct CullOptions {
  std::string input, output, json;
  std::string eye, target, up = "0,0,1";
  double fov = 45, aspect = 1, near = 0, far = std::nan("");  // NaN: not given
  std::string index = "loose";
};

/// "X,Y,Z" -> a point. @throws ParameterError naming the option.
Vec<3> parse_point(const std::string& s, const char* option) {
  Vec<3> p{};
  std::size_t pos = 0;
  for (int a = 0; a < 3; ++a) {
    const std::size_t end = a < 2 ? s.find(',', pos) : s.size();
    if (end == std::string::npos) break;
    const std::string tok = s.substr(pos, end - pos);
    char* stop = nullptr;
    p[a] = std::strtod(tok.c_str(), &stop);
    if (tok.empty() || *stop != '\0' || !std::isfinite(p[a]))
      throw ParameterError(std::string(option) + " '" + s + "': expected three finite numbers X,Y,Z");
    pos = end + 1;
    if (a == 2) return p;
  }
  throw ParameterError(std::string(option) + " '" + s + "': expected three numbers X,Y,Z");
}

std::string vtu_of_visible(const mesh::TetMesh& m, const std::vector<tree::CulledObject>& vis) {
  std::vector<std::uint32_t> to(m.vertices.size(), 0xffffffffu);
  std::vector<std::uint32_t> used;
  for (const auto& c : vis)
    for (auto v : m.cells[c.id])
      if (to[v] == 0xffffffffu) {
        to[v] = std::uint32_t(used.size());
        used.push_back(v);
      }
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\"?>\n<!-- treemesh cull: the tetrahedra in view -->\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << used.size() << "\" NumberOfCells=\""
    << vis.size() << "\">\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
    << "format=\"ascii\">\n";
  for (auto v : used) s << m.vertices[v][0] << ' ' << m.vertices[v][1] << ' ' << m.vertices[v][2] << '\n';
  s << "</DataArray>\n</Points>\n<Cells>\n"
    << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : vis) {
    for (auto v : m.cells[c.id]) s << to[v] << ' ';
    s << '\n';
  }
  s << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < vis.size(); ++i) s << 4 * (i + 1) << '\n';
  s << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < vis.size(); ++i) s << "10\n";
  s << "</DataArray>\n</Cells>\n<CellData Scalars=\"visibility\">\n"
    << "<DataArray type=\"Int32\" Name=\"visibility\" format=\"ascii\">\n";
  for (const auto& c : vis) s << int(c.visibility) << '\n';
  s << "</DataArray>\n<DataArray type=\"Int32\" Name=\"region\" format=\"ascii\">\n";
  for (const auto& c : vis) s << (m.cell_region.empty() ? 0 : m.cell_region[c.id]) << '\n';
  s << "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return s.str();
}

/// Fills tree t with the boxes and culls: the visible ids, the stats, the node count.
template <class Tree>
std::vector<tree::CulledObject> cull_with(Tree t, const std::vector<Box<3>>& boxes,
                                          const tree::Frustum<3>& fr, tree::QueryStats& st,
                                          std::size_t& nodes) {
  for (std::uint32_t i = 0; i < boxes.size(); ++i) t.insert(i, boxes[i]);
  nodes = t.node_count();
  return tree::frustum_cull(t, fr, {}, &st);
}

int run_cull(const CullOptions& o) {
  Stopwatch sw;
  if (o.output.size() < 4 || o.output.substr(o.output.size() - 4) != ".vtu")
    throw ParameterError("-o " + o.output + ": the output must be a .vtu file");
  if (o.index != "plain" && o.index != "loose")
    throw ParameterError("--index " + o.index + ": expected plain or loose");
  tree::Camera<3> cam;
  cam.eye = parse_point(o.eye, "--eye");
  cam.target = parse_point(o.target, "--target");
  cam.up = parse_point(o.up, "--up");
  cam.fov_deg = o.fov;
  cam.aspect = o.aspect;
  cam.near = o.near;
  check_output_directory(o.output);
  if (io::mesh_file_dimension(o.input) != 3)
    throw InputError(o.input + ": cull needs a tetrahedral (3D) mesh");
  const mesh::TetMesh m = io::read_mesh<3>(o.input);
  if (m.cells.empty()) throw InputError(o.input + ": the mesh has no tetrahedra");
  std::vector<Box<3>> boxes;
  boxes.reserve(m.cells.size());
  for (const auto& c : m.cells) {
    const std::array<Vec<3>, 4> p{m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]],
                                  m.vertices[c[3]]};
    boxes.push_back(tree::points_box<3>(p));
  }
  Box<3> bb = boxes[0];
  for (const auto& b : boxes)
    for (int a = 0; a < 3; ++a) bb.lo[a] = std::min(bb.lo[a], b.lo[a]), bb.hi[a] = std::max(bb.hi[a], b.hi[a]);
  if (!std::isnan(o.far)) {
    cam.far = o.far;
  } else {
    double f2 = 0;
    for (int k = 0; k < 8; ++k) {
      Vec<3> c;
      for (int a = 0; a < 3; ++a) c[a] = (k >> a) & 1 ? bb.hi[a] : bb.lo[a];
      f2 = std::max(f2, squared_distance<3>(c, cam.eye));
    }
    cam.far = std::max(std::sqrt(f2) * (1 + 1e-9), cam.near + 1e-9 * (1 + cam.near));
  }
  const tree::Frustum<3> fr = tree::Frustum<3>::from_camera(cam);
  const auto [origin, side] = tree::cube_around<3>(bb);
  tree::QueryStats st;
  std::vector<tree::CulledObject> vis;
  std::size_t nodes = 0;
  if (o.index == "plain") {
    tree::ObjectOrthtreeParams p;
    p.max_depth = 10;
    vis = cull_with(tree::ObjectOrthtree<3, std::uint32_t>(origin, side, p), boxes, fr, st, nodes);
  } else {
    tree::LooseOrthtreeParams p;
    p.max_depth = 10;
    vis = cull_with(tree::LooseOrthtree<3, std::uint32_t>(origin, side, p), boxes, fr, st, nodes);
  }
  std::sort(vis.begin(), vis.end(),
            [](const tree::CulledObject& x, const tree::CulledObject& y) { return x.id < y.id; });
  std::size_t fully = 0;
  for (const auto& c : vis) fully += c.visibility == tree::Visibility::fully;
  write_text_file(o.output, vtu_of_visible(m, vis));
  const double s = sw.seconds();
  if (o.json != "-") {
    std::printf("treemesh cull: %s: %zu tetrahedra, %zu visible (%zu partly, %zu fully) -> %s\n",
                o.input.c_str(), m.cells.size(), vis.size(), vis.size() - fully, fully,
                o.output.c_str());
    std::printf("  index %s: %zu nodes, %zu node boxes tested, %zu tetrahedron boxes tested, "
                "%.3f s\n",
                o.index.c_str(), nodes, st.nodes_tested, st.objects_tested, s);
  }
  if (!o.json.empty()) {
    Json j;
    j.add("command", "cull").add("input", o.input).add("output", o.output).add("index", o.index)
        .add("cells", m.cells.size()).add("visible", vis.size())
        .add("partly", vis.size() - fully).add("fully", fully).add("nodes", nodes)
        .add("nodes_tested", st.nodes_tested).add("cells_tested", st.objects_tested)
        .add("far", cam.far).add("seconds", s);
    emit_json(o.json, j);
  }
  return kOk;
}

}  // namespace

std::function<int()> add_cull_command(CLI::App& app) {
  auto o = std::make_shared<CullOptions>();
  CLI::App* c = app.add_subcommand(
      "cull", "Frustum culling: write the tetrahedra of a mesh that a camera can see");
  c->add_option("MESH", o->input, "tetrahedral mesh: .vtu .msh .node/.ele .mesh")->required();
  c->add_option("--eye", o->eye, "camera position X,Y,Z")->required();
  c->add_option("--target", o->target, "a point the camera looks at X,Y,Z")->required();
  c->add_option("--up", o->up, "up direction X,Y,Z")->capture_default_str();
  c->add_option("--fov", o->fov, "vertical field of view, degrees, in (0, 180)")
      ->capture_default_str()->check(number_in(0, 180));
  c->add_option("--aspect", o->aspect, "image width / height (> 0)")->capture_default_str()
      ->check(number_in(0, INFINITY));
  c->add_option("--near", o->near, "near plane distance (>= 0)")->capture_default_str()
      ->check(number_in(0, INFINITY));
  c->add_option("--far", o->far,
                "far plane distance (default: to the farthest corner of the mesh's bounding box)")
      ->check(number_in(0, INFINITY));
  c->add_option("-o,--output", o->output, "output .vtu of the visible tetrahedra")->required();
  c->add_option("--index", o->index, "spatial index: plain (smallest cell) or loose (k = 2)")
      ->capture_default_str();
  c->add_option("--json", o->json, "write the counts as JSON to this file ('-': stdout only)")
      ->expected(0, 1)->default_str("-");
  return [o]() { return run_cull(*o); };
}

}  // namespace treemesh::cli
