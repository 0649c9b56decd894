// `treemesh mesh INPUT -o OUT`: PSLG (.poly) or 2D point set -> checks -> quadtree mesher ->
// validators (conformity, respects input) -> quality -> .vtu / .msh / .node / .mesh, with a
// summary and optional JSON stats. Closed surfaces go to the 3D mesher (cmd_mesh3d.cpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_support.h"
#include "commands.h"
#include "mesh_options.h"
#include "quality_summary.h"
#include "treemesh/core/error.h"
#include "treemesh/core/threads.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/point_reader.h"
#include "treemesh/io/poly_reader.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/input_angles.h"
#include "treemesh/pslg/input_domain.h"
#include "treemesh/mesh2d/mesh2d.h"
#include "treemesh/pslg/pslg_check.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/respects_input.h"

namespace treemesh::cli {

namespace {

/// The input as a PSLG: a .poly as it is; a 2D point set (already read) inside its enlarged
/// bounding box, or inside the outline of --domain.
mesh::Pslg load_input(const MeshOptions& o, const io::PointSet* ps) {
  if (!ps) {
    if (!o.domain.empty())
      throw ParameterError("--domain is for point-set inputs; " + o.input + " is a .poly");
    return io::read_poly(o.input);
  }
  std::vector<Vec<2>> pts(ps->points.size());
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {ps->points[i][0], ps->points[i][1]};
  if (o.domain.empty()) {
    mesh::Pslg p = mesh::pslg_for_points(pts, o.margin);
    p.source = o.input;
    return p;
  }
  mesh::Pslg p = io::read_poly(o.domain);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    p.vertices.push_back(pts[i]);
    p.vertex_markers.push_back(0);
    if (!p.vertex_attributes.empty())
      p.vertex_attributes.push_back(std::vector<double>(p.vertex_attributes[0].size(), 0.0));
    p.vertex_line.push_back(0);
  }
  return p;
}

/// What one 2D run produced and measured: the mesh and its stats, the checks, the quality away
/// from the input's small angles, the outputs and the times of the stages.
struct Mesh2dRun {
  mesh::Mesh2dStats ms;
  mesh::TriMesh m;
  tree::Validation conf, resp;
  bool ok = false;  // both checks passed (or were skipped)
  mesh::QualityReport q;
  std::vector<mesh::InputWedge> wedges;  // input angles below 60 degrees
  std::size_t near_count = 0;            // triangles near them
  AngleRange away;                       // angles of the other triangles
  double smallest_wedge = 0;
  std::vector<std::array<double, 3>> cell_quality;  // min, max angle, radius ratio (.vtu)
  std::vector<std::string> outs;
  double read_s = 0, mesh_s = 0, check_s = 0, quality_s = 0, write_s = 0, total_s = 0;
};

/// Rejects the options that are not for 2D inputs, and unusable outputs.
void check_mesh2d_options(const MeshOptions& o) {
  if (o.points_as_vertices)
    throw ParameterError("--points-as-vertices is for 3D point sets (2D points are always vertices)");
  if (o.smooth) throw ParameterError("--smooth is for 3D meshes");
  if (!o.boundary.empty() || !o.feature_edges.empty())
    throw ParameterError("--boundary and --feature-edges are for 3D surfaces (2D keeps its input "
                         "exactly)");
  check_outputs(o, 2);
}

/// The quadtree mesher on the PSLG.
void mesh_input(const MeshOptions& o, const mesh::Pslg& pslg, Progress& progress, Mesh2dRun& r) {
  mesh::Mesh2dParams params;
  params.max_size = o.max_size;
  params.min_angle = o.min_angle;
  params.convex_hull = o.convex_hull;
  params.progress = progress.callback();
  Stopwatch sw_mesh;
  r.m = mesh::mesh_pslg(pslg, params, &r.ms);
  r.mesh_s = sw_mesh.seconds();
  progress.done();
}

/// The validators (unless --no-check): is_conforming, then respects_input.
void check_mesh(const MeshOptions& o, const mesh::Pslg& pslg, Mesh2dRun& r) {
  if (!o.no_check) {
    Stopwatch sw;
    r.conf = mesh::is_conforming(r.m);
    if (r.conf.ok) r.resp = mesh::respects_input(r.m, pslg);
    r.check_s = sw.seconds();
  }
  r.ok = r.conf.ok && r.resp.ok;
}

/// Quality, overall and away from the input's small angles (input_angles.h).
void measure_quality(const MeshOptions& o, const mesh::Pslg& pslg, Mesh2dRun& r) {
  Stopwatch sw_q;
  // With -c the hull edges are segments to the mesher (mesh2d.cpp), so their corners count.
  const mesh::Pslg hulled = o.convex_hull ? mesh::close_with_convex_hull(pslg) : mesh::Pslg{};
  const mesh::Pslg& features = o.convex_hull ? hulled : pslg;
  const mesh::InputDomain domain(features, o.convex_hull);
  r.wedges = mesh::small_input_wedges(features, domain, 60.0);
  const auto& wedges = r.wedges;
  const auto near = mesh::near_small_wedges(r.m, features, wedges);
  // One pass over the cells' qualities: the report's callback sees them in cell order; it also
  // keeps the per-cell values the .vtu writes.
  const bool keep = o.order == 1 && ends_with(o.output, ".vtu");
  if (keep) r.cell_quality.resize(r.m.cells.size());
  r.q = mesh::quality_report<2>(r.m, {}, [&](std::size_t c, const mesh::CellQuality& q) {
    if (keep) r.cell_quality[c] = {q.min_angle, q.max_angle, q.radius_ratio};
    if (near[c])
      ++r.near_count;
    else
      r.away.add(q.min_angle, q.max_angle);
  });
  if (!wedges.empty())
    r.smallest_wedge = std::min_element(wedges.begin(), wedges.end(), [](auto& a, auto& b) {
                         return a.angle < b.angle;
                       })->angle;
  r.quality_s = sw_q.seconds();
}

/// The mesh files, when the mesh passed its checks; then the total time.
void write_outputs(const MeshOptions& o, Mesh2dRun& r) {
  Stopwatch sw_write;
  if (r.ok) {
    r.outs = write_mesh_output(r.m, o, nullptr, nullptr,
                               r.cell_quality.empty() ? nullptr : &r.cell_quality);
  }
  r.write_s = sw_write.seconds();
  r.total_s = r.read_s + r.mesh_s + r.check_s + r.quality_s + r.write_s;
}

/// The --stats JSON of the run.
Json stats_json(const MeshOptions& o, const mesh::Pslg& pslg, const Mesh2dRun& r) {
  const auto& ms = r.ms;
  const auto& m = r.m;
  Json sec;
  sec.add("read", r.read_s)
      .add("refine", ms.refine_s)
      .add("strip", ms.strip_s)
      .add("assemble", ms.assemble_s)
      .add("mesh", r.mesh_s)
      .add("check", r.check_s)
      .add("quality", r.quality_s)
      .add("write", r.write_s)
      .add("total", r.total_s);
  Json in;
  in.add("vertices", pslg.vertices.size())
      .add("segments", pslg.segments.size())
      .add("holes", pslg.holes.size())
      .add("regions", pslg.regions.size());
  Json small;
  small.add("count", r.wedges.size())
      .add("smallest", r.smallest_wedge)
      .add("triangles_near", r.near_count)
      .add("min_angle_elsewhere", r.away.min_or_zero())
      .add("max_angle_elsewhere", r.away.max);
  Json j;
  j.add("command", "mesh")
      .add("input", o.input)
      .add("dim", 2)
      .add("input_pslg", in)
      .add("max_size", o.max_size)
      .add("min_angle_target", o.min_angle)
      .add("exact", ms.exact)
      .add("leaves", ms.leaves)
      .add("depth", ms.depth)
      .add("kept_leaves", ms.kept_leaves)
      .add("template_triangles", ms.template_triangles)
      .add("strip_triangles", ms.strip_triangles)
      .add("rounds", ms.rounds)
      .add("dropped_leaves", ms.dropped_leaves)
      .add("vertices", m.vertices.size())
      .add("triangles", m.cells.size())
      .add("boundary_edges", m.boundary.size())
      .add("checked", !o.no_check)
      .add("is_conforming", r.conf.ok)
      .add("respects_input", r.resp.ok)
      .add("quality", quality_json(r.q))
      .add("small_input_angles", small);
  if (!r.conf.ok) j.add("is_conforming_message", r.conf.message);
  if (!r.resp.ok) j.add("respects_input_message", r.resp.message);
  j.add("outputs", r.outs).add("seconds", sec);
  return j;
}

/// Writes the --stats file; when it cannot be written the mesh files go too.
void write_stats(const MeshOptions& o, const mesh::Pslg& pslg, const Mesh2dRun& r) {
  const Json j = stats_json(o, pslg, r);
  try {
    write_text_file(o.stats, j.str() + "\n");
  } catch (...) {
    for (const auto& f : r.outs) std::remove(f.c_str());  // all or nothing: no mesh without stats
    throw;
  }
}

/// The summary on stdout.
void print_summary(const MeshOptions& o, const mesh::Pslg& pslg, const Mesh2dRun& r) {
  const auto& ms = r.ms;
  const auto& m = r.m;
  std::printf("treemesh mesh: %s (2D, %zu vertices, %zu segments, %zu holes, %zu regions)\n",
              o.input.c_str(), pslg.vertices.size(), pslg.segments.size(), pslg.holes.size(),
              pslg.regions.size());
  std::printf("  %-8s %8.3f s  %zu leaves, depth %d, %zu kept (%zu template triangles)\n", "tree",
              ms.refine_s, ms.leaves, ms.depth, ms.kept_leaves, ms.template_triangles);
  if (ms.exact)
    std::printf("  %-8s %8s    octilinear integer input: de Berg templates only (exact)\n", "exact",
                "");
  else
    std::printf("  %-8s %8.3f s  %zu triangles, %d round(s), %zu leaves dropped\n", "strip",
                ms.strip_s, ms.strip_triangles, ms.rounds, ms.dropped_leaves);
  std::printf("  %-8s %8s    %zu vertices, %zu triangles, %zu boundary edges\n", "mesh", "",
              m.vertices.size(), m.cells.size(), m.boundary.size());
  if (!o.no_check)
    std::printf("  %-8s %8.3f s  is_conforming %s, respects_input %s\n", "checks", r.check_s,
                r.conf.ok ? "ok" : "FAILED", r.conf.ok ? (r.resp.ok ? "ok" : "FAILED") : "-");
  print_quality(r.q);
  if (!r.wedges.empty()) {
    std::printf("  %zu input angle(s) below 60 deg (smallest %.2f); %zu triangles near them;",
                r.wedges.size(), r.smallest_wedge, r.near_count);
    if (r.away.cells)
      std::printf(" elsewhere min %.2f, max %.2f deg\n", r.away.min, r.away.max);
    else
      std::printf(" none elsewhere\n");
  }
  if (r.ok) {
    std::printf("  %-8s %8.3f s ", "output", r.write_s);
    for (const auto& f : r.outs) std::printf(" %s", f.c_str());
    const std::string hint = open_hint(o);
    std::printf("\n  total %.3f s.%s%s\n", r.total_s, hint.empty() ? "" : " ", hint.c_str());
  }
}

int run_mesh_here(const MeshOptions& o) {
  if (is_surface_file(o.input)) return run_mesh3d(o, nullptr, 0);
  Stopwatch sw_read;
  std::optional<io::PointSet> points;
  if (!ends_with(o.input, ".poly")) {
    points = io::read_points(o.input);
    if (points->dim == 3) return run_mesh3d(o, &*points, sw_read.seconds());
  }
  check_mesh2d_options(o);
  Progress progress(o.quiet);
  const mesh::Pslg pslg = load_input(o, points ? &*points : nullptr);
  mesh::check_pslg(pslg);
  Mesh2dRun r;
  r.read_s = sw_read.seconds();
  mesh_input(o, pslg, progress, r);
  check_mesh(o, pslg, r);
  measure_quality(o, pslg, r);
  write_outputs(o, r);
  // The stats before the summary: when they cannot be written the mesh files go too, and the
  // summary must not have named them.
  if (!o.stats.empty()) write_stats(o, pslg, r);
  if (!o.quiet) print_summary(o, pslg, r);
  if (!r.ok) {
    std::cerr << "treemesh: internal check failed (no output written): "
              << (r.conf.ok ? r.resp.message : r.conf.message) << "\n";
    return kCheckFailed;
  }
  return kOk;
}

/// The whole command with at most --threads threads in its parallel stages (core/threads.h).
int run_mesh(const MeshOptions& o) {
  int rc = kOk;
  with_threads(o.threads, [&] { rc = run_mesh_here(o); });
  return rc;
}

}  // namespace

