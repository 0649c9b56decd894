// treemesh-bench index: the loose octree against the plain one and against CGAL's AABB_tree.
//
// Usage: treemesh-bench index [--quick] [--repeat R] [SURFACE ...]
// (no SURFACE: ../shared/corpus/surfaces/{bunny00,armadillo}.off when present, or the
// directory in the environment variable TREEMESH_SHARED_DIR instead of ../shared).
//
// Output: one JSON object per case and line on stdout (notes on stderr).
//
// 1. "cull2d/..." The frustum culling experiment of Game Programming Gems 1, 4.11 (Ulrich):
//    500 circles of radius 30, centres uniform in [30, 970]^2 (every circle inside the world
//    1000 x 1000), trees of depth 5; 100 random frustums: a 2D wedge of 45 degrees from a
//    uniform eye in the world in a uniform direction, near 0, far 500. Trees: "plain"
//    (ObjectOrthtree, smallest_cell: the lecture's InsertObjectIntoTree), "loose k=1.5" and
//    "loose k=2" (LooseOrthtree with child test). Per tree: mean candidates per frustum (the
//    objects of the visited nodes, frustum_cull without the object test), truly visible circles
//    (circle meets the wedge, exactly), precision = visible / candidates (ratio of the sums),
//    and box tests per query (node boxes classified). Fixed seed.
// 2. "cull3d/FILE/..." The same on the triangles of each surface: world = the cube around the
//    bounding box, trees of depth 7, 100 frustums of 45 degrees (aspect 1) from a uniform eye
//    in the bounding box in a uniform direction, near 0.001 d, far 0.5 d (d = bounding box
//    diagonal); truly visible = the triangle clipped by the six planes is not empty.
// 3. "index/FILE" Build time and query throughput of tree::TriangleIndex (loose octree, k = 2)
//    against CGAL::AABB_tree over the same triangles (Epick kernel, AABB_triangle_primitive on a
//    triangle vector: what surface/surface_index.h builds, minus the Surface_mesh). Build: ours =
//    the TriangleIndex constructor; CGAL = tree construction + build() + the kd-tree of
//    accelerate_distance_queries() (which nearest queries need), reported separately too.
//    Queries (1M each, --quick 20k): segments from a uniform point in the bounding box grown by
//    10% to a point 0.05 d away in a uniform direction, first crossing: ours first_crossing, CGAL
//    all_intersections + the nearest (what SurfaceIndex::first_crossing does) and, for
//    reference, CGAL any-hit do_intersect; nearest triangle to a uniform point in the grown box:
//    ours nearest_triangle, CGAL closest_point_and_primitive. "agree" counts queries where both
//    answers match (same t within 1e-9, same squared distance within 1e-9 relative).
//    Ratios are peer_s / ours_s (> 1: we are faster). Best of R repeats (1 with --quick).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "treemesh/io/surface_reader.h"
#include "treemesh/tree/frustum.h"
#include "treemesh/tree/loose_orthtree.h"
#include "treemesh/tree/object_orthtree.h"
#include "treemesh/tree/object_query.h"
#include "treemesh/tree/triangle_index.h"

