// The 3D mesher (mesh3d.h): band refinement, balance, graded lattice, stuffing, boundary tags.
#include "treemesh/mesh3d/mesh3d.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <memory>
#include <optional>
#include <tuple>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/core/parallel.h"
#include "treemesh/core/threads.h"
#include "treemesh/geometry/coordinate_range.h"
#include "treemesh/lattice/bcc_lattice.h"
#include "treemesh/mesh3d/band_refine.h"
#include "treemesh/mesh3d/feature_match.h"
#include "treemesh/mesh3d/manifold_repair.h"
#include "treemesh/mesh3d/sub_mesh.h"
#include "treemesh/mesh3d/tet_flips.h"
#include "treemesh/mesh3d/tet_regions.h"
#include "treemesh/surface/close_features.h"
#include "treemesh/surface/surface_deviation.h"
#include "treemesh/surface/surface_features.h"
#include "treemesh/surface/surface_index.h"
#include "treemesh/surface/thin_parts.h"
#include "treemesh/tree/balance.h"

namespace treemesh::mesh {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
/// The smoothing of a band (the exact mode's feature band, the refined band): boundary vertices
/// along the surface; vertices whose tets are above 25 degrees need no visit (measured on
/// fandisk: band minimum 16.3 against 12.6 with the default 35 and 8 passes, in half the time);
/// the max phase visits only angles above 135 degrees and trades nothing (the band aims at
/// 18 / 150; the --smooth pass's 120 and its trade to 25 would only cost time there).
TetSmoothParams band_smoothing(const Mesh3dParams& params) {
  TetSmoothParams sp = params.smoothing;
  if (!sp.progress) sp.progress = params.progress;
  sp.move_boundary = true;
  sp.target_angle = std::min(sp.target_angle, 25.0);
  sp.passes = std::min(sp.passes, 6);
  sp.max_target_angle = std::max(sp.max_target_angle, 135.0);
  sp.max_phase_min_angle = 0;
  return sp;
}

/// refined_at: the positions of the refined band's vertices (Mesh3dStats::refined_vertices)
/// after their smoothing; the repair and the exact mode renumber vertices, positions stay.
/// features: the input's features (for the deviation rule's smooth pieces), may be null.
TetMesh mesh_once(const TriangleSurface& surface, const SurfaceIndex& index, const Box<3>& bb,
                  double h_req, const Mesh3dParams& params, const SurfaceFeatures* features,
                  Mesh3dStats& st, std::vector<Vec<3>>& refined_at) {
  const std::size_t input_triangles = surface.triangles.size();
  const auto t0 = std::chrono::steady_clock::now();
  // The root: hf * 2^depth covering the box with a margin of 3 finest cells (band_refine.h).
  const BandRoot root = band_root(bb, h_req);
  const double hf = root.finest_side, side = root.side;
  const int depth = root.depth;
  const Vec<3> origin = root.origin;
  if (!(params.thin_levels >= 0 && params.thin_levels <= 8))
    throw ParameterError("thin_levels must be in [0, 8], not " +
                         std::to_string(params.thin_levels));
  if (depth + params.thin_levels > params.max_depth && params.thin_levels > 0)
    throw ParameterError("min_size " + std::to_string(h_req) + " with thin_levels " +
                         std::to_string(params.thin_levels) + " needs an octree of depth " +
                         std::to_string(depth + params.thin_levels) + " for this surface (limit " +
                         std::to_string(params.max_depth) + ")");
  if (depth > params.max_depth)
    throw ParameterError("min_size " + std::to_string(h_req) + " needs an octree of depth " +
                         std::to_string(depth) + " for this surface (limit " +
                         std::to_string(params.max_depth) + ")");
  // The octree lives only until its lattice is built (about 10 bytes per output tet less at
  // the peak, which is at the end of stuffing).
  lattice::BccLattice lat;
  double unit = 0.5 * hf;
  {
    std::unique_ptr<ThinParts> thin;
    std::unique_ptr<SurfaceDeviation> bend;
    std::unique_ptr<CloseFeatures> close;
    if (params.thin_levels > 0) {
      if (params.progress) params.progress({"thin parts", 0, 0});
      const auto tt = std::chrono::steady_clock::now();
      thin = std::make_unique<ThinParts>(surface, index, 2 * hf);
      st.thin_s = seconds_since(tt);
      st.thin_triangles = thin->thin_triangles();
      st.thin_pieces = thin->thin_pieces();
      st.thinnest = thin->thinnest();
      st.thinnest_at = thin->thinnest_at();
    }
    BandRefineParams rp;
    rp.origin = origin;
    rp.side = side;
    rp.depth = depth;
    rp.max_size = params.max_size;
    rp.size_function = params.size_function;
    rp.refine_points = params.refine_points;
    rp.progress = params.progress;
    rp.max_leaves = refinement_leaf_cap(params.limits, input_triangles);
    rp.max_memory = memory_limit(params.limits);
    if (thin && params.close_features && params.boundary == BoundaryMode::exact && features) {
      // Exact mode: feature curves closer than two cells are refined too (close_features.h).
      const auto tc = std::chrono::steady_clock::now();
      close = std::make_unique<CloseFeatures>(surface, *features, 2 * hf);
      st.thin_s += seconds_since(tc);
      st.close_feature_pieces = close->pieces();
      st.closest_features = close->closest();
      st.closest_features_at = close->closest_at();
      if (close->pieces() == 0) close.reset();
    }
    if (thin && (thin->thin_triangles() > 0 || thin->thin_pieces() > 0 || close)) {
      rp.extra_depth = params.thin_levels;
      rp.thickness = [&](const Box<3>& b) {
        return std::min(thin->thickness_in(b), close ? close->distance_in(b) : HUGE_VAL);
      };
    }
    if (params.thin_levels > 0 && params.max_deviation > 0) {
      bend = std::make_unique<SurfaceDeviation>(surface, features);
      rp.extra_depth = params.thin_levels;
      rp.deviation = [&](const Box<3>& b) { return bend->deviation_in(b); };
      rp.max_deviation = params.max_deviation;
    }
    auto t = refine_band(index, rp, &st.point_splits, &st.thin_splits, &st.deviation_splits);
    if (params.progress) params.progress({"balance", 0, 0});
    tree::balance(t, {.kind = tree::BalanceKind::face_edge, .progress = params.progress});
    st.estimate = estimate_mesh(t, index, input_triangles);
    enforce_limits(st.estimate, params.limits, "after balancing the octree");
    st.leaves = t.leaf_count();
    st.depth = t.depth();
    st.finest_side = hf;
    unit = 0.5 * std::ldexp(side, -std::max(depth, t.depth()));
    st.smallest_side = 2 * unit;
    st.refine_s = seconds_since(t0);

    const auto t1 = std::chrono::steady_clock::now();
    if (params.progress) params.progress({"lattice", 0, 0});
    lat = lattice::graded_bcc_lattice(t, {.tet_cells = false, .progress = params.progress});
    st.lattice_vertices = lat.vertices.size();
    st.lattice_tets = lat.tets.size();
    st.lattice_s = seconds_since(t1);
  }

  const auto t2 = std::chrono::steady_clock::now();
  if (params.progress) params.progress({"stuffing", 0, 0});
  stuffing::Field field;
  field.value = [&](const Vec<3>& p) { return double(index.side(p)); };
  field.cut = [&](const Vec<3>& in, const Vec<3>& out) { return index.first_crossing(in, out); };
  stuffing::StuffingParams sp = params.stuffing;
  if (!sp.progress) sp.progress = params.progress;
  if (st.thin_splits > 0) sp.graded_surface = true;
  std::vector<char> graded;
  TetMesh m = stuffing::stuff(lat, origin, unit, field, sp, &st.stuffing, nullptr, &graded);
  st.stuffing_s = seconds_since(t2);
  refined_at.clear();
  st.refined_smooth = {};
  if (std::find(graded.begin(), graded.end(), 1) != graded.end()) {
    // The refined band: smooth its vertices only (the rest keeps the proven range).
    TetSmoothParams rs = band_smoothing(params);
    rs.fixed.clear();
    for (std::uint32_t v = 0; v < graded.size(); ++v)
      if (!graded[v]) rs.fixed.push_back(v);
    smooth_tets(m, &surface, &index, rs, &st.refined_smooth);
    for (std::uint32_t v = 0; v < graded.size(); ++v)
      if (graded[v]) refined_at.push_back(m.vertices[v]);
  }

  if (m.cells.empty())
    throw InputError("the surface encloses no lattice tet at cell size " + std::to_string(hf) +
                     ": lower min_size");
  enforce_tet_limit(m.cells.size(), params.limits);
  return m;
}

/// A later smoothing run's statistics added to an earlier one's: the counts and seconds add
/// up (a vertex moved in both counts twice), the range before stays the earlier run's, the
/// range after is the later one's.
void add_smoothing(TetSmoothStats& into, const TetSmoothStats& later) {
  into.moved += later.moved;
  into.moves += later.moves;
  into.max_moves += later.max_moves;
  into.visited += later.visited;
  into.boundary_moved += later.boundary_moved;
  into.min_dihedral_after = later.min_dihedral_after;
  into.max_dihedral_after = later.max_dihedral_after;
  into.seconds += later.seconds;
}

/// A later flip run's counts and seconds added to an earlier one's (the bad-tet counts are the
/// caller's: they depend on which set they are counted over).
void add_flips(TetFlipStats& into, const TetFlipStats& later) {
  into.flips23 += later.flips23;
  into.edge_removals += later.edge_removals;
  into.boundary_edge_removals += later.boundary_edge_removals;
  into.bent_boundary_edge_removals += later.bent_boundary_edge_removals;
  into.passes += later.passes;
  into.seconds += later.seconds;
}

/// Rounds of smoothing, each followed by flips (tet_flips.h) with the parameters flip_params()
/// gives after it (no flip_params: one round of smoothing only). Flips mend tets whose pinned
/// vertices smoothing cannot move and give the next round new room; the later rounds flip only
/// around the tets the previous flips made (the rest is as good as they left it). Statistics
/// accumulate in st.smooth and st.flips; the vertices of tets the flips made are merged into
/// *touched. With first_round_fixed, the first round keeps those vertices fixed and has no
/// max-phase floor (TetSmoothParams::max_phase_floor = 0). With min_rounds < rounds, the rounds
/// after min_rounds run only while tets of the flips' set stay outside their targets.
void smooth_and_flip(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                     const TetSmoothParams& sp, int rounds,
                     const std::function<TetFlipParams()>& flip_params, Mesh3dStats& st,
                     std::vector<std::uint32_t>* touched,
                     const std::vector<std::uint32_t>* first_round_fixed = nullptr,
                     int min_rounds = 0) {
  if (!flip_params) rounds = 1;
  if (min_rounds <= 0) min_rounds = rounds;
  std::vector<std::uint32_t> focus;  // vertices of the tets the last flips made
  for (int round = 0; round < rounds; ++round) {
    TetSmoothStats ss;
    if (round == 0 && first_round_fixed) {
      TetSmoothParams first = sp;
      first.fixed = *first_round_fixed;
      first.max_phase_floor = 0;
      smooth_tets(m, &s, &index, first, &ss);
    } else {
      smooth_tets(m, &s, &index, sp, &ss);
    }
    if (round == 0)
      st.smooth = ss;
    else
      add_smoothing(st.smooth, ss);
    if (!flip_params) break;
    TetFlipStats fs;
    TetFlipParams fp = flip_params();
    // The mesh's range after the smoothing: flips never widen it.
    fp.min_floor = ss.min_dihedral_after;
    fp.max_cap = ss.max_dihedral_after;
    if (round > 0) {
      std::vector<char> near(m.vertices.size(), 0);
      for (auto v : focus) near[v] = fp.active.empty() || fp.active[v];
      fp.active = std::move(near);
    }
    flip_tets(m, fp, &fs);
    focus = fs.touched;
    if (round == 0) st.flips.bad_before = fs.bad_before;
    add_flips(st.flips, fs);
    // Counted over the whole first-round set: a later round's `active` is only its focus.
    st.flips.bad_after = round == 0 ? fs.bad_after : count_bad_tets(m, flip_params());
    if (touched && !fs.touched.empty()) {
      std::vector<std::uint32_t> all;
      std::set_union(touched->begin(), touched->end(), fs.touched.begin(), fs.touched.end(),
                     std::back_inserter(all));
      *touched = std::move(all);
    }
    if (round + 1 >= min_rounds && st.flips.bad_after == 0) break;
  }
}

/// The ids of `ids` (ascending, of m) that are vertices of the part, in its numbering
/// (ascending too: the part numbers vertices in m's order).
std::vector<std::uint32_t> in_part(const SubMesh& part, const std::vector<std::uint32_t>& ids) {
  std::vector<std::uint32_t> out;
  for (auto v : ids)
    if (part.local[v] != SubMesh::kOut) out.push_back(part.local[v]);
  return out;
}

/// What a band optimisation on a part of the mesh needs, in the mesh's numbering.
struct BandRun {
  TetSmoothParams smoothing;  ///< without fixed vertices and projection (set per part)
  std::vector<char> fixed;    ///< vertices that stay
  const std::vector<std::uint32_t>* first_fixed = nullptr;  ///< also fixed in the first round
  std::vector<char> active;  ///< where flips may act (and at the vertices of the tets they made)
  int rounds = 4;
};

/// Thrown inside a part's run when its flips would act at a vertex whose tets are not all in
/// the part: the run is then repeated on a larger part.
struct PartTooSmall {};

/// The band's smoothing and flips (smooth_and_flip) on the part of m around `around` (flags per
/// vertex) grown by `rings` rings of tets (sub_mesh.h; rings < 0: the whole mesh), the range and
/// box of the tets left out counted, then put back. Its smoothing moves only vertices of
/// `around` (every one of their tets is in the part), and its flips act only at vertices whose
/// tets are all in the part, so the result is the run on the whole mesh, byte for byte: when
/// they would act further out, the run starts again on a part with twice the rings and one
/// (st.band_part counts the runs). `band` (m's ids, ascending) gets the vertices of the tets
/// the flips made.
void optimise_part(TetMesh& m, const std::vector<char>& around, int rings, const TriangleSurface& s,
                   const SurfaceIndex& index, const FeatureConstraints& fc,
                   const Mesh3dParams& params, Mesh3dStats& st, const BandRun& run,
                   std::vector<std::uint32_t>& band) {
  const TetSmoothStats smooth0 = st.smooth;
  const TetFlipStats flips0 = st.flips;
  const std::vector<char> all(rings < 0 ? m.vertices.size() : 0, 1);
  for (;; rings = 2 * rings + 1) {
    SubMesh part = rings < 0 ? cut_out(m, all, 0) : cut_out(m, around, rings);
    const auto& G = part.global;
    ++st.band_part.runs;
    st.band_part.tets = part.cells.size();
    st.band_part.rings = rings;
    TetSmoothParams sp = run.smoothing;
    std::tie(sp.outside_min_dihedral, sp.outside_max_dihedral) =
        dihedral_range_without(m, part.cells);
    sp.outside_box = part.outside_box;
    sp.boundary_projection = [&fc, &G](std::uint32_t v, const Vec<3>& x, Vec<3>* n) {
      return fc.project(G[v], x, n);
    };
    std::vector<char> active(G.size(), 0), complete(G.size(), 0), pinned(G.size(), 0);
    for (std::uint32_t l = 0; l < G.size(); ++l) {
      if (run.fixed[G[l]]) sp.fixed.push_back(l);
      active[l] = run.active[G[l]];
      complete[l] = part.complete[l];
    }
    for (auto v : in_part(part, fc.pinned())) pinned[v] = 1;
    std::vector<std::uint32_t> first_fixed;
    if (run.first_fixed) {
      const auto more = in_part(part, *run.first_fixed);
      std::set_union(sp.fixed.begin(), sp.fixed.end(), more.begin(), more.end(),
                     std::back_inserter(first_fixed));
    }
    std::vector<std::uint32_t> local_band = in_part(part, band);
    std::function<TetFlipParams()> flips;
    if (params.matching.flips)
      flips = [&] {  // the active vertices (and those of the tets made so far); curve edges stay
        TetFlipParams fp;
        fp.active = active;
        for (auto v : local_band) fp.active[v] = 1;
        for (std::uint32_t l = 0; l < G.size(); ++l)
          if (fp.active[l] && !complete[l]) throw PartTooSmall{};
        fp.pinned = pinned;
        fp.boundary_bend = params.matching.bend_flip_angle;
        return fp;
      };
    try {
      smooth_and_flip(part.mesh, s, index, sp, run.rounds, flips, st, &local_band,
                      run.first_fixed ? &first_fixed : nullptr, 2);
    } catch (const PartTooSmall&) {
      st.smooth = smooth0;
      st.flips = flips0;
      continue;
    }
    put_back(m, part);
    for (auto l : local_band) band.push_back(G[l]);
    std::sort(band.begin(), band.end());
    band.erase(std::unique(band.begin(), band.end()), band.end());
    return;
  }
}

/// Exact mode's optimisation of the feature band: smoothing with corners fixed, curve vertices
/// along their curves and face vertices on their groups, and flips; only in the band (the rest
/// keeps the proven range). The vertices it may move join the band.
/// It runs on the part of the mesh around the band's vertices (optimise_part): the vertices that
/// may move and those whose faces and edges may flip, and matching.band_part_rings rings of tets
/// more (each round's flips may act one ring further out, at the vertices of the tets the
/// previous round made). Fandisk at 1.6M tets, one thread: the band's smoothing and flips
/// 1.32 s on the whole mesh, 0.75 s on a part of 267k tets.
void optimise_band(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                   const FeatureConstraints& fc, const Mesh3dParams& params, Mesh3dStats& st) {
  // Curve vertices slide in the second round only: the first, with them fixed, reaches the
  // extremes it did before they could (sliding first ended lower on pipe and rotor: 5.57 and
  // 9.51 degrees against 6.21 and 12.22), the second then mends what they pin. The first
  // round's max phase may trade smallest angles down to the band's minimum (the second round
  // raises them again); the second's keeps every tet at min(18, where it is): on the corpus
  // CAD models that left 54 band tets outside 18-150 against 289 with neither and 36 with both
  // rounds floored, which cost fandisk its [18.97, 146.80] (docs/mesh3d.md).
  // Rounds after the second (like it) only while band tets stay outside 18-150 degrees: up to
  // four took knot2's refined run from [12.60, 176.33] to [18.10, 149.71], anchor's from
  // [18.01, 153.80] to [18.65, 150.81] and pipe's minimum from 6.90 to 7.77 (six: knot2 145.86,
  // anchor 150.56, no more); the models the two rounds bring within the targets (fandisk,
  // joint, the bracket, the duct, the cube) stop there, so they keep their output.
  std::vector<std::uint32_t>& band = st.matching.moved;
  BandRun run;
  run.rounds = 4;
  run.active.assign(m.vertices.size(), 0);
  for (auto v : band) run.active[v] = 1;
  for (auto v : fc.movable()) run.active[v] = 1;
  run.fixed.assign(m.vertices.size(), 0);
  for (auto v : fc.fixed()) run.fixed[v] = 1;
  run.first_fixed = &fc.sliding();
  // The band aims at 18 degrees (band_smoothing's visits and passes); the second round's max
  // phase must not trade the band's smallest angles below 18.
  run.smoothing = band_smoothing(params);
  run.smoothing.max_phase_floor =
      std::max(run.smoothing.max_phase_floor, params.matching.band_min_target);
  optimise_part(m, run.active, params.matching.band_part_rings, s, index, fc, params, st, run,
                band);
  std::vector<std::uint32_t> all;
  std::set_union(band.begin(), band.end(), fc.movable().begin(), fc.movable().end(),
                 std::back_inserter(all));
  band = std::move(all);
}

/// The band's optimisation again, only around released vertices (`focus`: them and two rings
/// of tets around them, a flag per vertex): on the sub-mesh of the tets with a focus vertex,
/// whose other vertices stay fixed, so its tets outside the focus and its cut faces never
/// change; its tets, boundary triangles and vertex positions then replace m's. Costs as many
/// tets as the focus touches, not the mesh (armadillo: 4.2 s for three rounds on the whole band).
void optimise_focus(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                    const FeatureConstraints& fc, const Mesh3dParams& params, Mesh3dStats& st,
                    const std::vector<char>& focus) {
  constexpr std::uint32_t kOut = 0xffffffffu;
  TetMesh sub;
  std::vector<std::uint32_t> local(m.vertices.size(), kOut), global;
  const auto add = [&](std::uint32_t v) {
    if (local[v] == kOut) {
      local[v] = static_cast<std::uint32_t>(global.size());
      global.push_back(v);
      sub.vertices.push_back(m.vertices[v]);
    }
    return local[v];
  };
  std::vector<char> taken(m.cells.size(), 0);
  for (std::size_t t = 0; t < m.cells.size(); ++t) {
    const auto& c = m.cells[t];
    if (!(focus[c[0]] || focus[c[1]] || focus[c[2]] || focus[c[3]])) continue;
    taken[t] = 1;
    sub.cells.push_back({add(c[0]), add(c[1]), add(c[2]), add(c[3])});
    sub.cell_region.push_back(t < m.cell_region.size() ? m.cell_region[t] : 0);
  }
  // The boundary triangles at focus vertices (the others of the sub-mesh are cut faces or
  // triangles no flip reaches: every flip has a focus vertex).
  std::vector<char> btaken(m.boundary.size(), 0);
  for (std::size_t b = 0; b < m.boundary.size(); ++b) {
    const auto& f = m.boundary[b];
    if (!(focus[f[0]] || focus[f[1]] || focus[f[2]])) continue;
    btaken[b] = 1;
    sub.boundary.push_back({local[f[0]], local[f[1]], local[f[2]]});
    sub.boundary_marker.push_back(b < m.boundary_marker.size() ? m.boundary_marker[b] : 0);
  }
  TetSmoothParams sp = band_smoothing(params);
  sp.max_phase_floor = std::max(sp.max_phase_floor, params.matching.band_min_target);
  for (std::uint32_t l = 0; l < global.size(); ++l)
    if (!focus[global[l]] || std::binary_search(fc.fixed().begin(), fc.fixed().end(), global[l]))
      sp.fixed.push_back(l);
  sp.boundary_projection = [&fc, &global](std::uint32_t v, const Vec<3>& x, Vec<3>* n) {
    return fc.project(global[v], x, n);
  };
  std::vector<char> in_band(m.vertices.size(), 0);
  for (auto v : st.matching.moved) in_band[v] = 1;
  for (auto v : fc.movable()) in_band[v] = 1;
  std::function<TetFlipParams()> flips;
  if (params.matching.flips)
    flips = [&] {
      TetFlipParams fp;
      fp.active.assign(global.size(), 0);
      fp.pinned.assign(global.size(), 0);
      for (std::uint32_t l = 0; l < global.size(); ++l) {
        fp.active[l] = focus[global[l]] && in_band[global[l]];
        fp.pinned[l] = std::binary_search(fc.pinned().begin(), fc.pinned().end(), global[l]);
      }
      fp.boundary_bend = params.matching.bend_flip_angle;
      return fp;
    };
  std::vector<std::uint32_t> touched;
  smooth_and_flip(sub, s, index, sp, 4, flips, st, &touched, nullptr, 2);
  // Back into m: the positions, then the tets and boundary triangles in place of the taken.
  for (std::uint32_t l = 0; l < global.size(); ++l) m.vertices[global[l]] = sub.vertices[l];
  std::size_t w = 0;
  for (std::size_t t = 0; t < m.cells.size(); ++t)
    if (!taken[t]) {
      m.cells[w] = m.cells[t];
      if (t < m.cell_region.size()) m.cell_region[w] = m.cell_region[t];
      ++w;
    }
  m.cells.resize(w);
  m.cell_region.resize(w);
  for (std::size_t t = 0; t < sub.cells.size(); ++t) {
    const auto& c = sub.cells[t];
    m.cells.push_back({global[c[0]], global[c[1]], global[c[2]], global[c[3]]});
    m.cell_region.push_back(sub.cell_region[t]);
  }
  w = 0;
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    if (!btaken[b]) {
      m.boundary[w] = m.boundary[b];
      m.boundary_marker[w] = m.boundary_marker[b];
      ++w;
    }
  m.boundary.resize(w);
  m.boundary_marker.resize(w);
  for (std::size_t b = 0; b < sub.boundary.size(); ++b) {
    const auto& f = sub.boundary[b];
    m.boundary.push_back({global[f[0]], global[f[1]], global[f[2]]});
    m.boundary_marker.push_back(sub.boundary_marker[b]);
  }
  std::vector<std::uint32_t> band = st.matching.moved;
  for (auto l : touched) band.push_back(global[l]);
  for (std::uint32_t l = 0; l < global.size(); ++l)
    if (focus[global[l]]) band.push_back(global[l]);
  std::sort(band.begin(), band.end());
  band.erase(std::unique(band.begin(), band.end()), band.end());
  st.matching.moved = std::move(band);
}

/// Exact mode's last resort (feature_release.h): while tets stay outside the stuffing preset's
/// proven range, their corner and curve vertices are released and the band optimised again
/// around them (at most matching.release_rounds times). The optimisation's statistics
/// accumulate.
void release_and_optimise(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                          FeatureConstraints& fc, const Mesh3dParams& params, Mesh3dStats& st) {
  const auto& pre = params.stuffing.preset;
  for (int round = 0; round < params.matching.release_rounds; ++round) {
    const auto released =
        release_features(m, fc, pre.min_dihedral, pre.max_dihedral, st.matching, st.release);
    if (released.empty()) break;
    std::vector<char> focus(m.vertices.size(), 0);
    for (auto v : released) focus[v] = 1;
    for (int ring = 0; ring < 2; ++ring) {
      std::vector<char> next = focus;
      for (const auto& c : m.cells)
        if (focus[c[0]] || focus[c[1]] || focus[c[2]] || focus[c[3]])
          for (auto v : c) next[v] = 1;
      focus = std::move(next);
    }
    const TetSmoothStats smooth = st.smooth;  // (smooth_and_flip starts it again)
    const TetFlipStats flips = st.flips;
    optimise_focus(m, s, index, fc, params, st, focus);
    TetSmoothStats all_smooth = smooth;
    add_smoothing(all_smooth, st.smooth);
    st.smooth = all_smooth;
    st.flips.bad_before = flips.bad_before;  // (smooth_and_flip adds the flips' counts)
    // The band's tets outside the targets now, over the whole band (the count above is the
    // sub-mesh's).
    TetFlipParams fp;
    fp.active.assign(m.vertices.size(), 0);
    for (auto v : st.matching.moved) fp.active[v] = 1;
    for (auto v : fc.movable()) fp.active[v] = 1;
    st.flips.bad_after = count_bad_tets(m, fp);
  }
}

/// Exact mode with `smooth`: after the band's optimisation, the smoothing pass and its flips
/// over the whole mesh, corners and curve vertices pinned, face vertices on their groups. The
/// pass never lowers the smallest angle nor raises the largest (keep_max_dihedral), so the
/// band's range only narrows; every vertex joins the band (no tet keeps the proven range by
/// construction). The statistics add to the band's.
void smooth_exact(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index,
                  const FeatureConstraints& fc, const Mesh3dParams& params, Mesh3dStats& st) {
  TetSmoothParams sp = params.smoothing;
  if (!sp.progress) sp.progress = params.progress;
  sp.move_boundary = true;
  sp.keep_max_dihedral = true;
  sp.fixed = fc.pinned();
  sp.boundary_projection = [&fc](std::uint32_t v, const Vec<3>& x, Vec<3>* n) {
    return fc.project(v, x, n);
  };
  std::function<TetFlipParams()> flips;
  if (params.smooth_flips)
    flips = [&] {
      TetFlipParams fp = params.flipping;
      fp.pinned.assign(m.vertices.size(), 0);
      for (auto v : fc.pinned()) fp.pinned[v] = 1;
      return fp;
    };
  const bool band_ran = st.smooth.visited > 0 || st.flips.passes > 0;
  Mesh3dStats pass;
  smooth_and_flip(m, s, index, sp, params.smooth_rounds, flips, pass, nullptr);
  if (band_ran) {
    add_smoothing(st.smooth, pass.smooth);
    add_flips(st.flips, pass.flips);
  } else {
    st.smooth = pass.smooth;
    st.flips = pass.flips;
  }
  std::vector<std::uint32_t>& band = st.matching.moved;
  band.resize(m.vertices.size());
  for (std::uint32_t v = 0; v < band.size(); ++v) band[v] = v;
}

}  // namespace

