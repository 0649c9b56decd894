// treemesh-bench points3d POINTS...: 3D point sets as mesh vertices, three ways, in one run:
//
//   cavity (shipped, point_vertices.h): the template mesh of the enlarged bounding box refined
//          around the points, then TetGen -pq1.414Y meshes a cavity around the points;
//   warp   (the measured alternative, this file only): the same template mesh, then the nearest
//          interior mesh vertex of each point is moved onto it (each vertex at most once), as
//          warping lattice corners onto input points did in 2D;
//   TetGen (the peer): -pq1.414 on the same box with the points as free vertices.
//
// One JSON object per input: per method the tets, seconds, min/max dihedral (warp: over the tets
// that did not invert, and the number that did), "ours_s" the cavity run's seconds, and
// "ratio" = our cavity tets/s over TetGen's (> 1: we are faster). The default size always
// (--quick changes nothing here).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "treemesh/io/point_reader.h"
#include "treemesh/mesh3d/mesh3d_points.h"
#include "treemesh/check/quality.h"
#include "treemesh/peers/tetgen_peer.h"
#include "treemesh/tree/orthtree.h"
#include "treemesh/tree/query.h"

namespace {

namespace mesh = treemesh::mesh;
using treemesh::Vec;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Range {
  double min = std::numeric_limits<double>::infinity(), max = 0;
  std::size_t cells = 0, inverted = 0;
};

/// Dihedral range of cells [from, to) of m; cells of non-positive volume are counted apart.
Range dihedral_range(const mesh::TetMesh& m, std::size_t from, std::size_t to) {
  Range r;
  for (std::size_t c = from; c < to; ++c) {
    const auto q = mesh::cell_quality(m, c);
    if (q.orientation <= 0) {
      ++r.inverted;
      continue;
    }
    ++r.cells;
    r.min = std::min(r.min, q.min_angle);
    r.max = std::max(r.max, q.max_angle);
  }
  return r;
}

/// The warp alternative: each point takes the nearest interior vertex not taken yet.
/// Returns the number of points that found one.
std::size_t warp_onto_points(mesh::TetMesh& m, const std::vector<Vec<3>>& points) {
  std::vector<char> boundary(m.vertices.size(), 0);
  for (const auto& f : m.boundary)
    for (auto v : f) boundary[v] = 1;
  std::vector<Vec<3>> interior;
  std::vector<std::uint32_t> id;
  for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
    if (!boundary[v]) interior.push_back(m.vertices[v]), id.push_back(v);
  auto t = treemesh::tree::Octree::build(interior, {.capacity = 8});
  std::size_t moved = 0;
  for (const auto& p : points) {
    const auto k = treemesh::tree::nearest_point(t, p);
    if (k == treemesh::tree::kNoPoint) break;
    m.vertices[id[k]] = p;
    t.remove(k);
    ++moved;
  }
  return moved;
}

void add_range(std::string& j, const char* key, const Range& r) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                ", \"%s_tets\": %zu, \"%s_min_dihedral\": %.6g, \"%s_max_dihedral\": %.6g", key,
                r.cells, key, r.cells ? r.min : 0.0, key, r.max);
  j += buf;
}

}  // namespace

int run_points3d_bench(bool /*quick*/, int /*repeats*/, const std::vector<std::string>& inputs) {
  if (inputs.empty())
    throw std::invalid_argument(
        "points3d needs point files, e.g. ../shared/corpus/points3d/oni.xyz");
  for (const auto& path : inputs) {
    const auto ps = treemesh::io::read_points(path);
    if (ps.dim != 3) throw std::invalid_argument(path + ": not a 3D point set");
    const std::string name = std::filesystem::path(path).stem().string();
    const mesh::TriangleSurface box = mesh::enlarged_box_surface(ps.points, 0.1);

    std::fprintf(stderr, "treemesh-bench: points3d/%s: cavity\n", name.c_str());
    mesh::PointMesh3dParams pp;
    pp.points_as_vertices = true;
    pp.vertices.cavity_mesher = treemesh::peers::tetgen_cavity_mesher();
    mesh::PointMesh3dStats cs;
    double t0 = now_s();
    const mesh::TetMesh cavity = mesh::mesh_points(ps.points, &box, pp, &cs);
    const double cavity_s = now_s() - t0;
    const std::size_t n_tmpl = cavity.cells.size() - cs.vertices.strip_tets;
    const Range tmpl = dihedral_range(cavity, 0, n_tmpl);
    const Range strip = dihedral_range(cavity, n_tmpl, cavity.cells.size());
    const Range all_cavity = dihedral_range(cavity, 0, cavity.cells.size());

    std::fprintf(stderr, "treemesh-bench: points3d/%s: warp\n", name.c_str());
    pp.points_as_vertices = false;
    t0 = now_s();
    mesh::TetMesh warped = mesh::mesh_points(ps.points, &box, pp);
    const std::size_t moved = warp_onto_points(warped, ps.points);
    const double warp_s = now_s() - t0;
    const Range warp = dihedral_range(warped, 0, warped.cells.size());

    std::fprintf(stderr, "treemesh-bench: points3d/%s: TetGen -pq1.414\n", name.c_str());
    treemesh::peers::TetgenPlc plc;
    plc.points = box.vertices;
    plc.triangles = box.triangles;
    plc.markers = box.triangle_tag;
    plc.points.insert(plc.points.end(), ps.points.begin(), ps.points.end());
    treemesh::peers::TetgenStats ts;
    const mesh::TetMesh peer = treemesh::peers::tetgen_mesh(plc, "pq1.414", &ts);
    const Range peer_r = dihedral_range(peer, 0, peer.cells.size());

    std::string j = "{\"case\": \"points3d/" + name + "\", \"input\": \"" + path +
                    "\", \"points\": " + std::to_string(ps.points.size());
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  ", \"ours_s\": %.6g, \"cavity_inserted\": %zu, \"cavity_strip_tets\": %zu, "
                  "\"warp_s\": %.6g, \"warp_moved\": %zu, \"warp_inverted\": %zu, \"peer\": "
                  "\"TetGen -pq1.414\", \"peer_s\": %.6g",
                  cavity_s, cs.vertices.inserted, cs.vertices.strip_tets, warp_s, moved,
                  warp.inverted, ts.seconds);
    j += buf;
    add_range(j, "cavity", all_cavity);
    add_range(j, "cavity_template", tmpl);
    add_range(j, "cavity_strip", strip);
    add_range(j, "warp", warp);
    add_range(j, "peer", peer_r);
    const double ours_rate = double(cavity.cells.size()) / cavity_s;
    const double peer_rate = double(peer.cells.size()) / ts.seconds;
    std::snprintf(buf, sizeof buf,
                  ", \"ours_tets_per_s\": %.6g, \"peer_tets_per_s\": %.6g, \"ratio\": %.6g}",
                  ours_rate, peer_rate, ours_rate / peer_rate);
    j += buf;
    std::printf("%s\n", j.c_str());
    std::fflush(stdout);
  }
  return 0;
}