namespace {

using namespace treemesh;
using namespace treemesh::tree;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void note(const std::string& s) { std::fprintf(stderr, "treemesh-bench: %s\n", s.c_str()); }

// ---- the culling experiment ------------------------------------------------------------------

struct CullTotals {
  double candidates = 0, visible = 0, box_tests = 0;
  std::size_t nodes = 0;
};

void print_cull(const std::string& name, const std::string& tree, double k, int queries,
                std::size_t objects, const CullTotals& c) {
  std::printf(
      "{\"case\": \"%s/%s\", \"tree\": \"%s\", \"k\": %g, \"objects\": %zu, \"queries\": %d, "
      "\"nodes\": %zu, \"candidates_per_query\": %.3f, \"visible_per_query\": %.3f, "
      "\"precision\": %.4f, \"box_tests_per_query\": %.3f}\n",
      name.c_str(), tree.c_str(), tree.c_str(), k, objects, queries, c.nodes,
      c.candidates / queries, c.visible / queries,
      c.candidates > 0 ? c.visible / c.candidates : 0.0, c.box_tests / queries);
  std::fflush(stdout);
}

/// Runs the frustums over one tree: candidates (objects of visited nodes) and box tests.
template <class Tree, int D>
CullTotals cull_all(const Tree& t, const std::vector<Frustum<D>>& fs,
                    const std::vector<std::vector<char>>& visible) {
  CullTotals c;
  FrustumCullParams p;
  p.test_objects = false;
  for (std::size_t q = 0; q < fs.size(); ++q) {
    QueryStats st;
    const auto cand = frustum_cull(t, fs[q], p, &st);
    c.candidates += double(cand.size());
    c.box_tests += double(st.nodes_tested);
    for (const auto& o : cand) c.visible += visible[q][o.id];
  }
  c.nodes = t.node_count();
  return c;
}

/// Circle (centre, r) meets the closed convex polygon of the 2D frustum (its corners 0, 1, 3, 2).
bool circle_meets(const Frustum<2>& f, const Vec<2>& c, double r) {
  if (f.contains(c)) return true;
  const int order[4] = {0, 1, 3, 2};
  for (int i = 0; i < 4; ++i) {
    const Vec<2>& a = f.corner(order[i]);
    const Vec<2>& b = f.corner(order[(i + 1) % 4]);
    const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / l2 : 0;
    t = std::clamp(t, 0.0, 1.0);
    const Vec<2> q{a[0] + t * dx, a[1] + t * dy};
    if (squared_distance<2>(q, c) <= r * r) return true;
  }
  return false;
}

/// Does the triangle meet the frustum? Clips it by the six planes (Sutherland-Hodgman).
bool triangle_meets(const Frustum<3>& f, const Triangle3& t) {
  std::vector<Vec<3>> poly(t.begin(), t.end()), next;
  for (const auto& pl : f.planes()) {
    next.clear();
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec<3>& a = poly[i];
      const Vec<3>& b = poly[(i + 1) % poly.size()];
      const double da = pl.eval(a), db = pl.eval(b);
      if (da >= 0) next.push_back(a);
      if ((da >= 0) != (db >= 0)) {
        const double s = da / (da - db);
        next.push_back({a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2])});
      }
    }
    poly.swap(next);
    if (poly.empty()) return false;
  }
  return true;
}

void run_cull2d() {
  constexpr int kObjects = 500, kQueries = 100, kDepth = 5;
  constexpr double kWorld = 1000, kR = 30;
  std::mt19937 rng(20260416);
  std::uniform_real_distribution<double> pos(kR, kWorld - kR), any(0, kWorld), ang(0, 2 * M_PI);
  std::vector<Vec<2>> centre(kObjects);
  for (auto& c : centre) c = {pos(rng), pos(rng)};
  std::vector<Frustum<2>> fs;
  std::vector<std::vector<char>> vis;
  for (int q = 0; q < kQueries; ++q) {
    Camera<2> cam;
    cam.eye = {any(rng), any(rng)};
    const double a = ang(rng);
    cam.target = {cam.eye[0] + std::cos(a), cam.eye[1] + std::sin(a)};
    cam.fov_deg = 45;
    cam.near = 0;
    cam.far = 500;
    fs.push_back(Frustum<2>::from_camera(cam));
    std::vector<char> v(kObjects);
    for (int i = 0; i < kObjects; ++i) v[i] = circle_meets(fs.back(), centre[i], kR);
    vis.push_back(std::move(v));
  }
  ObjectOrthtreeParams pp;
  pp.max_depth = kDepth;
  ObjectOrthtree<2, int> plain(Vec<2>{}, kWorld, pp);
  for (int i = 0; i < kObjects; ++i) plain.insert(i, sphere_box<2>(centre[i], kR));
  print_cull("cull2d", "plain", 1, kQueries, kObjects, cull_all(plain, fs, vis));
  for (double k : {1.5, 2.0}) {
    LooseOrthtreeParams lp;
    lp.k = k;
    lp.max_depth = kDepth;
    LooseOrthtree<2, int> loose(Vec<2>{}, kWorld, lp);
    for (int i = 0; i < kObjects; ++i) loose.insert(i, sphere_box<2>(centre[i], kR));
    print_cull("cull2d", k == 2 ? "loose_k2" : "loose_k1.5", k, kQueries, kObjects,
               cull_all(loose, fs, vis));
  }
}