namespace {
TetMesh mesh_surface_here(const TriangleSurface& s, const Mesh3dParams& params,
                          Mesh3dStats* stats_out) {
  if (s.triangles.empty()) throw InputError("the surface has no triangles: nothing to mesh");
  {
    std::vector<std::uint32_t> used;
    for (const auto& t : s.triangles) used.insert(used.end(), t.begin(), t.end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    if (!used.empty() && used.back() >= s.vertices.size())
      throw InputError("a triangle names vertex " + std::to_string(used.back()) +
                       ", which does not exist");
    check_coordinate_range(s.vertices, "vertex", &used);
  }
  if (!(params.max_depth >= 1 && params.max_depth <= 30))
    throw ParameterError("max_depth must be in [1, 30]");
  if (!(params.smooth_rounds >= 1 && params.smooth_rounds <= 100))
    throw ParameterError("smooth_rounds must be in [1, 100]");
  Mesh3dStats st;
  if (params.progress) params.progress({"index", 0, 0});
  const SurfaceIndex index(s);
  const Box<3> bb = index.bbox();
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, bb.hi[a] - bb.lo[a]);
  if (!(extent > 0)) throw InputError("the surface is flat or a point: nothing to mesh");
  // Where two parts of the surface come closer than a cell, stuffing can join them along an edge
  // only (a non-manifold boundary). With the default size, halve it (at most twice) while that
  // happens; then remove the tets of the smaller fans at the remaining bad edges
  // (manifold_repair.h: material thinner than a cell, within a cell of the surface).
  const bool exact = params.boundary == BoundaryMode::exact;
  // The features: matched in exact mode; with local refinement they also bound the deviation
  // rule's smooth pieces.
  SurfaceFeatures f;
  const bool want_features = exact || (params.thin_levels > 0 && params.max_deviation > 0);
  if (want_features) {
    if (params.progress) params.progress({"features", 0, 0});
    f = detect_features(s, index, params.features);
  }
  const SurfaceFeatures* features_ptr = want_features ? &f : nullptr;
  double h_req = params.min_size > 0 ? params.min_size : extent / kDefaultCellsAcross;
  TetMesh m;
  std::vector<Vec<3>> refined_at;
  for (int attempt = 0;; ++attempt) {
    m = TetMesh{};  // the previous attempt's mesh is not kept alive during the next
    try {
      m = mesh_once(s, index, bb, h_req, params, features_ptr, st, refined_at);
    } catch (const LimitError&) {
      if (attempt == 0) throw;
      // The halved size would exceed a limit: mesh at the last size again and repair it.
      h_req *= 2;
      --st.refinements;
      m = mesh_once(s, index, bb, h_req, params, features_ptr, st, refined_at);
      st.non_manifold_edges = non_manifold_boundary_edges(m).size();
      break;
    }
    st.non_manifold_edges = non_manifold_boundary_edges(m).size();
    // With local refinement the thin parts have their cells already: no halving everywhere.
    if (st.non_manifold_edges == 0 || params.min_size > 0 || params.thin_levels > 0 || attempt == 2)
      break;
    h_req = 0.5 * st.finest_side;
    ++st.refinements;
  }
  if (st.non_manifold_edges > 0) {
    if (!params.repair_non_manifold)
      throw InputError(
          "the surface is under-resolved at cell size " + std::to_string(st.finest_side) +
          ": two parts of it closer than a cell make the mesh boundary non-manifold at " +
          std::to_string(st.non_manifold_edges) + " edges; lower min_size");
    if (params.progress) params.progress({"repair", 0, 0});
    const auto t0 = std::chrono::steady_clock::now();
    if (!repair_non_manifold_edges(m, &st.repair))
      throw Error("the non-manifold repair did not converge (a bug; please report)");
    st.repair_s = seconds_since(t0);
    if (m.cells.empty())
      throw InputError("the surface is thinner than a cell everywhere at cell size " +
                       std::to_string(st.finest_side) + ": lower min_size");
  }
  const auto t3 = std::chrono::steady_clock::now();
  if (params.progress) params.progress({"tags", 0, 0});
  tag_boundary(m, s, index);
  st.regions = label_tet_regions(m);
  st.tags_s = seconds_since(t3);
  if (exact) {
    st.feature_edges = f.edges.size();
    st.feature_corners = f.corners.size();
    st.feature_curves = f.curves.size();
    st.sharpest_convex_crease = f.sharpest_convex;
    FeatureConstraints fc;
    match_features(m, s, index, f, st.finest_side, params.matching, &st.matching, &fc);
    split_curve_chords(m, fc, st.matching.moved, params.chords, &st.chords);
    if (params.matching.optimise) {
      optimise_band(m, s, index, fc, params, st);
      release_and_optimise(m, s, index, fc, params, st);
    }
    if (params.smooth) smooth_exact(m, s, index, fc, params, st);
  } else if (params.smooth) {
    TetSmoothParams sp = params.smoothing;
    if (!sp.progress) sp.progress = params.progress;
    std::function<TetFlipParams()> flips;
    if (params.smooth_flips) flips = [&] { return params.flipping; };
    smooth_and_flip(m, s, index, sp, params.smooth_rounds, flips, st, nullptr);
  }
  enforce_tet_limit(m.cells.size(), params.limits);  // flips may add a few
  if (!refined_at.empty()) {
    // The refined band's vertices in the output's numbering: by position (stages after the
    // stuffing renumber vertices; the exact mode moves some, which are then in its own band).
    auto key = [](const Vec<3>& p) {
      std::array<std::uint64_t, 3> k;
      std::memcpy(k.data(), p.data(), sizeof k);
      return k;
    };
    std::vector<std::array<std::uint64_t, 3>> keys;
    keys.reserve(refined_at.size());
    for (const auto& p : refined_at) keys.push_back(key(p));
    std::sort(keys.begin(), keys.end());
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v)
      if (std::binary_search(keys.begin(), keys.end(), key(m.vertices[v])))
        st.refined_vertices.push_back(v);
  }
  if (stats_out) *stats_out = st;
  return m;
}
}  // namespace

