// The meshers, the mesh files and the quality measures for Python (treemesh._core). Each call
// does what the CLI's command does with the library (apps/treemesh/cmd_mesh.cpp,
// cmd_mesh3d.cpp): the input's checks, the mesher, then the validators (is_conforming; in 2D
// also respects_input) unless check=False; only the GIL is released around the work. Meshes go
// out as dicts of numpy arrays that own the library's vectors (treemesh/_mesh.py wraps them).
#include <nanobind/stl/map.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>

#include "common.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/respects_input.h"
#include "treemesh/core/threads.h"
#include "treemesh/fem/dof_map.h"
#include "treemesh/geometry/surface_edges.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/point_reader.h"
#include "treemesh/io/poly_reader.h"
#include "treemesh/io/quadratic_mesh_writer.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh2d/mesh2d.h"
#include "treemesh/mesh3d/boundary_choice.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/mesh3d/mesh3d_points.h"
#include "treemesh/peers/tetgen_peer.h"
#include "treemesh/pslg/pslg_check.h"
#include "treemesh/surface/surface_check.h"

namespace treemesh::python {

namespace {

using mesh::SimplexMesh;

// ---- meshes in and out ------------------------------------------------------------------------

template <int Dim>
nb::dict mesh_dict(SimplexMesh<Dim>&& m) {
  nb::dict d;
  d["dim"] = Dim;
  d["region_names"] = m.region_names;
  d["marker_names"] = m.marker_names;
  d["points"] = to_numpy(std::move(m.vertices));
  d["cells"] = to_numpy(std::move(m.cells));
  d["region"] = to_numpy(std::move(m.cell_region));
  d["boundary"] = to_numpy(std::move(m.boundary));
  d["markers"] = to_numpy(std::move(m.boundary_marker));
  return d;
}

/// The arrays of a Mesh (treemesh/_mesh.py) as the library's mesh.
struct MeshArrays {
  DoubleMatrix points;
  IndexMatrix cells;
  IntVector region;
  IndexMatrix boundary;
  IntVector markers;
  std::map<int, std::string> region_names, marker_names;