void run_cull3d(const std::string& name, const std::vector<Triangle3>& tris) {
  constexpr int kQueries = 100, kDepth = 7;
  Box<3> bb = points_box<3>(tris[0]);
  for (const auto& t : tris)
    for (const auto& p : t)
      for (int a = 0; a < 3; ++a) bb.lo[a] = std::min(bb.lo[a], p[a]), bb.hi[a] = std::max(bb.hi[a], p[a]);
  const double diag = std::sqrt(squared_distance<3>(bb.lo, bb.hi));
  const auto [origin, side] = cube_around<3>(bb);
  std::mt19937 rng(4711);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> g(0, 1);
  std::vector<Frustum<3>> fs;
  std::vector<std::vector<char>> vis;
  for (int q = 0; q < kQueries; ++q) {
    Camera<3> cam;
    for (int a = 0; a < 3; ++a) cam.eye[a] = bb.lo[a] + u01(rng) * (bb.hi[a] - bb.lo[a]);
    Vec<3> d{g(rng), g(rng), g(rng)};
    for (int a = 0; a < 3; ++a) cam.target[a] = cam.eye[a] + d[a];
    cam.up = {g(rng), g(rng), g(rng)};
    cam.fov_deg = 45;
    cam.near = 1e-3 * diag;
    cam.far = 0.5 * diag;
    fs.push_back(Frustum<3>::from_camera(cam));
    std::vector<char> v(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) v[i] = triangle_meets(fs.back(), tris[i]);
    vis.push_back(std::move(v));
  }
  ObjectOrthtreeParams pp;
  pp.max_depth = kDepth;
  ObjectOrthtree<3, int> plain(origin, side, pp);
  for (std::size_t i = 0; i < tris.size(); ++i) plain.insert(int(i), points_box<3>(tris[i]));
  print_cull("cull3d/" + name, "plain", 1, kQueries, tris.size(), cull_all(plain, fs, vis));
  for (double k : {1.5, 2.0}) {
    LooseOrthtreeParams lp;
    lp.k = k;
    lp.max_depth = kDepth;
    LooseOrthtree<3, int> loose(origin, side, lp);
    for (std::size_t i = 0; i < tris.size(); ++i) loose.insert(int(i), points_box<3>(tris[i]));
    print_cull("cull3d/" + name, k == 2 ? "loose_k2" : "loose_k1.5", k, kQueries, tris.size(),
               cull_all(loose, fs, vis));
  }
}

// ---- ours against CGAL's AABB tree -----------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalTriangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, CgalTriangles::const_iterator>;
using AabbTree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
K::Point_3 pt(const Vec<3>& p) { return {p[0], p[1], p[2]}; }

template <class F>
double best_of(int repeats, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    const double t0 = now_s();
    f();
    best = std::min(best, now_s() - t0);
  }
  return best;
}