std::function<int()> add_mesh_command(CLI::App& app) {
  auto o = std::make_shared<MeshOptions>();
  CLI::App* c = app.add_subcommand(
      "mesh", "Mesh a PSLG (.poly) or 2D point set (quadtree), or a closed surface or 3D point set "
              "(octree + isosurface stuffing)");
  c->add_option("INPUT", o->input,
                "Triangle .poly, 2D or 3D points (.node .xyz .txt .csv .ply), or a closed surface "
                "(.off .obj .stl .ply)")
      ->required();
  c->add_option("-o,--output", o->output,
                "output mesh: .vtu (+ OUT_boundary.vtu, OUT.pvd), .msh (Gmsh 4.1), .node (+ .ele .edge), "
                ".mesh (Medit)")
      ->required();
  c->add_option("-s,--max-size", o->max_size,
                "largest cell side / edge length, model units (0: no bound)")
      ->capture_default_str()->check(number_in(0.0, HUGE_VAL));
  c->add_option("-a,--min-angle", o->min_angle,
                "angle target of the Delaunay refinement near the input, degrees (0, 35)")
      ->capture_default_str()->check(number_in(1.0, 34.9));
  c->add_option("--margin", o->margin,
                "point sets: grow the bounding box by this fraction of its larger side (the domain)")
      ->capture_default_str()->check(number_in(1e-6, 100.0));
  c->add_option("--domain", o->domain,
                "point sets: mesh inside this outline instead (2D: a .poly; 3D: a closed surface)");
  c->add_flag("--points-as-vertices", o->points_as_vertices,
              "3D point sets: make every point inside the domain a mesh vertex (TetGen meshes a "
              "cavity around the points; its quality is reported)");
  c->add_flag("--smooth", o->smooth,
              "3D: optimise vertex positions afterwards (the smallest dihedral only rises, the "
              "largest never; boundary vertices stay on the surface)");
  c->add_option("--boundary", o->boundary,
                "3D: exact (corners, feature curves and boundary groups kept; the default when "
                "the input has boundary groups or --feature-edges; docs/mesh3d.md) or smooth "
                "(the default otherwise: creases rounded within a cell, the proven range "
                "everywhere)")
      ->check(CLI::IsMember({"smooth", "exact"}));
  c->add_option("--feature-angle", o->feature_angle,
                "3D exact: an edge whose normals turn by more than this is a crease, degrees "
                "(0: only group borders and --feature-edges)")
      ->capture_default_str()->check(number_in(0.0, 179.0));
  c->add_option("--feature-edges", o->feature_edges,
                "3D exact: file of extra feature edges, two 0-based surface vertex indices a line");
  c->add_option("--cavity-tetgen", o->cavity_tetgen,
                "3D, --points-as-vertices: TetGen switches for the cavity ('Y' is added)")
      ->capture_default_str();
  c->add_option("--min-size", o->min_size,
                "3D: finest cell side near the surface, model units (0: bounding box / 32)")
      ->capture_default_str()->check(number_in(0.0, HUGE_VAL));
  c->add_option("--thin-levels", o->thin_levels,
                "3D: refine up to this many levels below the finest where the surface comes "
                "closer to itself than two cells (thin walls, narrow gaps), to two cells across")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  c->add_option("--max-deviation", o->max_deviation,
                "3D, with --thin-levels: also refine where the surface near a cell deviates from "
                "flat by more than this fraction of the cell's side (fillets, soft creases; "
                "0: off; 0.3 is measured in docs/mesh3d.md)")
      ->capture_default_str()
      ->check(number_in(0.0, 100.0));
  c->add_flag("--close-features", o->close_features,
              "3D exact, with --thin-levels: also refine where feature curves come closer to "
              "each other than two cells");
  c->add_option("--retry-levels", o->retry_levels,
                "3D exact, without --thin-levels: where a corner or curve is missed, mesh again "
                "with --thin-levels N --close-features and keep the run that misses fewer (0: no "
                "second run)")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  c->add_option("--release-rounds", o->release_rounds,
                "3D exact: where a tet stays outside the stuffing preset's proven dihedral range, "
                "release a corner or curve vertex of it (the feature counts as missed) and "
                "optimise again, up to N times (0: keep every matched feature)")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  c->add_option("--preset", o->preset, "3D: stuffing parameters (docs/mesh3d.md)")
      ->capture_default_str()
      ->check(CLI::IsMember({"min_dihedral_safe", "max_dihedral_safe", "min_dihedral_unsafe",
                             "max_dihedral_unsafe"}));
  c->add_flag("-c,--convex-hull", o->convex_hull,
              "mesh the convex hull of the input (Triangle's -c), not the enclosed domain");
  c->add_option("--stats", o->stats, "write the summary as JSON to this file");
  c->add_option("--order", o->order,
                 "1: linear cells; 2: 6-node triangles / 10-node tets (.vtu, .msh; 2D also .node)")
      ->capture_default_str()->check(CLI::IsMember({1, 2}));
  c->add_option("--threads", o->threads,
                "threads of the parallel stages (0: all cores); the output is the same for every "
                "count")
      ->default_str("0")->check(number_in(0, 1024));
  c->add_flag("-q,--quiet", o->quiet, "no summary and no progress");
  c->add_flag("--no-check", o->no_check, "skip the validators is_conforming / respects_input");
  c->add_flag("--compress", o->compress,
              ".vtu: zlib-compressed appended data (default: raw binary)");
  c->add_flag("--msh-ascii", o->msh_ascii, ".msh: ASCII MSH 4.1 (default: binary MSH 4.1)");
  c->add_option("--max-tets", o->max_tets,
                "3D: refuse (exit 3) when the mesh would have more tets, estimated from the "
                "octree before the lattice is built (0: no limit)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(0), std::size_t(1) << 62));
  c->add_option("--max-memory", o->max_memory,
                "3D: refuse (exit 3) when the run is estimated to need more memory; BYTES with "
                "K/M/G/T, or none (default: 80% of physical memory)")
      ->check(byte_count());
  return [o]() { return run_mesh(*o); };
}

}  // namespace treemesh::cli
