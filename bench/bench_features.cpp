// treemesh-bench features [SURFACE...]: the exact boundary (--boundary exact) against CGAL Mesh_3
// with protected features, on CAD surfaces (default: the corpus's fandisk, anchor, joint,
// casting, step, rotor), for the table of docs/mesh3d.md ("Against CGAL Mesh_3 with protected
// features").
//
// ours: treemesh::mesh::mesh_surface with BoundaryMode::exact, feature angle 30, default size.
// peer: CGAL::Polyhedral_mesh_domain_with_features_3 on the same triangles, detect_features(30),
//       make_mesh_3 (Sequential_tag; no Lloyd, no ODT, perturb and exude: CGAL's defaults) with
//       criteria scaled from our finest side h: edge_size = facet_size = s, cell_size = 2 s,
//       facet_distance = s / 10, facet_angle 25, cell_radius_edge_ratio 3, where s starts at
//       h and (unless --quick) is rescaled once by (peer tets / our tets)^(1/2.5) when CGAL's tet
//       count misses ours by more than 30%; the run reported is the last one.
//
// Both run single-threaded, each in a forked child (CGAL: 180 s limit per run, then reported as
// "peer_status": "timeout"). Times: "ours_s" = mesh_surface (surface index, features, octree,
// stuffing, matching); "peer_s" = domain + detect_features + make_mesh_3 ("peer_mesh_s" the last
// alone); building CGAL's polyhedron from our triangles is outside, like reading the file.
//
// Both meshes are measured by the same code on a treemesh TetMesh (CGAL's: the cells in the
// complex, oriented positively, and the complex's surface facets oriented outward): tets,
// min/max dihedral (quality_report), inverted cells, two-sided sampled Hausdorff distance of the
// boundary (check/surface_distance.h), and "features matched": the input feature edges
// (surface_features.h, angle 30) are sampled at 5 points each (ends, quarters, middle); a sample
// is matched when a mesh boundary edge lies within 1e-9 of the bounding-box diagonal of it
// ("*_features_matched"; also at 1e-3: "*_features_near"). Both meshes approximate a curved
// feature curve by chords, whose middles are off the curve, so neither reaches 1 on curved
// curves.
//
// One JSON object per input on stdout; "ratio" = peer_s / ours_s (> 1: we are faster).
#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_mesh_domain_with_features_3.h>
#include <CGAL/make_mesh_3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace {

namespace mesh = treemesh::mesh;
using mesh::TetMesh;

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using Domain = CGAL::Polyhedral_mesh_domain_with_features_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

using Segments = std::vector<K::Segment_3>;
using SegmentTree = CGAL::AABB_tree<
    CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, Segments::const_iterator>>>;

constexpr double kFeatureAngle = 30;
constexpr double kPeerTimeLimit = 180;  // seconds per CGAL run
constexpr double kCountTolerance = 0.3;

/// What a child sends back through its pipe (plain data).
struct Result {
  int status = 0;  ///< 0 ok, 1 failed, 2 timed out
  double seconds = 0, mesh_seconds = 0, finest_side = 0;
  double tets = 0, vertices = 0, boundary = 0, inverted = 0, degenerate = 0, flipped = 0;
  double min_dihedral = 0, max_dihedral = 0;
  double mesh_to_input = 0, input_to_mesh = 0;
  double features_matched = 0, features_near = 0;
  double corners = 0, curve_edges = 0;  ///< CGAL: corners and feature edges in the complex
};

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Runs `f` in a forked child (killed after `limit` seconds if > 0) and returns its Result.
Result in_child(const std::function<Result()>& f, double limit) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    if (limit > 0) alarm(static_cast<unsigned>(limit));
    Result r;
    try {
      r = f();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "treemesh-bench: features: %s\n", e.what());
      r.status = 1;
    }
    const bool sent = write(fd[1], &r, sizeof r) == sizeof r;
    close(fd[1]);
    _exit(sent ? 0 : 1);
  }
  close(fd[1]);
  Result r;
  const bool got = read(fd[0], &r, sizeof r) == sizeof r;
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM) {
    Result t;
    t.status = 2;
    t.seconds = limit;
    return t;
  }
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    Result bad;
    bad.status = 1;
    return bad;
  }
  return r;
}