void run_index_case(const std::string& name, const mesh::TriangleSurface& s, bool quick,
                    int repeats) {
  const std::size_t nq = quick ? 20000 : 1000000;
  // Build.
  std::unique_ptr<TriangleIndex> ours;
  const double ours_build = best_of(repeats, [&] {
    ours.reset();
    ours = std::make_unique<TriangleIndex>(s.vertices, s.triangles);
  });
  CgalTriangles ct;
  for (const auto& t : s.triangles)
    ct.emplace_back(pt(s.vertices[t[0]]), pt(s.vertices[t[1]]), pt(s.vertices[t[2]]));
  std::unique_ptr<AabbTree> cgal;
  double cgal_tree_s = std::numeric_limits<double>::infinity();
  const double cgal_build = best_of(repeats, [&] {
    cgal.reset();
    const double t0 = now_s();
    cgal = std::make_unique<AabbTree>(ct.cbegin(), ct.cend());
    cgal->build();
    cgal_tree_s = std::min(cgal_tree_s, now_s() - t0);
    cgal->accelerate_distance_queries();
  });
  // Queries.
  const Box<3>& bb = ours->bbox();
  const double diag = std::sqrt(squared_distance<3>(bb.lo, bb.hi));
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u01(0, 1);
  std::normal_distribution<double> g(0, 1);
  auto in_box = [&] {
    Vec<3> p;
    for (int a = 0; a < 3; ++a) {
      const double ext = bb.hi[a] - bb.lo[a];
      p[a] = bb.lo[a] - 0.1 * ext + 1.2 * ext * u01(rng);
    }
    return p;
  };
  std::vector<std::pair<Vec<3>, Vec<3>>> segs(nq);
  for (auto& [a, b] : segs) {
    a = in_box();
    Vec<3> d{g(rng), g(rng), g(rng)};
    const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    for (int k = 0; k < 3; ++k) b[k] = a[k] + 0.05 * diag * d[k] / l;
  }
  std::vector<Vec<3>> pts(nq);
  for (auto& p : pts) p = in_box();

  std::vector<double> t_ours(nq), t_cgal(nq), d_ours(nq), d_cgal(nq);
  std::size_t nodes = 0, tested = 0;
  const double ours_seg = best_of(repeats, [&] {
    nodes = tested = 0;
    for (std::size_t i = 0; i < nq; ++i) {
      QueryStats st;
      const auto r = ours->first_crossing(segs[i].first, segs[i].second, &st);
      t_ours[i] = r ? r->second : -1;
      nodes += st.nodes_tested;
      tested += st.objects_tested;
    }
  });
  const double cgal_seg = best_of(repeats, [&] {
    std::vector<AabbTree::Intersection_and_primitive_id<K::Segment_3>::Type> hits;
    for (std::size_t i = 0; i < nq; ++i) {
      const K::Segment_3 seg(pt(segs[i].first), pt(segs[i].second));
      hits.clear();
      cgal->all_intersections(seg, std::back_inserter(hits));
      double best = std::numeric_limits<double>::infinity();
      const double len2 = seg.squared_length();
      for (const auto& h : hits) {
        if (const auto* p = boost::get<K::Point_3>(&h.first))
          best = std::min(best, std::sqrt(CGAL::squared_distance(seg.source(), *p) / len2));
      }
      t_cgal[i] = std::isfinite(best) ? best : -1;
    }
  });
  std::size_t any = 0;
  const double cgal_any = best_of(repeats, [&] {
    any = 0;
    for (std::size_t i = 0; i < nq; ++i)
      any += cgal->do_intersect(K::Segment_3(pt(segs[i].first), pt(segs[i].second)));
  });
  std::size_t seg_agree = 0, seg_hits = 0;
  for (std::size_t i = 0; i < nq; ++i) {
    seg_hits += t_ours[i] >= 0;
    seg_agree += (t_ours[i] < 0 && t_cgal[i] < 0) || std::abs(t_ours[i] - t_cgal[i]) <= 1e-9;
  }
  std::size_t nn_nodes = 0;
  const double ours_nn = best_of(repeats, [&] {
    nn_nodes = 0;
    for (std::size_t i = 0; i < nq; ++i) {
      QueryStats st;
      d_ours[i] = ours->nearest_triangle(pts[i], &st).second;
      nn_nodes += st.nodes_tested;
    }
  });
  const double cgal_nn = best_of(repeats, [&] {
    for (std::size_t i = 0; i < nq; ++i) {
      const auto r = cgal->closest_point_and_primitive(pt(pts[i]));
      d_cgal[i] = CGAL::squared_distance(pt(pts[i]), r.first);
    }
  });
  std::size_t nn_agree = 0;
  for (std::size_t i = 0; i < nq; ++i)
    nn_agree += std::abs(d_ours[i] - d_cgal[i]) <= 1e-9 * std::max(d_cgal[i], 1e-300);
  std::printf(
      "{\"case\": \"index/%s\", \"triangles\": %zu, \"queries\": %zu, \"repeat\": %d, "
      "\"ours_nodes\": %zu, \"ours_build_s\": %.6f, \"peer\": \"CGAL AABB_tree\", "
      "\"peer_build_s\": %.6f, \"peer_tree_only_build_s\": %.6f, \"build_ratio\": %.3f, "
      "\"ours_segment_s\": %.6f, \"peer_segment_all_s\": %.6f, \"segment_ratio\": %.3f, "
      "\"peer_segment_any_s\": %.6f, \"segment_hits\": %zu, \"peer_any_hits\": %zu, "
      "\"segment_agree\": %zu, \"ours_segment_nodes_per_query\": %.2f, "
      "\"ours_segment_tris_per_query\": %.2f, \"ours_nearest_s\": %.6f, \"peer_nearest_s\": %.6f, "
      "\"nearest_ratio\": %.3f, \"nearest_agree\": %zu, \"ours_nearest_nodes_per_query\": %.2f}\n",
      name.c_str(), s.triangles.size(), nq, repeats, ours->tree().node_count(), ours_build,
      cgal_build, cgal_tree_s, cgal_build / ours_build, ours_seg, cgal_seg, cgal_seg / ours_seg,
      cgal_any, seg_hits, any, seg_agree, double(nodes) / nq, double(tested) / nq, ours_nn,
      cgal_nn, cgal_nn / ours_nn, nn_agree, double(nn_nodes) / nq);
  std::fflush(stdout);
}

std::vector<std::string> default_inputs() {
  const char* env = std::getenv("TREEMESH_SHARED_DIR");
  const std::filesystem::path dir =
      std::filesystem::path(env ? env : "../shared") / "corpus" / "surfaces";
  std::vector<std::string> out;
  for (const char* f : {"bunny00.off", "armadillo.off"})
    if (std::filesystem::exists(dir / f)) out.push_back((dir / f).string());
  return out;
}

}  // namespace

int run_index_bench(bool quick, int repeats, const std::vector<std::string>& inputs_given) {
  run_cull2d();
  const std::vector<std::string> inputs = inputs_given.empty() ? default_inputs() : inputs_given;
  if (inputs.empty()) note("index: no surfaces given and none found in ../shared: 2D only");
  for (const auto& path : inputs) {
    const mesh::TriangleSurface s = io::read_surface(path);
    const std::string name = std::filesystem::path(path).stem().string();
    std::vector<Triangle3> tris;
    for (const auto& t : s.triangles) tris.push_back({s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]});
    run_cull3d(name, tris);
    run_index_case(name, s, quick, repeats);
  }
  return 0;
}
