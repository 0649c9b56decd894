// treemesh-bench mesh2d: the 2D mesher (mesh_pslg: quadtree templates + CGAL strip) against
// CGAL's Delaunay_mesher_2 alone on the same PSLG, in the same process.
//
// Cases: A.poly from ../shared/corpus/poly2d (when present; TREEMESH_SHARED_DIR or the
// environment variable of that name), a unit square with a 64-gon hole, each at about 100k and
// 1M triangles (quick: 20k); and 2000 uniform random points in a frame without a size bound
// (quick: 300). Ours: max_size h = sqrt(2 area / target) (a mask-0 template triangle has area
// h^2 / 2), min angle 30. CGAL: shape bound B = 0.125 (20.7 degrees, its proven bound) and an
// edge bound S calibrated in an untimed run so that its triangle count matches ours (S scaled by
// sqrt(count ratio)); for the point case no size bound. Best of `repeats` runs each. Output: one
// JSON line per case with "case", "ours_s", "peer", "peer_s", "ratio" (= peer_s / ours_s, > 1:
// we are faster) and both meshes' triangle counts and angle extremes.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "treemesh/io/poly_reader.h"
#include "treemesh/pslg/input_domain.h"
#include "treemesh/mesh2d/mesh2d.h"
#include "treemesh/pslg/pslg_build.h"
#include "treemesh/check/quality.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Result {
  double seconds = std::numeric_limits<double>::infinity();
  std::size_t triangles = 0;
  double min_angle = 0, max_angle = 0;
};

Result run_ours(const treemesh::mesh::Pslg& p, double max_size, int repeats,
                std::size_t* templates) {
  Result r;
  for (int k = 0; k < repeats; ++k) {
    treemesh::mesh::Mesh2dParams params;
    params.max_size = max_size;
    treemesh::mesh::Mesh2dStats st;
    const double t0 = now_s();
    const auto m = treemesh::mesh::mesh_pslg(p, params, &st);
    r.seconds = std::min(r.seconds, now_s() - t0);
    if (k == 0) {
      const auto q = treemesh::mesh::quality_report(m);
      r.triangles = m.cells.size();
      r.min_angle = q.min_angle;
      r.max_angle = q.max_angle;
      *templates = st.template_triangles;
    }
  }
  return r;
}

Result run_cgal(const treemesh::mesh::Pslg& p, double max_size, double shape, int repeats) {
  Result r;
  for (int k = 0; k < repeats; ++k) {
    const double t0 = now_s();
    CDT cdt;
    std::vector<CDT::Vertex_handle> vh;
    vh.reserve(p.vertices.size());
    for (const auto& v : p.vertices) vh.push_back(cdt.insert(K::Point_2(v[0], v[1])));
    for (const auto& s : p.segments) cdt.insert_constraint(vh[s[0]], vh[s[1]]);
    std::vector<K::Point_2> seeds;
    for (const auto& h : p.holes) seeds.emplace_back(h[0], h[1]);
    CGAL::refine_Delaunay_mesh_2(cdt, seeds.begin(), seeds.end(), Criteria(shape, max_size), false);
    r.seconds = std::min(r.seconds, now_s() - t0);
    if (k == 0) {
      r.min_angle = 180;
      for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
        if (!f->is_in_domain()) continue;
        ++r.triangles;
        const auto& a = f->vertex(0)->point();
        const auto& b = f->vertex(1)->point();
        const auto& c = f->vertex(2)->point();
        const auto ang = treemesh::mesh::triangle_angles({a.x(), a.y()}, {b.x(), b.y()},
                                                         {c.x(), c.y()});
        for (double x : ang) {
          r.min_angle = std::min(r.min_angle, x);
          r.max_angle = std::max(r.max_angle, x);
        }
      }
    }
  }
  return r;
}

constexpr double kCgalShape = 0.125;  // B = sin^2(20.7 deg)