/// The inputs the measures share: the surface, its feature edges and bounding-box diagonal.
struct Input {
  mesh::TriangleSurface s;
  Segments features;  ///< input feature edges
  double diag = 0;
};

double point_segment_distance(const treemesh::Vec<3>& p, const treemesh::Vec<3>& a,
                              const treemesh::Vec<3>& b) {
  treemesh::Vec<3> ab{}, ap{};
  double len2 = 0, dot = 0;
  for (int i = 0; i < 3; ++i) {
    ab[i] = b[i] - a[i], ap[i] = p[i] - a[i];
    len2 += ab[i] * ab[i], dot += ab[i] * ap[i];
  }
  const double t = len2 > 0 ? std::clamp(dot / len2, 0.0, 1.0) : 0.0;
  double d2 = 0;
  for (int i = 0; i < 3; ++i) d2 += (ap[i] - t * ab[i]) * (ap[i] - t * ab[i]);
  return std::sqrt(d2);
}

/// The common measures of a mesh (see the top of the file).
void measure(const TetMesh& m, const Input& in, Result& r) {
  const auto q = mesh::quality_report(m);
  r.tets = double(m.cells.size());
  r.vertices = double(m.vertices.size());
  r.boundary = double(m.boundary.size());
  r.inverted = double(q.inverted);
  r.degenerate = double(q.degenerate);
  r.min_dihedral = q.min_angle;
  r.max_dihedral = q.max_angle;
  const mesh::SurfaceDistance d = mesh::boundary_distance(m, in.s);
  r.mesh_to_input = d.mesh_to_input;
  r.input_to_mesh = d.input_to_mesh;

  // The boundary edges, once each, in an AABB tree of segments.
  std::vector<std::array<std::uint32_t, 2>> edges;
  edges.reserve(3 * m.boundary.size());
  for (const auto& f : m.boundary)
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t a = f[i], b = f[(i + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  Segments segs;
  segs.reserve(edges.size());
  auto pt = [&](std::uint32_t v) {
    return K::Point_3(m.vertices[v][0], m.vertices[v][1], m.vertices[v][2]);
  };
  for (const auto& e : edges) segs.emplace_back(pt(e[0]), pt(e[1]));
  SegmentTree tree(segs.cbegin(), segs.cend());
  tree.accelerate_distance_queries();

  std::size_t samples = 0, matched = 0, near = 0;
  const double tight = 1e-9 * in.diag, loose = 1e-3 * in.diag;
  for (const auto& fe : in.features) {
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const K::Point_3 p = fe.source() + t * (fe.target() - fe.source());
      ++samples;
      if (segs.empty()) continue;
      // The closest segment's exact distance (closest_point is a constructed point; recompute
      // the distance in plain doubles for the tight test).
      const auto hit = tree.closest_point_and_primitive(p);
      const K::Segment_3& sg = *hit.second;
      const double dist = point_segment_distance(
          {p.x(), p.y(), p.z()}, {sg.source().x(), sg.source().y(), sg.source().z()},
          {sg.target().x(), sg.target().y(), sg.target().z()});
      matched += dist <= tight;
      near += dist <= loose;
    }
  }
  r.features_matched = samples ? double(matched) / double(samples) : 1.0;
  r.features_near = samples ? double(near) / double(samples) : 1.0;
}

/// CGAL's complex as a TetMesh: the cells in the complex (vertices numbered in order of first
/// use), each made positively oriented (`flipped` counts the swaps, expected 0), and its
/// surface facets oriented outward from their cell in the complex.
TetMesh to_tet_mesh(const C3t3& c3t3, std::size_t& flipped) {
  TetMesh m;
  std::unordered_map<Tr::Vertex_handle, std::uint32_t> id;
  auto vid = [&](Tr::Vertex_handle v) {
    auto [it, fresh] = id.try_emplace(v, static_cast<std::uint32_t>(m.vertices.size()));
    if (fresh) {
      const auto& p = v->point().point();
      m.vertices.push_back(
          {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
    }
    return it->second;
  };
  auto det = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, std::uint32_t d) {
    const auto &pa = m.vertices[a], &pb = m.vertices[b], &pc = m.vertices[c], &pd = m.vertices[d];
    const double u[3] = {pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]};
    const double v[3] = {pc[0] - pa[0], pc[1] - pa[1], pc[2] - pa[2]};
    const double w[3] = {pd[0] - pa[0], pd[1] - pa[1], pd[2] - pa[2]};
    return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0]);
  };
  flipped = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<std::uint32_t, 4> t{vid(c->vertex(0)), vid(c->vertex(1)), vid(c->vertex(2)),
                                   vid(c->vertex(3))};
    if (det(t[0], t[1], t[2], t[3]) < 0) std::swap(t[2], t[3]), ++flipped;
    m.cells.push_back(t);
    m.cell_region.push_back(0);
  }
  const Tr& tr = c3t3.triangulation();
  for (auto f = c3t3.facets_in_complex_begin(); f != c3t3.facets_in_complex_end(); ++f) {
    Tr::Facet fc = *f;
    if (!c3t3.is_in_complex(fc.first)) fc = tr.mirror_facet(fc);
    if (!c3t3.is_in_complex(fc.first)) continue;  // between two outside cells: not a boundary
    const int i = fc.second;
    std::array<std::uint32_t, 3> tri{vid(fc.first->vertex((i + 1) % 4)),
                                     vid(fc.first->vertex((i + 2) % 4)),
                                     vid(fc.first->vertex((i + 3) % 4))};
    const std::uint32_t opposite = vid(fc.first->vertex(i));
    // Outward: the opposite vertex lies on the negative side of (a, b, c).
    if (det(tri[0], tri[1], tri[2], opposite) > 0) std::swap(tri[1], tri[2]);
    m.boundary.push_back(tri);
    m.boundary_marker.push_back(0);
  }
  return m;
}