void tag_boundary(TetMesh& m, const TriangleSurface& s, const SurfaceIndex& index) {
  m.boundary_marker.resize(m.boundary.size());
  // One tag on every triangle: every face has it, no query needed.
  if (single_group(s)) {
    std::fill(m.boundary_marker.begin(), m.boundary_marker.end(), tag_of(s, 0));
  } else {
    // Each face on its own: in parallel. (Starting each search from the previous face's
    // triangle was slower than CGAL's own k-d tree hint: duct.obj at 2.3M tets 0.66-0.93 s
    // against 0.46-0.62.)
    parallel::for_chunks(m.boundary.size(), 1024, [&](std::size_t begin, std::size_t end) {
      for (std::size_t k = begin; k < end; ++k) {
        Vec<3> g{0, 0, 0};
        for (auto v : m.boundary[k])
          for (int a = 0; a < 3; ++a) g[a] += m.vertices[v][a] / 3;
        m.boundary_marker[k] = tag_of(s, index.nearest_triangle(g));
      }
    });
  }
  for (std::size_t t = 0; t < s.tag_names.size(); ++t)
    if (!s.tag_names[t].empty()) m.marker_names[static_cast<int>(t)] = s.tag_names[t];
}

namespace {

std::size_t missed_features(const Mesh3dStats& st) {
  const FeatureMatchStats& f = st.matching;
  return (f.corners - f.corners_matched) + (f.curves - f.curves_matched);
}

/// mesh_surface_here, and the exact mode's second run with local refinement where the first
/// missed features (Mesh3dParams::retry_levels).
TetMesh mesh_surface_best(const TriangleSurface& s, const Mesh3dParams& params,
                          Mesh3dStats* stats_out) {
  Mesh3dStats st;
  TetMesh m = mesh_surface_here(s, params, &st);
  st.thin_levels = params.thin_levels;
  st.close_features = params.close_features && params.thin_levels > 0;
  if (params.boundary == BoundaryMode::exact && params.retry_levels > 0 &&
      params.thin_levels == 0 && missed_features(st) > 0 &&
      missed_features(st) <= params.retry_max_missed && m.cells.size() <= params.retry_max_tets) {
    Mesh3dParams refined = params;
    refined.thin_levels = params.retry_levels;
    refined.close_features = true;
    RefineRetryStats retry;
    retry.tried = true;
    retry.missed_first = missed_features(st);
    const auto t0 = std::chrono::steady_clock::now();
    try {
      Mesh3dStats st2;
      TetMesh m2 = mesh_surface_here(s, refined, &st2);
      retry.missed_refined = missed_features(st2);
      if (retry.missed_refined < retry.missed_first) {
        m = std::move(m2);
        st = std::move(st2);
        st.thin_levels = refined.thin_levels;
        st.close_features = true;
        retry.kept = true;
      }
    } catch (const ParameterError& e) {  // the depth limit
      retry.refused = e.what();
    } catch (const LimitError& e) {  // --max-tets, --max-memory
      retry.refused = e.what();
    }
    retry.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.retry = std::move(retry);
  }
  if (stats_out) *stats_out = std::move(st);
  return m;
}

}  // namespace

TetMesh mesh_surface(const TriangleSurface& s, const Mesh3dParams& params, Mesh3dStats* stats_out) {
  if (!(params.retry_levels >= 0 && params.retry_levels <= 8))
    throw ParameterError("retry_levels must be in [0, 8], not " +
                         std::to_string(params.retry_levels));
  TetMesh m;
  with_threads(params.threads, [&] { m = mesh_surface_best(s, params, stats_out); });
  return m;
}

}  // namespace treemesh::mesh