void report(const std::string& name, const treemesh::mesh::Pslg& p, double max_size,
            int repeats) {
  std::fprintf(stderr, "treemesh-bench: %s\n", name.c_str());
  std::size_t templates = 0;
  const Result ours = run_ours(p, max_size, repeats, &templates);
  double peer_size = 0;
  if (max_size > 0) {  // calibrate CGAL's edge bound to our triangle count (untimed)
    peer_size = 1.2 * max_size;
    for (int k = 0; k < 2; ++k) {
      const Result trial = run_cgal(p, peer_size, kCgalShape, 1);
      peer_size *= std::sqrt(double(trial.triangles) / double(ours.triangles));
    }
  }
  const Result peer = run_cgal(p, peer_size, kCgalShape, repeats);
  std::printf("{\"case\": \"%s\", \"repeat\": %d, \"input_vertices\": %zu, \"max_size\": %.9g, "
              "\"peer_max_size\": %.9g, \"peer_shape_bound\": %.9g, "
              "\"ours_s\": %.9g, \"peer\": \"CGAL Delaunay_mesher_2\", \"peer_s\": %.9g, "
              "\"ratio\": %.9g, \"ours_triangles\": %zu, \"ours_template_triangles\": %zu, "
              "\"peer_triangles\": %zu, \"ours_min_angle\": %.6g, \"ours_max_angle\": %.6g, "
              "\"peer_min_angle\": %.6g, \"peer_max_angle\": %.6g, "
              "\"ours_triangles_per_s\": %.6g, \"peer_triangles_per_s\": %.6g}\n",
              name.c_str(), repeats, p.vertices.size(), max_size, peer_size, kCgalShape,
              ours.seconds, peer.seconds, peer.seconds / ours.seconds, ours.triangles, templates,
              peer.triangles, ours.min_angle, ours.max_angle, peer.min_angle, peer.max_angle,
              ours.triangles / ours.seconds, peer.triangles / peer.seconds);
  std::fflush(stdout);
}

/// The corpus's poly2d directory, or "" when absent.
std::string corpus_poly2d() {
  const char* env = std::getenv("TREEMESH_SHARED_DIR");
  std::string shared = env ? env : TREEMESH_SHARED_DIR;
  const std::filesystem::path d = std::filesystem::path(shared) / "corpus" / "poly2d";
  return std::filesystem::is_directory(d) ? d.string() : std::string();
}

}  // namespace

int run_mesh2d_bench(bool quick, int repeats) {
  using treemesh::Vec;
  std::vector<std::pair<std::string, treemesh::mesh::Pslg>> inputs;
  if (const std::string dir = corpus_poly2d(); !dir.empty())
    inputs.emplace_back("A", treemesh::io::read_poly(dir + "/A.poly"));
  std::vector<Vec<2>> hole;
  for (int i = 0; i < 64; ++i) {
    const double a = 2 * M_PI * i / 64;
    hole.push_back({0.5 + 0.2 * std::cos(a), 0.5 + 0.2 * std::sin(a)});
  }
  inputs.emplace_back("square_hole", treemesh::mesh::pslg_from_polygons(
                                         {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, hole}, {{0.5, 0.5}}));
  const std::vector<double> targets = quick ? std::vector<double>{2e4} : std::vector<double>{1e5, 1e6};
  for (const auto& [name, p] : inputs) {
    const double area = treemesh::mesh::InputDomain(p, false).area();
    for (double target : targets) {
      const double h = std::sqrt(2 * area / target);
      report("mesh2d/" + name + "/target=" + std::to_string(long(target)), p, h, repeats);
    }
  }

  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> u(0, 1);
  const std::size_t n = quick ? 300 : 2000;
  std::vector<Vec<2>> pts(n);
  for (auto& x : pts) x = {u(rng), u(rng)};
  const auto points = treemesh::mesh::pslg_for_points(pts, 0.1);
  report("mesh2d/points/n=" + std::to_string(n), points, 0, repeats);
  return 0;
}