struct PeerCriteria {
  double edge_size, facet_size, cell_size, facet_distance;
  static PeerCriteria from(double s) { return {s, s, 2 * s, s / 10}; }
};

Result run_peer(const Input& in, const Polyhedron& poly, const PeerCriteria& c) {
  Result r;
  const double t0 = now_s();
  Domain domain(poly);
  domain.detect_features(kFeatureAngle);
  namespace p = CGAL::parameters;
  const Criteria criteria(p::edge_size = c.edge_size, p::facet_angle = 25,
                          p::facet_size = c.facet_size, p::facet_distance = c.facet_distance,
                          p::cell_radius_edge_ratio = 3, p::cell_size = c.cell_size);
  const double t1 = now_s();
  const C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_lloyd(), p::no_odt(),
                                            p::perturb(), p::exude());
  const double t2 = now_s();
  alarm(0);  // the limit is on meshing, not on measuring
  r.seconds = t2 - t0;
  r.mesh_seconds = t2 - t1;
  r.corners = double(c3t3.number_of_corners());
  r.curve_edges = double(c3t3.number_of_edges_in_complex());
  std::size_t flipped = 0;
  const TetMesh m = to_tet_mesh(c3t3, flipped);
  r.flipped = double(flipped);
  measure(m, in, r);
  return r;
}

std::string status_name(int s) { return s == 0 ? "ok" : s == 2 ? "timeout" : "failed"; }

void print_side(const char* who, const Result& r) {
  std::printf(
      "\"%s_tets\": %.0f, \"%s_vertices\": %.0f, \"%s_boundary_triangles\": %.0f, "
      "\"%s_min_dihedral\": %.6g, \"%s_max_dihedral\": %.6g, \"%s_inverted\": %.0f, "
      "\"%s_degenerate\": %.0f, \"%s_mesh_to_input\": %.6g, \"%s_input_to_mesh\": %.6g, "
      "\"%s_features_matched\": %.6g, \"%s_features_near\": %.6g",
      who, r.tets, who, r.vertices, who, r.boundary, who, r.min_dihedral, who, r.max_dihedral, who,
      r.inverted, who, r.degenerate, who, r.mesh_to_input, who, r.input_to_mesh, who,
      r.features_matched, who, r.features_near);
}

}  // namespace