  template <int Dim>
  SimplexMesh<Dim> to_mesh() const {
    SimplexMesh<Dim> m;
    m.vertices = points_from<Dim>(points, "points");
    m.cells = indices_from<Dim + 1>(cells, m.vertices.size(), "cells");
    m.cell_region = ints_from(region, m.cells.size(), "cell region");
    m.boundary = indices_from<Dim>(boundary, m.vertices.size(), "boundary");
    m.boundary_marker = ints_from(markers, m.boundary.size(), "boundary tags");
    m.region_names = region_names;
    m.marker_names = marker_names;
    return m;
  }
};

void check_or_throw(const tree::Validation& v, const char* what) {
  if (!v.ok)
    throw CheckFailed(std::string(what) +
                      " failed (a bug; please report with the input): " + v.message);
}

// ---- 3D ---------------------------------------------------------------------------------------

stuffing::Preset preset_named(const std::string& name) {
  for (const auto& p : {stuffing::kMinDihedralSafe, stuffing::kMaxDihedralSafe,
                        stuffing::kMinDihedralUnsafe, stuffing::kMaxDihedralUnsafe})
    if (name == p.name) return p;
  throw ParameterError("unknown preset '" + name +
                       "' (min_dihedral_safe, max_dihedral_safe, min_dihedral_unsafe, "
                       "max_dihedral_unsafe)");
}

struct Mesh3dOptions {
  double min_size = 0, max_size = 0;
  int thin_levels = 0;  // local refinement near thin parts (Mesh3dParams::thin_levels)
  double max_deviation = 0;  // and where the surface bends (Mesh3dParams::max_deviation)
  bool close_features = false;  // and where feature curves come close (exact)
  int retry_levels = 2;  // exact: again with refinement where features are missed (retry_levels)
  int release_rounds = 3;  // exact: features released where tets leave the proven range
  std::string preset = "min_dihedral_safe";
  std::string boundary = "smooth";  // "": the CLI's default (mesh3d/boundary_choice.h)
  double feature_angle = 30;
  std::optional<IndexMatrix> feature_edges;
  bool smooth = false;
  bool check = true;
  int threads = 0;  // the parallel stages' threads (0: all cores)
};

/// s: the surface, for the default boundary ("": as the CLI chooses, boundary_choice.h: exact
/// with group borders, feature_edges or feature curves spaced like a designed part's); null for
/// a point set's box.
mesh::Mesh3dParams mesh3d_params(const Mesh3dOptions& o, std::size_t nv,
                                 const mesh::TriangleSurface* s = nullptr) {
  mesh::Mesh3dParams p;
  p.min_size = o.min_size;
  p.max_size = o.max_size;
  p.thin_levels = o.thin_levels;
  p.max_deviation = o.max_deviation;
  p.close_features = o.close_features;
  p.retry_levels = o.retry_levels;
  p.stuffing.preset = preset_named(o.preset);
  p.smooth = o.smooth;
  p.threads = o.threads;
  bool exact = o.boundary == "exact" || (o.boundary.empty() && s && o.feature_edges);
  if (o.boundary.empty() && s && !o.feature_edges) {  // the CLI's default (boundary_choice.h)
    mesh::FeatureParams fp;
    fp.feature_angle = o.feature_angle;
    exact = mesh::default_boundary(*s, fp, mesh::first_finest_side(*s, o.min_size)).mode ==
            mesh::BoundaryMode::exact;
  }
  if (exact) {
    p.boundary = mesh::BoundaryMode::exact;
    p.features.feature_angle = o.feature_angle;
    p.matching.release_rounds = o.release_rounds;
    if (o.feature_edges)
      p.features.user_edges = indices_from<2>(*o.feature_edges, nv, "feature_edges");
  } else if (o.boundary != "smooth" && !o.boundary.empty()) {
    throw ParameterError("boundary must be 'smooth' or 'exact', not '" + o.boundary + "'");
  } else if (o.feature_edges) {
    throw ParameterError("feature_edges needs boundary='exact'");
  }
  return p;
}

nb::dict stats3d(const mesh::Mesh3dStats& s, const stuffing::Preset& preset) {
  nb::dict d;
  d["leaves"] = s.leaves;
  d["depth"] = s.depth;
  d["finest_side"] = s.finest_side;
  d["regions"] = s.regions;
  d["non_manifold_edges"] = s.non_manifold_edges;
  d["repair_removed_tets"] = s.repair.removed_tets;
  d["proven_min_dihedral"] = preset.min_dihedral;
  d["proven_max_dihedral"] = preset.max_dihedral;
  d["feature_corners"] = s.feature_corners;
  d["feature_curves"] = s.feature_curves;
  d["thin_splits"] = s.thin_splits;
  d["deviation_splits"] = s.deviation_splits;
  d["close_feature_pieces"] = s.close_feature_pieces;
  d["smallest_side"] = s.smallest_side;
  d["refined_vertices"] = s.refined_vertices.size();
  d["feature_corners_matched"] = s.matching.corners_matched;
  d["feature_curves_matched"] = s.matching.curves_matched;
  d["thin_levels"] = s.thin_levels;
  d["retry_tried"] = s.retry.tried;
  d["retry_kept"] = s.retry.kept;
  d["released_corners"] = s.release.corners;
  d["released_curves"] = s.release.curves;
  return d;
}

nb::dict mesh_surface_py(const DoubleMatrix& vertices, const IndexMatrix& faces,
                         std::optional<IntVector> tags, std::vector<std::string> tag_names,
                         const std::string& source, const Mesh3dOptions& o,
                         nb::handle size_function, nb::handle progress) {
  mesh::TriangleSurface s;
  s.vertices = points_from<3>(vertices, "vertices");
  s.triangles = indices_from<3>(faces, s.vertices.size(), "faces");
  s.triangle_tag = tags ? ints_from(*tags, s.triangles.size(), "groups") : mesh::components(s);
  s.tag_names = std::move(tag_names);
  s.source = source;
  mesh::Mesh3dParams params = mesh3d_params(o, s.vertices.size(), &s);
  params.size_function = size_function_bridge<3>(size_function);
  params.progress = progress_bridge(progress);
  mesh::Mesh3dStats st;
  mesh::TetMesh m = without_gil([&] {
    mesh::check_closed_surface(s);
    mesh::TetMesh r;
    with_threads(o.threads, [&] {
      r = mesh::mesh_surface(s, params, &st);
      if (o.check) check_or_throw(mesh::is_conforming(r), "is_conforming");
    });
    return r;
  });
  nb::dict d = mesh_dict(std::move(m));
  nb::dict stats = stats3d(st, params.stuffing.preset);
  stats["boundary"] = params.boundary == mesh::BoundaryMode::exact ? "exact" : "smooth";
  d["stats"] = stats;
  return d;
}

nb::dict mesh_points3_py(const DoubleMatrix& points, std::optional<DoubleMatrix> domain_vertices,
                         std::optional<IndexMatrix> domain_faces, double margin,
                         bool points_as_vertices, const std::string& cavity_tetgen,
                         const Mesh3dOptions& o, nb::handle progress) {
  const std::vector<Vec<3>> pts = points_from<3>(points, "points");
  mesh::TriangleSurface domain;
  if (domain_vertices && domain_faces) {
    domain.vertices = points_from<3>(*domain_vertices, "domain vertices");
    domain.triangles = indices_from<3>(*domain_faces, domain.vertices.size(), "domain faces");
    domain.triangle_tag = mesh::components(domain);
  }
  const bool has_domain = !domain.triangles.empty();
  mesh::PointMesh3dParams pp;
  pp.mesh = mesh3d_params(o, 0);
  pp.mesh.progress = progress_bridge(progress);
  pp.margin = margin;
  pp.points_as_vertices = points_as_vertices;
  if (points_as_vertices) pp.vertices.cavity_mesher = peers::tetgen_cavity_mesher(cavity_tetgen);
  mesh::PointMesh3dStats st;
  mesh::TetMesh m = without_gil([&] {
    if (has_domain) mesh::check_closed_surface(domain);
    mesh::TetMesh r;
    with_threads(o.threads, [&] {
      r = mesh::mesh_points(pts, has_domain ? &domain : nullptr, pp, &st);
      if (o.check) check_or_throw(mesh::is_conforming(r), "is_conforming");
    });
    return r;
  });
  nb::dict d = mesh_dict(std::move(m));
  nb::dict s = stats3d(st.mesh, pp.mesh.stuffing.preset);
  s["inserted"] = st.vertices.inserted;
  s["duplicates"] = st.vertices.duplicates;
  s["outside"] = st.vertices.outside;
  d["stats"] = s;
  return d;
}

// ---- 2D ---------------------------------------------------------------------------------------

struct Mesh2dOptions {
  double max_size = 0, min_angle = 30;
  bool convex_hull = false, check = true;
  int threads = 0;  // the parallel stages' threads (0: all cores)
};

nb::dict mesh2d_run(const mesh::Pslg& pslg, const Mesh2dOptions& o, nb::handle size_function,
                    nb::handle progress) {
  mesh::Mesh2dParams params;
  params.max_size = o.max_size;
  params.min_angle = o.min_angle;
  params.convex_hull = o.convex_hull;
  params.size_function = size_function_bridge<2>(size_function);
  params.progress = progress_bridge(progress);
  mesh::Mesh2dStats st;
  mesh::TriMesh m = without_gil([&] {
    mesh::check_pslg(pslg);
    mesh::TriMesh r;
    with_threads(o.threads, [&] {
      r = mesh::mesh_pslg(pslg, params, &st);
      if (o.check) {
        check_or_throw(mesh::is_conforming(r), "is_conforming");
        check_or_throw(mesh::respects_input(r, pslg), "respects_input");
      }
    });
    return r;
  });
  nb::dict d = mesh_dict(std::move(m));
  nb::dict s;
  s["leaves"] = st.leaves;
  s["depth"] = st.depth;
  s["kept_leaves"] = st.kept_leaves;
  s["template_triangles"] = st.template_triangles;
  s["strip_triangles"] = st.strip_triangles;
  s["exact"] = st.exact;
  d["stats"] = s;
  return d;
}

/// Where the PSLG came from, for the messages of check_pslg: the file, its numbering and the
/// source line of each element (read_poly_py hands them out); for arrays, the label
/// "mesh_pslg" and 0-based numbers.
struct PslgSource {
  std::string source = "mesh_pslg";
  int first_index = 0;
  std::vector<std::size_t> vertex_line, segment_line, hole_line, region_line;
};

nb::dict mesh_pslg_py(const DoubleMatrix& vertices, const IndexMatrix& segments,
                      std::optional<IntVector> segment_markers, std::optional<DoubleMatrix> holes,
                      std::optional<DoubleMatrix> regions, const PslgSource& from,
                      const Mesh2dOptions& o, nb::handle size_function, nb::handle progress) {
  mesh::Pslg p;
  p.vertices = points_from<2>(vertices, "vertices");
  p.vertex_markers.assign(p.vertices.size(), 0);
  p.vertex_line.assign(p.vertices.size(), 0);
  p.segments = indices_from<2>(segments, p.vertices.size(), "segments");
  p.segment_markers = segment_markers ? ints_from(*segment_markers, p.segments.size(), "markers")
                                      : std::vector<int>(p.segments.size(), 0);
  p.segment_line.assign(p.segments.size(), 0);
  if (holes) p.holes = points_from<2>(*holes, "holes");
  p.hole_line.assign(p.holes.size(), 0);
  if (regions) {
    if (regions->shape(1) != 4)
      throw InputError("regions must have 4 columns (x, y, region, max_area), not " +
                       std::to_string(regions->shape(1)));
    for (std::size_t i = 0; i < regions->shape(0); ++i) {
      const double* r = regions->data() + 4 * i;
      p.regions.push_back({{r[0], r[1]}, r[2], r[3]});
    }
  }
  p.region_line.assign(p.regions.size(), 0);
  p.source = from.source;
  p.first_index = from.first_index;
  const auto lines = [](std::vector<std::size_t>& to, const std::vector<std::size_t>& given) {
    if (given.size() == to.size()) to = given;
  };
  lines(p.vertex_line, from.vertex_line);
  lines(p.segment_line, from.segment_line);
  lines(p.hole_line, from.hole_line);
  lines(p.region_line, from.region_line);
  return mesh2d_run(p, o, size_function, progress);
}

nb::dict mesh_points2_py(const DoubleMatrix& points, double margin, const Mesh2dOptions& o,
                         nb::handle progress) {
  const mesh::Pslg p = mesh::pslg_for_points(points_from<2>(points, "points"), margin);
  return mesh2d_run(p, o, nb::none(), progress);
}

// ---- files ------------------------------------------------------------------------------------

nb::dict read_mesh_py(const std::string& path) {
  const int dim = without_gil([&] { return io::mesh_file_dimension(path); });
  if (dim == 2) return mesh_dict(without_gil([&] { return io::read_mesh<2>(path); }));
  return mesh_dict(without_gil([&] { return io::read_mesh<3>(path); }));
}

nb::dict read_surface_py(const std::string& path) {
  mesh::TriangleSurface s = without_gil([&] { return io::read_surface(path); });
  nb::dict d;
  d["tag_names"] = s.tag_names;
  d["vertices"] = to_numpy(std::move(s.vertices));
  d["faces"] = to_numpy(std::move(s.triangles));
  d["groups"] = to_numpy(std::move(s.triangle_tag));
  return d;
}

nb::dict read_poly_py(const std::string& path) {
  mesh::Pslg p = without_gil([&] { return io::read_poly(path); });
  std::vector<std::array<double, 4>> regions;
  for (const auto& r : p.regions)
    regions.push_back({r.point[0], r.point[1], r.attribute, r.max_area});
  nb::dict d;
  d["vertices"] = to_numpy(std::move(p.vertices));
  d["segments"] = to_numpy(std::move(p.segments));
  d["segment_markers"] = to_numpy(std::move(p.segment_markers));
  d["holes"] = to_numpy(std::move(p.holes));
  d["regions"] = to_numpy(std::move(regions));
  PslgSource from{p.source,
                  p.first_index,
                  std::move(p.vertex_line),
                  std::move(p.segment_line),
                  std::move(p.hole_line),
                  std::move(p.region_line)};
  d["source"] = from;
  return d;
}

nb::dict read_points_py(const std::string& path) {
  io::PointSet ps = without_gil([&] { return io::read_points(path); });
  nb::dict d;
  d["dim"] = ps.dim;
  d["points"] = to_numpy(std::move(ps.points));
  return d;
}

/// Order 1: io::write_mesh; order 2: the 6/10-node mesh with straight edge midpoints
/// (io::write_quadratic_mesh; the CLI also curves 3D boundary midpoints onto its input surface,
/// which a Mesh does not keep).
template <int Dim>
void write_order(const SimplexMesh<Dim>& m, const std::string& path, int order,
                 const io::MeshWriteOptions& opt) {
  if (order != 1 && order != 2)
    throw ParameterError("order must be 1 or 2, not " + std::to_string(order));
  without_gil([&] {
    if (order == 1) return io::write_mesh(m, path, opt);
    io::write_quadratic_mesh<Dim>(m, fem::make_dof_map(m, 2), path);
  });
}

void write_mesh_py(const std::string& path, const MeshArrays& a, bool boundary_file,
                   bool quality_data, int order) {
  const io::MeshWriteOptions opt{.boundary_file = boundary_file, .quality_data = quality_data};
  if (a.points.shape(1) == 2)
    write_order(a.to_mesh<2>(), path, order, opt);
  else
    write_order(a.to_mesh<3>(), path, order, opt);
}

// ---- quality ----------------------------------------------------------------------------------

template <int Dim>
nb::dict quality_dict(const SimplexMesh<Dim>& m) {
  mesh::QualityReport q;
  std::vector<mesh::CellQuality> cq;
  without_gil([&] {
    q = mesh::quality_report(m);
    cq = mesh::cell_qualities(m);
  });
  std::vector<double> min_angle(cq.size()), max_angle(cq.size()), ratio(cq.size());
  for (std::size_t c = 0; c < cq.size(); ++c)
    min_angle[c] = cq[c].min_angle, max_angle[c] = cq[c].max_angle, ratio[c] = cq[c].radius_ratio;
  nb::dict d;
  d["cells"] = q.cells;
  d["degenerate"] = q.degenerate;
  d["inverted"] = q.inverted;
  d["min_angle"] = q.min_angle;
  d["max_angle"] = q.max_angle;
  d["mean_min_angle"] = q.mean_min_angle;
  d["min_radius_ratio"] = q.min_radius_ratio;
  d["mean_radius_ratio"] = q.mean_radius_ratio;
  d["max_aspect_ratio"] = q.max_aspect_ratio;
  d["histogram_edges"] = q.min_angle_histogram.edges;
  d["histogram_counts"] = q.min_angle_histogram.counts;
  d["cell_min_angle"] = to_numpy(std::move(min_angle));
  d["cell_max_angle"] = to_numpy(std::move(max_angle));
  d["cell_radius_ratio"] = to_numpy(std::move(ratio));
  return d;
}

nb::dict quality_py(const MeshArrays& a) {
  if (a.points.shape(1) == 2) return quality_dict(a.to_mesh<2>());
  return quality_dict(a.to_mesh<3>());
}

std::string conformity_py(const MeshArrays& a) {
  const tree::Validation v = a.points.shape(1) == 2 ? mesh::is_conforming(a.to_mesh<2>())
                                                    : mesh::is_conforming(a.to_mesh<3>());
  return v.ok ? std::string() : v.message;
}

}  // namespace

void bind_mesh(nb::module_& m) {
  nb::class_<Mesh3dOptions>(m, "_Mesh3dOptions")
      .def(nb::init<>())
      .def_rw("min_size", &Mesh3dOptions::min_size)
      .def_rw("max_size", &Mesh3dOptions::max_size)
      .def_rw("thin_levels", &Mesh3dOptions::thin_levels)
      .def_rw("max_deviation", &Mesh3dOptions::max_deviation)
      .def_rw("close_features", &Mesh3dOptions::close_features)
      .def_rw("retry_levels", &Mesh3dOptions::retry_levels)
      .def_rw("release_rounds", &Mesh3dOptions::release_rounds)
      .def_rw("preset", &Mesh3dOptions::preset)
      .def_rw("boundary", &Mesh3dOptions::boundary)
      .def_rw("feature_angle", &Mesh3dOptions::feature_angle)
      .def_rw("feature_edges", &Mesh3dOptions::feature_edges)
      .def_rw("smooth", &Mesh3dOptions::smooth)
      .def_rw("check", &Mesh3dOptions::check)
      .def_rw("threads", &Mesh3dOptions::threads);
  nb::class_<Mesh2dOptions>(m, "_Mesh2dOptions")
      .def(nb::init<>())
      .def_rw("max_size", &Mesh2dOptions::max_size)
      .def_rw("min_angle", &Mesh2dOptions::min_angle)
      .def_rw("convex_hull", &Mesh2dOptions::convex_hull)
      .def_rw("check", &Mesh2dOptions::check)
      .def_rw("threads", &Mesh2dOptions::threads);
  nb::class_<PslgSource>(m, "_PslgSource")
      .def(nb::init<>())
      .def_ro("source", &PslgSource::source)
      .def_ro("first_index", &PslgSource::first_index);
  nb::class_<MeshArrays>(m, "_MeshArrays")
      .def(nb::init<>())
      .def_rw("points", &MeshArrays::points)
      .def_rw("cells", &MeshArrays::cells)
      .def_rw("region", &MeshArrays::region)
      .def_rw("boundary", &MeshArrays::boundary)
      .def_rw("markers", &MeshArrays::markers)
      .def_rw("region_names", &MeshArrays::region_names)
      .def_rw("marker_names", &MeshArrays::marker_names);
  m.def("mesh_surface", &mesh_surface_py, nb::arg("vertices"), nb::arg("faces"),
        nb::arg("groups").none(), nb::arg("group_names"), nb::arg("source"), nb::arg("options"),
        nb::arg("size_function").none(), nb::arg("progress").none());
  m.def("mesh_points3", &mesh_points3_py, nb::arg("points"), nb::arg("domain_vertices").none(),
        nb::arg("domain_faces").none(), nb::arg("margin"), nb::arg("points_as_vertices"),
        nb::arg("cavity_tetgen"), nb::arg("options"), nb::arg("progress").none());
  m.def("mesh_pslg", &mesh_pslg_py, nb::arg("vertices"), nb::arg("segments"),
        nb::arg("segment_markers").none(), nb::arg("holes").none(), nb::arg("regions").none(),
        nb::arg("source"), nb::arg("options"), nb::arg("size_function").none(),
        nb::arg("progress").none());
  m.def("mesh_points2", &mesh_points2_py, nb::arg("points"), nb::arg("margin"), nb::arg("options"),
        nb::arg("progress").none());
  m.def("read_mesh", &read_mesh_py, nb::arg("path"));
  m.def("read_surface", &read_surface_py, nb::arg("path"));
  m.def("read_poly", &read_poly_py, nb::arg("path"));
  m.def("read_points", &read_points_py, nb::arg("path"));
  m.def(
      "mesh_file_dimension",
      [](const std::string& p) { return without_gil([&] { return io::mesh_file_dimension(p); }); },
      nb::arg("path"));
  m.def("write_mesh", &write_mesh_py, nb::arg("path"), nb::arg("mesh"), nb::arg("boundary_file"),
        nb::arg("quality_data"), nb::arg("order"));
  m.def("quality", &quality_py, nb::arg("mesh"));
  m.def("conformity", &conformity_py, nb::arg("mesh"));
}

}  // namespace treemesh::python
