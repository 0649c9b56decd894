// `treemesh mesh SURFACE -o OUT`: closed triangle surface -> checks -> octree band refinement ->
// face+edge balance -> graded BCC lattice -> isosurface stuffing -> is_conforming -> quality ->
// .vtu / .msh / .node / .mesh, with a summary and optional JSON stats (docs/mesh3d.md).
// `treemesh mesh POINTS -o OUT` (3D points): the same inside the enlarged bounding box (or
// --domain SURFACE), the octree also refined around the points; --points-as-vertices inserts
// them (mesh3d_points.h).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "cli_support.h"
#include "mesh_options.h"
#include "quality_summary.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/exact_boundary.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"
#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/threads.h"
#include "treemesh/geometry/surface_edges.h"
#include "treemesh/io/feature_edge_reader.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/boundary_choice.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/mesh3d/mesh3d_points.h"
#include "treemesh/peers/tetgen_peer.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"

namespace treemesh::cli {

namespace {
stuffing::Preset preset_named(const std::string& name) {
  for (const auto& p : {stuffing::kMinDihedralSafe, stuffing::kMaxDihedralSafe,
                        stuffing::kMinDihedralUnsafe, stuffing::kMaxDihedralUnsafe})
    if (name == p.name) return p;
  throw ParameterError("unknown --preset '" + name + "'");
}

/// What one 3D run produced and measured: the domain surface, the mesh and its stats, the
/// checks, the outputs and the times of the stages (the summary and the --stats JSON read it).
struct Mesh3dRun {
  mesh::TriangleSurface s;
  mesh::Mesh3dParams params;
  mesh::Mesh3dStats ms;
  mesh::PointMesh3dStats ps;
  mesh::TetMesh m;
  tree::Validation conf;
  mesh::QualityReport q;
  mesh::SurfaceDistance fid;
  AngleRange tmpl, cavity;  // dihedral angles of the template tets and of the cavity tets
  bool in_range = false;    // the template tets within the preset's proven range
  fem::CurvedBoundaryStats curved;
  bool exact = false;                  // --boundary exact, or chosen by default (below)
  std::size_t group_borders = 0;       // without --boundary: edges between boundary groups
  bool exact_by_default = false;       // no --boundary: exact by the input's default
  mesh::BoundaryChoice choice;         // no --boundary: the default's measures
  std::string boundary_reason;         // no --boundary: why the default is what it is
  mesh::ExactBoundaryReport contract;  // exact: the contract's validator (unless --no-check)
  AngleRange far, band;  // exact: tets away from every moved vertex, and the feature band
  std::vector<std::string> outs;
  std::vector<std::array<double, 3>> cell_quality;  // min, max dihedral, radius ratio (.vtu)
  // .vtu CellData "proven": 1 where the preset's proof covers the tet (a stuffing tet away from
  // the feature and refined bands, not a cavity tet), 0 elsewhere.
  std::vector<std::int32_t> proven;
  double read_s = 0, mesh_s = 0, check_s = 0, quality_s = 0, fidelity_s = 0, write_s = 0;
  double total_s = 0;
};

/// Rejects the options that are not for this input, and unusable outputs.
void check_mesh3d_options(const MeshOptions& o, const io::PointSet* points) {
  if (!points && !o.domain.empty()) throw ParameterError("--domain is for point sets");
  if (!points && o.points_as_vertices)
    throw ParameterError("--points-as-vertices is for 3D point sets");
  if (o.convex_hull) throw ParameterError("--convex-hull is for 2D inputs");
  if (points && o.boundary == "exact" && o.domain.empty())
    throw ParameterError("--boundary exact needs a surface (a point set's box is already exact)");
  if (!o.feature_edges.empty() && o.boundary == "smooth")
    throw ParameterError("--feature-edges is for --boundary exact");
  if (!o.feature_edges.empty() && points && o.domain.empty())
    throw ParameterError("--feature-edges needs a surface (--domain for a point set)");
  if (o.max_deviation > 0 && o.thin_levels == 0)
    throw ParameterError(
        "--max-deviation refines below the finest level: it needs --thin-levels N");
  if (o.close_features && (o.thin_levels == 0 || o.boundary == "smooth"))
    throw ParameterError("--close-features needs --thin-levels N and --boundary exact");
  check_outputs(o, 3);
}

/// The boundary mode: --boundary as given; without it the library's default for the surface
/// (boundary_choice.h): exact when it has borders between boundary groups or --feature-edges
/// lists curves (the input asks for them to be kept), or feature curves spaced like a designed
/// part's (a corner every 4 cells of crease or fewer); smooth on a scan's noise creases.
void choose_boundary(const MeshOptions& o, const io::PointSet* points, Mesh3dRun& r) {
  const bool surface = !points || !o.domain.empty();
  if (!o.boundary.empty()) {
    r.exact = o.boundary == "exact";
  } else if (surface && !o.feature_edges.empty()) {
    r.exact = r.exact_by_default = true;
    r.boundary_reason = "feature edges listed by --feature-edges";
  } else if (surface) {
    mesh::FeatureParams fp;
    fp.feature_angle = o.feature_angle;
    r.choice = mesh::default_boundary(r.s, fp, mesh::first_finest_side(r.s, o.min_size));
    r.group_borders = r.choice.group_border_edges;
    r.exact = r.exact_by_default = r.choice.mode == mesh::BoundaryMode::exact;
    r.boundary_reason = r.choice.reason;
  }
  if (o.close_features && !r.exact)
    throw ParameterError("--close-features needs --boundary exact (the default boundary of " +
                         o.input + " is smooth: " + r.boundary_reason + ")");
}

/// The surface: the input, or the domain of the point set (--domain, or the enlarged box).
mesh::TriangleSurface domain_surface(const MeshOptions& o, const io::PointSet* points) {
  mesh::TriangleSurface s;
  if (!points || !o.domain.empty()) {
    s = io::read_surface(points ? o.domain : o.input);
    mesh::check_closed_surface(s);
  } else {
    s = mesh::enlarged_box_surface(points->points, o.margin);
  }
  return s;
}

/// The mesher on the surface (a point set: mesh_points, with TetGen for the cavity).
void mesh_domain(const MeshOptions& o, const io::PointSet* points, Progress& progress,
                 Mesh3dRun& r) {
  mesh::Mesh3dParams& params = r.params;
  params.min_size = o.min_size;
  params.max_size = o.max_size;
  params.thin_levels = o.thin_levels;
  params.max_deviation = o.max_deviation;
  params.close_features = o.close_features;
  params.retry_levels = o.retry_levels;
  params.stuffing.preset = preset_named(o.preset);
  params.progress = progress.callback();
  params.smooth = o.smooth;
  params.limits.max_tets = o.max_tets;
  if (!o.max_memory.empty()) params.limits.max_memory = *parse_byte_count(o.max_memory);
  params.threads = o.threads;  // also the enclosing with_threads (run_mesh)
  if (r.exact) {
    params.boundary = mesh::BoundaryMode::exact;
    params.features.feature_angle = o.feature_angle;
    params.matching.release_rounds = o.release_rounds;
    if (!o.feature_edges.empty()) params.features.user_edges = io::read_feature_edges(o.feature_edges);
  }
  Stopwatch sw_mesh;
  if (points) {
    mesh::PointMesh3dParams pp;
    pp.mesh = params;
    pp.points_as_vertices = o.points_as_vertices;
    pp.vertices.cavity_mesher = peers::tetgen_cavity_mesher(o.cavity_tetgen);
    r.m = mesh::mesh_points(points->points, &r.s, pp, &r.ps);
    r.ms = r.ps.mesh;
  } else {
    r.m = mesh::mesh_surface(r.s, params, &r.ms);
  }
  r.mesh_s = sw_mesh.seconds();
  progress.done();
}

/// Exact mode: the angle target of issue 11 for this input (docs/mesh3d.md): every tet within
/// 18 / 150 degrees, the floor a third of the sharpest convex crease where that is below 45.
struct AngleTarget {
  double min = 18, max = 150;
  bool by_crease = false;  ///< the floor is a third of the sharpest convex crease
};
AngleTarget angle_target(const mesh::Mesh3dStats& ms) {
  AngleTarget t;
  if (ms.sharpest_convex_crease < 45) t.min = ms.sharpest_convex_crease / 3, t.by_crease = true;
  return t;
}
bool target_held(const AngleTarget& t, const mesh::QualityReport& q) {
  return q.min_angle >= t.min - 1e-9 && q.max_angle <= t.max + 1e-9;
}

/// Exact mode: the vertices the matching moved; the tets around them are the feature band.
/// With local refinement also the refined band's vertices (Mesh3dStats::refined_vertices).
std::vector<char> moved_vertices(const mesh::TetMesh& m, const Mesh3dRun& r) {
  const bool bands = r.exact || !r.ms.refined_vertices.empty();
  std::vector<char> moved(bands ? m.vertices.size() : 0, 0);
  // (Ids of the mesher's numbering; a stage after it that renumbers, --points-as-vertices,
  // runs on the box of a point set, which has neither band.)
  for (auto v : r.ms.matching.moved)
    if (v < moved.size()) moved[v] = 1;
  for (auto v : r.ms.refined_vertices)
    if (v < moved.size()) moved[v] = 1;
  return moved;
}

/// Exact mode: the contract's validator (check/exact_boundary.h) at 1e-12 of the diagonal.
void check_contract(Progress& progress, Mesh3dRun& r) {
  progress.stage("contract", "corners, feature curves, groups");
  Stopwatch sw;
  const mesh::SurfaceIndex index(r.s);
  const mesh::SurfaceFeatures f = mesh::detect_features(r.s, index, r.params.features);
  const Box<3> bb = index.bbox();
  double diag = 0;
  for (int k = 0; k < 3; ++k) diag += (bb.hi[k] - bb.lo[k]) * (bb.hi[k] - bb.lo[k]);
  r.contract = mesh::check_exact_boundary(r.m, r.s, index, f, 1e-12 * std::sqrt(diag));
  r.check_s += sw.seconds();
}

/// The CLI's stages on the mesh: is_conforming (unless --no-check) beside the fidelity (both only
/// read the mesh: concurrently when there is a thread to spare, so their seconds overlap), then
/// the quality report with the dihedral ranges of the template and cavity tets, then the exact
/// contract.
void evaluate_mesh(const MeshOptions& o, Progress& progress, Mesh3dRun& r) {
  const mesh::TetMesh& m = r.m;
  // With --points-as-vertices TetGen's cavity tets come last (point_vertices.h): the template
  // tets keep the proven range, the cavity tets are reported apart.
  const std::size_t n_template = m.cells.size() - r.ps.vertices.strip_tets;
  const std::string tets_text = std::to_string(m.cells.size()) + " tets";
  progress.stage(o.no_check ? "fidelity" : "checks",
                 (o.no_check ? std::string() : "is_conforming on " + tets_text + ", ") +
                     "fidelity on " + std::to_string(m.boundary.size()) + " boundary triangles");
  auto check = [&] {
    if (o.no_check) return;
    Stopwatch sw;
    r.conf = mesh::is_conforming(m);
    r.check_s = sw.seconds();
  };
  // Fidelity beside the check (quality after it: its per-cell arrays would add to the check's
  // facet table in the peak memory).
  auto fidelity = [&] {
    Stopwatch sw_fid;
    r.fid = mesh::boundary_distance(m, r.s);
    r.fidelity_s = sw_fid.seconds();
  };
  treemesh::concurrently(check, fidelity);
  progress.stage("quality", tets_text);
  // One pass: the report, the dihedral ranges of the populations (template / cavity; exact:
  // feature band / far) and the per-cell values the .vtu writes.
  Stopwatch sw_q;
  const std::vector<char> moved = moved_vertices(m, r);
  const bool keep = o.order == 1 && ends_with(o.output, ".vtu");
  if (keep) r.cell_quality.resize(m.cells.size()), r.proven.assign(m.cells.size(), 0);
  r.q = mesh::quality_report(m, {}, [&](std::size_t c, const mesh::CellQuality& q) {
    if (keep) r.cell_quality[c] = {q.min_angle, q.max_angle, q.radius_ratio};
    (c < n_template ? r.tmpl : r.cavity).add(q.min_angle, q.max_angle);
    bool in_band = false;
    if (!moved.empty()) {
      for (auto v : m.cells[c]) in_band = in_band || moved[v];
      (in_band ? r.band : r.far).add(q.min_angle, q.max_angle);
    }
    if (keep) r.proven[c] = c < n_template && !in_band;
  });
  r.quality_s = sw_q.seconds();
  const auto& pre = r.params.stuffing.preset;
  const AngleRange& proven = moved.empty() ? r.tmpl : r.far;
  r.in_range = proven.min >= pre.min_dihedral - 1e-9 && proven.max <= pre.max_dihedral + 1e-9;
  if (r.exact && !o.no_check) check_contract(progress, r);
}

/// The mesh files, when the mesh passed its checks; then the total time.
void write_outputs(const MeshOptions& o, Progress& progress, Mesh3dRun& r) {
  Stopwatch sw_write;
  if (r.conf.ok) {
    progress.stage("output", o.output);
    std::vector<io::VtuIntArray> arrays;
    if (!r.proven.empty()) arrays.push_back({"proven", false, &r.proven, nullptr});
    r.outs = write_mesh_output(r.m, o, &r.s, &r.curved,
                               r.cell_quality.empty() ? nullptr : &r.cell_quality, &arrays);
  }
  r.write_s = sw_write.seconds();
  progress.done();
}

/// The "seconds" object of the stats: each stage's time.
Json seconds_json(const Mesh3dRun& r) {
  const auto& ms = r.ms;
  Json sec;
  sec.add("read", r.read_s)
      .add("refine", ms.refine_s)
      .add("lattice", ms.lattice_s)
      .add("stuffing", ms.stuffing_s)
      .add("repair", ms.repair_s)
      .add("tags", ms.tags_s)
      .add("mesh", r.mesh_s)
      .add("check", r.check_s)
      .add("quality", r.quality_s)
      .add("fidelity", r.fidelity_s)
      .add("write", r.write_s)
      .add("total", r.total_s);
  return sec;
}

/// The "stuffing" object of the stats: lattice and cut counts.
Json stuffing_json(const Mesh3dRun& r) {
  const auto& ss = r.ms.stuffing;
  Json stuff;
  stuff.add("lattice_vertices", ss.lattice_vertices)
      .add("lattice_tets", ss.lattice_tets)
      .add("cut_points", ss.cut_points)
      .add("warped", ss.warped)
      .add("kept_whole", ss.kept_whole)
      .add("stencil_tets", ss.stencil_tets)
      .add("quadruple_zero_discarded", ss.quadruple_zero_discarded)
      .add("inverted_bcc", ss.inverted_bcc)
      .add("graded_cut_tets", ss.graded_cut_tets)
      .add("steiner_points", ss.steiner_points)
      .add("warps_refused", ss.warps_refused)
      .add("warp_rounds", ss.warp_rounds);
  return stuff;
}

/// The "smoothing" object of the stats (--smooth).
Json smoothing_json(const Mesh3dRun& r) {
  const auto& sm = r.ms.smooth;
  Json sj;
  sj.add("min_dihedral_before", sm.min_dihedral_before)
      .add("min_dihedral_after", sm.min_dihedral_after)
      .add("max_dihedral_before", sm.max_dihedral_before)
      .add("max_dihedral_after", sm.max_dihedral_after)
      .add("moved", sm.moved)
      .add("boundary_moved", sm.boundary_moved)
      .add("fixed_vertices", sm.fixed_vertices)
      .add("max_surface_distance", sm.max_surface_distance)
      .add("flips_23", r.ms.flips.flips23)
      .add("edge_removals", r.ms.flips.edge_removals)
      .add("flip_seconds", r.ms.flips.seconds)
      .add("seconds", sm.seconds);
  return sj;
}

/// The "point_set" object of the stats (a point-set input).
Json point_set_json(const MeshOptions& o, const io::PointSet& points, const Mesh3dRun& r) {
  const auto& pv = r.ps.vertices;
  Json pj;
  pj.add("domain", o.domain.empty() ? std::string("enlarged bounding box") : o.domain)
      .add("margin", o.margin)
      .add("points", points.points.size())
      .add("point_splits", r.ms.point_splits)
      .add("points_as_vertices", o.points_as_vertices);
  if (o.points_as_vertices)
    pj.add("duplicates", pv.duplicates)
        .add("outside", pv.outside)
        .add("inserted", pv.inserted)
        .add("cavity_tets", pv.cavity_tets)
        .add("cavity_components", pv.cavity_components)
        .add("cavity_boundary_triangles", pv.cavity_boundary_triangles)
        .add("cavity_mesh_tets", pv.strip_tets)
        .add("steiner_points", pv.steiner_points)
        .add("template_min_dihedral", r.tmpl.min_or_zero())
        .add("template_max_dihedral", r.tmpl.max)
        .add("cavity_min_dihedral", r.cavity.min_or_zero())
        .add("cavity_max_dihedral", r.cavity.max)
        .add("seconds", r.ps.vertices_s);
  return pj;
}

/// The "curved_boundary" object of the stats (--order 2).
Json curved_json(const Mesh3dRun& r) {
  const auto& curved = r.curved;
  Json cj;
  cj.add("boundary_midpoints", curved.boundary_midpoints)
      .add("moved", curved.moved)
      .add("kept_straight", curved.kept_straight)
      .add("max_shift", curved.max_shift)
      .add("min_relative_jacobian", curved.min_jacobian);
  return cj;
}

/// The "exact_boundary" object of the stats (--boundary exact).
Json exact_json(const MeshOptions& o, const Mesh3dRun& r) {
  const auto& ms = r.ms;
  const auto& fm = ms.matching;
  std::vector<std::string> problems;
  for (const auto& p : fm.problems) problems.push_back(p.what + " at " + to_string<3>(p.where));
  Json j;
  j.add("feature_angle", o.feature_angle)
      .add("feature_edges", ms.feature_edges)
      .add("corners", fm.corners)
      .add("corners_matched", fm.corners_matched)
      .add("curves", fm.curves)
      .add("curves_matched", fm.curves_matched)
      .add("patches", fm.patches)
      .add("sharpest_convex_crease", ms.sharpest_convex_crease)
      .add("refused_moves", fm.refused_moves)
      .add("curve_detours", fm.curve_detours)
      .add("chords_over", ms.chords.chords_over)
      .add("chord_splits", ms.chords.splits)
      .add("chord_snaps", ms.chords.snaps)
      .add("retry", Json()
                        .add("tried", ms.retry.tried)
                        .add("kept", ms.retry.kept)
                        .add("missed_first", ms.retry.missed_first)
                        .add("missed_refined", ms.retry.missed_refined)
                        .add("refused", ms.retry.refused)
                        .add("seconds", ms.retry.seconds))
      .add("chord_splits_refused", ms.chords.refused)
      .add("released", Json()
                           .add("corners", ms.release.corners)
                           .add("curve_vertices", ms.release.curve_vertices)
                           .add("curves", ms.release.curves)
                           .add("kept", ms.release.kept)
                           .add("rounds", ms.release.rounds))
      .add("straddling_vertices", fm.straddling_vertices)
      .add("max_move", fm.max_move)
      .add("problem_count", fm.problem_count)
      .add("problems", problems)
      .add("far_min_dihedral", r.far.min_or_zero())
      .add("far_max_dihedral", r.far.max)
      .add("band_min_dihedral", r.band.min_or_zero())
      .add("band_max_dihedral", r.band.max)
      .add("target_min_dihedral", angle_target(ms).min)
      .add("target_max_dihedral", angle_target(ms).max)
      .add("target_by_crease", angle_target(ms).by_crease)
      .add("target_held", target_held(angle_target(ms), r.q))
      .add("flips_23", ms.flips.flips23)
      .add("edge_removals", ms.flips.edge_removals)
      .add("boundary_edge_removals", ms.flips.boundary_edge_removals)
      .add("bent_boundary_edge_removals", ms.flips.bent_boundary_edge_removals)
      .add("flip_bad_before", ms.flips.bad_before)
      .add("flip_bad_after", ms.flips.bad_after)
      .add("flip_seconds", ms.flips.seconds)
      .add("smooth_seconds", ms.smooth.seconds)
      .add("smooth_visits", ms.smooth.visited)
      .add("smooth_moves", ms.smooth.moves + ms.smooth.max_moves)
      .add("band_part_tets", ms.band_part.tets)
      .add("band_part_rings", ms.band_part.rings)
      .add("band_part_runs", ms.band_part.runs)
      .add("seconds", fm.seconds);
  if (!o.no_check)
    j.add("contract_ok", r.contract.ok)
        .add("contract_corners_missing", r.contract.corners_missing)
        .add("contract_curves_broken", r.contract.curves_broken)
        .add("contract_vertices_off_surface", r.contract.vertices_off_surface)
        .add("contract_triangles_off_group", r.contract.triangles_off_group)
        .add("contract_first_problem", r.contract.first_problem);
  return j;
}

/// The --stats JSON of the run.
Json stats_json(const MeshOptions& o, const io::PointSet* points, const Mesh3dRun& r) {
  const auto& ms = r.ms;
  const auto& m = r.m;
  const auto& pre = r.params.stuffing.preset;
  Json in;
  in.add("vertices", r.s.vertices.size()).add("triangles", r.s.triangles.size());
  if (points) in.add("points", points->points.size());
  Json j;
  j.add("command", "mesh")
      .add("input", o.input)
      .add("dim", 3)
      .add("input_surface", in)
      .add("preset", pre.name)
      .add("proven_min_dihedral", pre.min_dihedral)
      .add("proven_max_dihedral", pre.max_dihedral)
      .add("min_size", o.min_size)
      .add("max_size", o.max_size)
      .add("finest_side", ms.finest_side)
      .add("leaves", ms.leaves)
      .add("depth", ms.depth)
      .add("refinements", ms.refinements)
      .add("thin", Json()
                       .add("levels", ms.thin_levels)
                       .add("triangles", ms.thin_triangles)
                       .add("pieces", ms.thin_pieces)
                       .add("thinnest", ms.thin_triangles + ms.thin_pieces ? ms.thinnest : 0.0)
                       .add("thinnest_at", to_string<3>(ms.thinnest_at))
                       .add("splits", ms.thin_splits)
                       .add("max_deviation", o.max_deviation)
                       .add("deviation_splits", ms.deviation_splits)
                       .add("close_feature_pieces", ms.close_feature_pieces)
                       .add("closest_features", ms.close_feature_pieces ? ms.closest_features : 0.0)
                       .add("closest_features_at", to_string<3>(ms.closest_features_at))
                       .add("smallest_side", ms.smallest_side)
                       .add("refined_vertices", ms.refined_vertices.size())
                       .add("refined_smooth_moved", ms.refined_smooth.moved)
                       .add("find_seconds", ms.thin_s)
                       .add("smooth_seconds", ms.refined_smooth.seconds)
                       .add("band_tets", r.band.cells)
                       .add("band_min_dihedral", r.band.min_or_zero())
                       .add("band_max_dihedral", r.band.max)
                       .add("far_min_dihedral", r.far.min_or_zero())
                       .add("far_max_dihedral", r.far.max))
      .add("estimate", Json()
                           .add("tetrahedra", std::round(ms.estimate.tets))
                           .add("lattice_tets", std::round(ms.estimate.lattice_tets))
                           .add("peak_bytes", std::round(ms.estimate.peak_bytes)))
      .add("stuffing", stuffing_json(r))
      .add("non_manifold_edges", ms.non_manifold_edges)
      .add("repair_removed_tets", ms.repair.removed_tets)
      .add("repair_removed_volume", ms.repair.removed_volume)
      .add("regions", ms.regions)
      .add("vertices", m.vertices.size())
      .add("tetrahedra", m.cells.size())
      .add("boundary_triangles", m.boundary.size())
      .add("checked", !o.no_check)
      .add("is_conforming", r.conf.ok)
      .add("within_proven_range", r.in_range)
      .add("quality", quality_json(r.q))
      .add("fidelity", distance_json(r.fid, ms.finest_side))
      .add("order", o.order)
      .add("threads", thread_count(o.threads));
  if (o.smooth) j.add("smoothing", smoothing_json(r));
  j.add("boundary", r.exact ? "exact" : "smooth")
      .add("boundary_by_default", o.boundary.empty())
      .add("group_border_edges", r.group_borders)
      .add("boundary_reason", r.boundary_reason)
      .add("feature_corners_per_cell", r.choice.corners_per_cell);
  if (r.exact) j.add("exact_boundary", exact_json(o, r));
  if (points) j.add("point_set", point_set_json(o, *points, r));
  if (o.order == 2) j.add("curved_boundary", curved_json(r));
  if (!r.conf.ok) j.add("is_conforming_message", r.conf.message);
  j.add("outputs", r.outs).add("seconds", seconds_json(r));
  return j;
}

/// Writes the --stats file; when it cannot be written the mesh files go too.
void write_stats(const MeshOptions& o, const io::PointSet* points, const Mesh3dRun& r) {
  const Json j = stats_json(o, points, r);
  try {
    write_text_file(o.stats, j.str() + "\n");
  } catch (...) {
    for (const auto& f : r.outs) std::remove(f.c_str());
    throw;
  }
}

/// The summary's lines on the input and the mesher's stages (tree to mesh).
void print_mesher_summary(const MeshOptions& o, const io::PointSet* points, const Mesh3dRun& r) {
  const auto& ms = r.ms;
  const auto& ss = ms.stuffing;
  const auto& pv = r.ps.vertices;
  const auto& pre = r.params.stuffing.preset;
  if (points)
    std::printf("treemesh mesh: %s (3D, %zu points; domain: %s)\n", o.input.c_str(),
                points->points.size(),
                o.domain.empty() ? "the enlarged bounding box" : o.domain.c_str());
  else
    std::printf("treemesh mesh: %s (3D, %zu vertices, %zu triangles)\n", o.input.c_str(),
                r.s.vertices.size(), r.s.triangles.size());
  std::printf("  %-8s %8.3f s  %zu leaves, depth %d, finest side %g", "tree", ms.refine_s,
              ms.leaves, ms.depth, ms.finest_side);
  if (points) std::printf(", %zu splits around the points", ms.point_splits);
  std::printf("\n");
  if (ms.thin_levels > 0)
    std::printf(
        "  %-8s %8s    %zu triangles (%zu pieces) closer than 2 cells to another "
        "part of the surface (thinnest %g at %s): %zu cells split below the finest (%zu where "
        "the surface bends), smallest side %g; %.3f s to find them, %.3f s to smooth the "
        "refined band\n",
        "thin", "", ms.thin_triangles, ms.thin_pieces,
        ms.thin_triangles + ms.thin_pieces ? ms.thinnest : 0.0,
        to_string<3>(ms.thinnest_at).c_str(), ms.thin_splits, ms.deviation_splits, ms.smallest_side,
        ms.thin_s, ms.refined_smooth.seconds);
  if (ms.thin_levels > 0 && ms.close_feature_pieces > 0)
    std::printf(
        "  %-8s %8s    %zu pieces of feature curves closer than 2 cells to another "
        "curve (closest %g at %s), refined like the thin parts\n",
        "", "", ms.close_feature_pieces, ms.closest_features,
        to_string<3>(ms.closest_features_at).c_str());
  std::printf("  %-8s %8.3f s  %zu vertices, %zu tets (graded BCC)\n", "lattice", ms.lattice_s,
              ss.lattice_vertices, ss.lattice_tets);
  std::printf("  %-8s %8.3f s  %zu cut points, %zu warped, %zu whole + %zu stencil tets (%s)\n",
              "stuffing", ms.stuffing_s, ss.cut_points, ss.warped, ss.kept_whole, ss.stencil_tets,
              pre.name);
  if (ms.non_manifold_edges > 0)
    std::printf(
        "  %-8s %8.3f s  %zu non-manifold boundary edges (parts thinner than a cell): "
        "removed %zu tets, volume %g; lower --min-size to keep them\n",
        "repair", ms.repair_s, ms.non_manifold_edges, ms.repair.removed_tets,
        ms.repair.removed_volume);
  if (o.points_as_vertices)
    std::printf(
        "  %-8s %8.3f s  %zu inserted (%zu duplicates, %zu outside or on the boundary "
        "skipped); cavity %zu tets in %zu parts -> TetGen %zu tets, %zu Steiner points\n",
        "points", r.ps.vertices_s, pv.inserted, pv.duplicates, pv.outside, pv.cavity_tets,
        pv.cavity_components, pv.strip_tets, pv.steiner_points);
  if (o.smooth)
    std::printf(
        "  %-8s %8.3f s  %zu vertices moved (%zu on the surface): dihedral [%.2f, %.2f] -> "
        "[%.2f, %.2f] deg; %zu 2-3 flips, %zu edge removals\n",
        "smooth", ms.smooth.seconds + ms.flips.seconds, ms.smooth.moved, ms.smooth.boundary_moved,
        ms.smooth.min_dihedral_before, ms.smooth.max_dihedral_before, ms.smooth.min_dihedral_after,
        ms.smooth.max_dihedral_after, ms.flips.flips23, ms.flips.edge_removals);
  if (r.exact) {
    const auto& fm = ms.matching;
    std::printf(
        "  %-8s %8.3f s  %zu feature edges (sharpest convex crease %.1f deg): corners %zu/%zu, "
        "curves %zu/%zu, %zu patches; %zu moves refused, %zu detours, max move %.2f cells\n",
        "exact", fm.seconds, ms.feature_edges, ms.sharpest_convex_crease, fm.corners_matched,
        fm.corners, fm.curves_matched, fm.curves, fm.patches, fm.refused_moves, fm.curve_detours,
        fm.max_move / ms.finest_side);
    if (ms.retry.tried) {
      if (!ms.retry.refused.empty())
        std::printf(
            "  %-8s %8.3f s  %zu features missed; the run again with --thin-levels %d "
            "--close-features made no mesh (%s): kept the first\n",
            "retry", ms.retry.seconds, ms.retry.missed_first, r.params.retry_levels,
            ms.retry.refused.c_str());
      else
        std::printf(
            "  %-8s %8.3f s  %zu features missed; again with --thin-levels %d "
            "--close-features: %zu missed, kept the %s run%s\n",
            "retry", ms.retry.seconds, ms.retry.missed_first, r.params.retry_levels,
            ms.retry.missed_refined, ms.retry.kept ? "refined" : "first",
            ms.retry.kept ? " (the summary is its)" : "");
    }
    if (r.exact_by_default)
      std::printf("  %-8s %8s    the default for this input: %s (--boundary smooth rounds them)\n",
                  "", "", r.boundary_reason.c_str());
    if (ms.chords.chords_over > 0)
      std::printf(
          "  %-8s %8s    curve chords off the curve by more than %g of the median edge: "
          "%zu, split %zu (%zu by a face vertex moved onto the curve), %zu refused\n",
          "", "", ms.chords.tolerance_used, ms.chords.chords_over, ms.chords.splits,
          ms.chords.snaps, ms.chords.refused);
    if (ms.flips.passes > 0)
      std::printf(
          "  %-8s %8s    flips: %zu 2-3, %zu edge removals (%zu on boundary faces, %zu of them "
          "bent); band tets outside 18-150 deg: %zu -> %zu\n",
          "", "", ms.flips.flips23, ms.flips.edge_removals, ms.flips.boundary_edge_removals,
          ms.flips.bent_boundary_edge_removals, ms.flips.bad_before, ms.flips.bad_after);
    if (ms.release.rounds > 0)
      std::printf(
          "  %-8s %8s    released to keep the proven range (%zu round%s): %zu corner%s and %zu "
          "curve vertices; %zu curve%s no longer matched%s\n",
          "", "", ms.release.rounds, ms.release.rounds == 1 ? "" : "s", ms.release.corners,
          ms.release.corners == 1 ? "" : "s", ms.release.curve_vertices, ms.release.curves,
          ms.release.curves == 1 ? "" : "s",
          ms.release.kept > 0
              ? ("; " + std::to_string(ms.release.kept) + " kept (not on the boundary)").c_str()
              : "");
    for (std::size_t i = 0; i < fm.problems.size() && i < 5; ++i)
      std::printf("  %-8s %8s    %s at %s\n", "", "", fm.problems[i].what.c_str(),
                  to_string<3>(fm.problems[i].where).c_str());
    if (fm.problem_count > 5) std::printf("  %-8s %8s    (%zu more in --stats)\n", "", "", fm.problem_count - 5);
  } else if (o.boundary.empty() && r.choice.feature_curves > 0) {
    std::printf("  %-8s %8s    boundary smooth by default: %s (--boundary exact keeps them)\n", "",
                "", r.boundary_reason.c_str());
  }
  std::printf("  %-8s %8s    %zu vertices, %zu tetrahedra, %zu boundary triangles, %zu region%s\n",
              "mesh", "", r.m.vertices.size(), r.m.cells.size(), r.m.boundary.size(), ms.regions,
              ms.regions == 1 ? "" : "s");
}

/// The summary's lines on the CLI's stages (checks to output).
void print_check_summary(const MeshOptions& o, const Mesh3dRun& r) {
  const auto& pv = r.ps.vertices;
  const bool refined = !r.ms.refined_vertices.empty();
  const auto& pre = r.params.stuffing.preset;
  const auto& fid = r.fid;
  const auto& curved = r.curved;
  if (!o.no_check)
    std::printf("  %-8s %8.3f s  is_conforming %s\n", "checks", r.check_s,
                r.conf.ok ? "ok" : "FAILED");
  print_quality(r.q);
  std::printf(
      "  fidelity %7.3f s  Hausdorff distance %g (%.2f finest cells): mesh -> input %g, "
      "input -> mesh %g (sampled)\n",
      r.fidelity_s, fid.hausdorff(), fid.hausdorff() / r.ms.finest_side, fid.mesh_to_input,
      fid.input_to_mesh);
  std::printf("  proven range of %s: [%.4f, %.4f] deg: %s%s\n", pre.name, pre.min_dihedral,
              pre.max_dihedral, r.in_range ? "held" : "NOT HELD",
              pv.strip_tets        ? " by the template tets"
              : r.exact && refined ? " away from the feature and refined bands"
              : r.exact            ? " away from the feature band"
              : refined            ? " away from the refined band"
                                   : "");
  if (refined && !r.exact)
    std::printf(
        "  refined band: %zu tets, dihedral angles [%.2f, %.2f] deg (no proven bound: "
        "the surface crosses level changes there)\n",
        r.band.cells, r.band.min_or_zero(), r.band.max);
  if (r.exact) {
    std::printf(
        "  %s: %zu tets, dihedral angles [%.2f, %.2f] deg (no proven bound; >= "
        "%g, the angle floor, by construction)\n",
        refined ? "feature and refined bands" : "feature band", r.band.cells, r.band.min_or_zero(),
        r.band.max, r.params.matching.angle_floor);
    const AngleTarget t = angle_target(r.ms);
    char why[96] = "";
    if (t.by_crease)
      std::snprintf(why, sizeof why,
                    " (the floor a third of the sharpest convex crease, %.1f < 45)",
                    r.ms.sharpest_convex_crease);
    std::printf("  target   every tet within [%.2f, %.0f] deg%s: %s\n", t.min, t.max, why,
                target_held(t, r.q) ? "held" : "NOT held");
    if (!o.no_check)
      std::printf("  contract %s: %zu of %zu corners missing, %zu of %zu curves broken, %zu boundary "
                  "vertices off the surface, %zu triangles off their group%s%s\n",
                  r.contract.ok ? "held" : "NOT HELD", r.contract.corners_missing,
                  r.contract.corners, r.contract.curves_broken, r.contract.curves,
                  r.contract.vertices_off_surface, r.contract.triangles_off_group,
                  r.contract.ok ? "" : "; first: ", r.contract.first_problem.c_str());
  }
  if (pv.strip_tets)
    std::printf("  cavity tets (TetGen, no bound): %zu, dihedral angles [%.2f, %.2f] deg\n",
                pv.strip_tets, r.cavity.min_or_zero(), r.cavity.max);
  if (r.conf.ok && o.order == 2)
    std::printf(
        "  %-8s %8s    10-node tets; %zu of %zu boundary midpoints on the input surface "
        "(moved up to %g), %zu kept straight for validity; min relative Jacobian %.3f\n",
        "order 2", "", curved.moved, curved.boundary_midpoints, curved.max_shift,
        curved.kept_straight, curved.min_jacobian);
  if (r.conf.ok) {
    std::printf("  %-8s %8.3f s ", "output", r.write_s);
    for (const auto& f : r.outs) std::printf(" %s", f.c_str());
    const std::string hint = open_hint(o);
    std::printf("\n  total %.3f s.%s%s\n", r.total_s, hint.empty() ? "" : " ", hint.c_str());
  }
}

}  // namespace

int run_mesh3d(const MeshOptions& o, const io::PointSet* points, double read_s) {
  check_mesh3d_options(o, points);
  Progress progress(o.quiet);
  Mesh3dRun r;
  Stopwatch sw_read;  // also the wall clock of everything after reading the point set
  r.s = domain_surface(o, points);
  r.read_s = read_s + sw_read.seconds();
  choose_boundary(o, points, r);
  mesh_domain(o, points, progress, r);
  evaluate_mesh(o, progress, r);
  write_outputs(o, progress, r);
  r.total_s = read_s + sw_read.seconds();  // wall: check, quality and fidelity overlap
  if (!o.stats.empty()) write_stats(o, points, r);
  if (!o.quiet) {
    print_mesher_summary(o, points, r);
    print_check_summary(o, r);
  }
  if (!r.conf.ok) {
    std::cerr << "treemesh: internal check failed (no output written): " << r.conf.message << "\n";
    return kCheckFailed;
  }
  return kOk;
}

}  // namespace treemesh::cli