int run_features_bench(bool quick, const std::vector<std::string>& given) {
  std::vector<std::string> inputs = given;
  if (inputs.empty())
    for (const char* n : {"fandisk", "anchor", "joint", "casting", "step", "rotor"})
      inputs.push_back(std::string(TREEMESH_SHARED_DIR) + "/corpus/surfaces/" + n + ".off");
  for (const auto& path : inputs) {
    const std::string name = std::filesystem::path(path).stem().string();
    Input in;
    in.s = treemesh::io::read_surface(path);
    mesh::check_closed_surface(in.s);
    {
      const mesh::SurfaceIndex index(in.s);
      mesh::FeatureParams fp;
      fp.feature_angle = kFeatureAngle;
      const mesh::SurfaceFeatures f = mesh::detect_features(in.s, index, fp);
      for (const auto& e : f.edges) {
        const auto &a = in.s.vertices[e.a], &b = in.s.vertices[e.b];
        in.features.emplace_back(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]));
      }
    }
    treemesh::Vec<3> lo = in.s.vertices.front(), hi = lo;
    for (const auto& v : in.s.vertices)
      for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], v[i]), hi[i] = std::max(hi[i], v[i]);
    in.diag = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                        (hi[2] - lo[2]) * (hi[2] - lo[2]));

    std::fprintf(stderr, "treemesh-bench: features/%s: treemesh --boundary exact\n", name.c_str());
    const Result ours = in_child(
        [&] {
          Result r;
          mesh::Mesh3dParams p;
          p.boundary = mesh::BoundaryMode::exact;
          p.features.feature_angle = kFeatureAngle;
          mesh::Mesh3dStats st;
          const double t0 = now_s();
          const TetMesh m = mesh::mesh_surface(in.s, p, &st);
          r.seconds = r.mesh_seconds = now_s() - t0;
          r.finest_side = st.finest_side;
          measure(m, in, r);
          return r;
        },
        0);
    if (ours.status != 0) throw std::runtime_error("features/" + name + ": treemesh failed");

    Polyhedron poly;
    {
      std::vector<K::Point_3> pts;
      pts.reserve(in.s.vertices.size());
      for (const auto& v : in.s.vertices) pts.emplace_back(v[0], v[1], v[2]);
      std::vector<std::array<std::size_t, 3>> tris;
      tris.reserve(in.s.triangles.size());
      for (const auto& t : in.s.triangles) tris.push_back({t[0], t[1], t[2]});
      CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(pts, tris, poly);
    }
    double s = ours.finest_side;
    int runs = 0;
    Result peer;
    PeerCriteria crit{};
    for (;;) {
      crit = PeerCriteria::from(s);
      std::fprintf(stderr, "treemesh-bench: features/%s: CGAL Mesh_3 (edge/facet size %g)\n",
                   name.c_str(), s);
      peer = in_child([&] { return run_peer(in, poly, crit); }, kPeerTimeLimit);
      ++runs;
      if (quick || runs >= 2 || peer.status != 0 || peer.tets <= 0) break;
      const double q = peer.tets / ours.tets;
      if (std::fabs(q - 1) <= kCountTolerance) break;
      s *= std::pow(q, 1 / 2.5);
    }
    std::printf(
        "{\"case\": \"features/%s\", \"input\": \"%s\", \"triangles\": %zu, "
        "\"feature_edges\": %zu, \"feature_angle\": %g, \"threads\": 1, "
        "\"ours_s\": %.6g, \"ours_finest_side\": %.9g, ",
        name.c_str(), path.c_str(), in.s.triangles.size(), in.features.size(), kFeatureAngle,
        ours.seconds, ours.finest_side);
    print_side("ours", ours);
    std::printf(
        ", \"peer\": \"CGAL Mesh_3 protected features\", \"peer_status\": \"%s\", "
        "\"peer_runs\": %d, \"peer_edge_size\": %.6g, \"peer_facet_size\": %.6g, "
        "\"peer_cell_size\": %.6g, \"peer_facet_distance\": %.6g, "
        "\"peer_facet_angle\": 25, \"peer_cell_radius_edge_ratio\": 3, ",
        status_name(peer.status).c_str(), runs, crit.edge_size, crit.facet_size, crit.cell_size,
        crit.facet_distance);
    if (peer.status == 0) {
      std::printf(
          "\"peer_s\": %.6g, \"peer_mesh_s\": %.6g, \"peer_corners\": %.0f, "
          "\"peer_feature_edges\": %.0f, \"peer_cells_flipped\": %.0f, ",
          peer.seconds, peer.mesh_seconds, peer.corners, peer.curve_edges, peer.flipped);
      print_side("peer", peer);
      std::printf(", \"ratio\": %.6g}\n", peer.seconds / ours.seconds);
    } else {
      std::printf("\"peer_s\": %.6g, \"ratio\": null}\n", peer.seconds);
    }
    std::fflush(stdout);
  }
  return 0;
}
