// `treemesh compare SURFACE [-o DIR] [--tetgen SWITCHES] [--min-size H] [--json [FILE]]`: meshes
// the same closed surface with treemesh and with TetGen (linked libtet) in one process, twice
// for TetGen (its switches as given, then with a volume bound calibrated to about our tet
// count; the bound cannot lower TetGen's count below what the input surface's own refinement
// needs), and prints one table side by side.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli_support.h"
#include "commands.h"
#include "quality_summary.h"
#include "treemesh/core/error.h"
#include "treemesh/io/histogram_png.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/check/quality.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/geometry/tet_boundary.h"
#include "treemesh/peers/tetgen_peer.h"

namespace treemesh::cli {

namespace {

struct CompareOptions {
  std::string input, out_dir, tetgen = "pq1.414", json;
  double min_size = 0;
};

struct Row {
  std::string name;
  double seconds = 0, peak_bytes = 0;
  std::size_t vertices = 0, tets = 0;
  mesh::QualityReport q;
  mesh::SurfaceDistance fid;
  mesh::Histogram radius_ratio;  ///< bins of 0.1 over [0, 1]
};

Row row(const std::string& name, const mesh::TetMesh& m, double seconds, double peak_bytes,
        const mesh::TriangleSurface& s) {
  std::vector<double> rr;
  rr.reserve(m.cells.size());
  for (const auto& q : mesh::cell_qualities(m)) rr.push_back(q.radius_ratio);
  return {name,
          seconds,
          peak_bytes,
          m.vertices.size(),
          m.cells.size(),
          mesh::quality_report(m),
          mesh::boundary_distance(m, s),
          mesh::histogram(rr, mesh::uniform_edges(0.1, 1.0))};
}

/// All six dihedral angles of every tet (the histogram PNG).
std::vector<double> all_dihedrals(const mesh::TetMesh& m) {
  std::vector<double> a;
  a.reserve(6 * m.cells.size());
  for (const auto& c : m.cells)
    for (double d : mesh::dihedral_angles(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]],
                                          m.vertices[c[3]]))
      a.push_back(d);
  return a;
}

double volume(const mesh::TetMesh& m) {
  double v = 0;
  for (const auto& q : mesh::cell_qualities(m)) v += q.measure;
  return v;
}

int run_compare(const CompareOptions& o) {
  if (!o.out_dir.empty() && !std::filesystem::is_directory(o.out_dir))
    throw IoError("cannot write to " + o.out_dir + ": not a directory");
  const mesh::TriangleSurface s = io::read_surface(o.input);
  mesh::check_closed_surface(s);

  mesh::Mesh3dParams params;
  params.min_size = o.min_size;
  PeakMemory peak;
  Stopwatch sw;
  const mesh::TetMesh ours = mesh::mesh_surface(s, params);
  const double ours_s = sw.seconds();
  const double ours_peak = peak.bytes();

  peers::TetgenStats ts;
  peak.reset();
  mesh::TetMesh tg = peers::tetgen_mesh(s, o.tetgen, &ts);
  const double tg_peak = peak.bytes();
  mesh::compute_tet_boundary(tg);  // for the fidelity measure (untimed)
  // A volume bound for about our tet count: TetGen's average tet is some fraction of the bound;
  // one untimed calibration run scales it.
  const double target = static_cast<double>(ours.cells.size());
  double a = 3.0 * volume(ours) / target;
  auto with_volume = [&](double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "a%.6g", v);
    return o.tetgen + buf;
  };
  const auto trial = peers::tetgen_mesh(s, with_volume(a));
  a *= static_cast<double>(trial.cells.size()) / target;
  const std::string matched_sw = with_volume(a);
  peers::TetgenStats ts2;
  peak.reset();
  mesh::TetMesh tg2 = peers::tetgen_mesh(s, matched_sw, &ts2);
  const double tg2_peak = peak.bytes();
  mesh::compute_tet_boundary(tg2);

  const std::vector<Row> rows{row("treemesh", ours, ours_s, ours_peak, s),
                              row("tetgen -" + o.tetgen, tg, ts.seconds, tg_peak, s),
                              row("tetgen -" + matched_sw, tg2, ts2.seconds, tg2_peak, s)};
  if (!o.out_dir.empty()) {
    const std::filesystem::path d(o.out_dir);
    io::write_mesh(ours, (d / "treemesh.vtu").string());
    io::write_mesh(tg, (d / "tetgen.vtu").string());
    io::write_mesh(tg2, (d / "tetgen-matched.vtu").string());
    io::HistogramPlot plot;
    plot.title = "Dihedral angles: " + std::filesystem::path(o.input).filename().string();
    plot.x_label = "dihedral angle (degrees)";
    io::write_histogram_png((d / "dihedrals.png").string(), plot,
                            {{"treemesh", {200, 30, 30}, all_dihedrals(ours)},
                             {"TetGen -" + o.tetgen, {30, 80, 200}, all_dihedrals(tg)},
                             {"TetGen -" + matched_sw, {40, 160, 60}, all_dihedrals(tg2)}});
  }
  if (o.json != "-") {
    std::printf("treemesh compare: %s (%zu triangles)\n", o.input.c_str(), s.triangles.size());
    std::printf("  %-36s %10s %10s %9s %10s %9s %9s %8s %10s %9s %8s\n", "mesher", "vertices",
                "tets", "seconds", "tets/s", "min dih", "max dih", "min rr", "Hausdorff", "peak MB",
                "B/tet");
    for (const auto& r : rows)
      std::printf("  %-36s %10zu %10zu %9.3f %10.0f %9.3f %9.3f %8.4f %10.3g %9.1f %8.0f\n",
                  r.name.c_str(), r.vertices, r.tets, r.seconds, r.tets / r.seconds, r.q.min_angle,
                  r.q.max_angle, r.q.min_radius_ratio, r.fid.hausdorff(), r.peak_bytes / 1e6,
                  r.peak_bytes / double(r.tets));
    std::printf("  radius ratio, %% of tets per bin:\n  %-36s", "");
    for (int k = 0; k < 10; ++k) std::printf(" %5.1f", 0.1 * k);
    std::printf("\n");
    for (const auto& r : rows) {
      std::printf("  %-36s", r.name.c_str());
      for (auto c : r.radius_ratio.counts)
        std::printf(" %5.1f", 100.0 * double(c) / double(r.tets));
      std::printf("\n");
    }
    std::printf(
        "  speed ratio (our tets/s over TetGen's): %.2f (default switches), %.2f (matched count)\n",
        (rows[0].tets / rows[0].seconds) / (rows[1].tets / rows[1].seconds),
        (rows[0].tets / rows[0].seconds) / (rows[2].tets / rows[2].seconds));
    if (!o.out_dir.empty())
      std::printf("  wrote %s/{treemesh,tetgen,tetgen-matched}.vtu and dihedrals.png\n",
                  o.out_dir.c_str());
  }
  if (!o.json.empty()) {
    Json j;
    j.add("command", "compare").add("input", o.input).add("triangles", s.triangles.size());
    for (const auto& r : rows) {
      Json e;
      e.add("vertices", r.vertices)
          .add("tets", r.tets)
          .add("seconds", r.seconds)
          .add("tets_per_s", r.tets / r.seconds)
          .add("peak_bytes", r.peak_bytes)
          .add("bytes_per_tet", r.peak_bytes / double(r.tets))
          .add("radius_ratio_histogram", r.radius_ratio.counts)
          .add("quality", quality_json(r.q))
          .add("fidelity", distance_json(r.fid, 0));
      j.add(r.name, e);
    }
    emit_json(o.json, j);
  }
  return kOk;
}

}  // namespace

std::function<int()> add_compare_command(CLI::App& app) {
  auto o = std::make_shared<CompareOptions>();
  CLI::App* c = app.add_subcommand(
      "compare", "Mesh a closed surface with treemesh and with TetGen, side by side");
  c->add_option("SURFACE", o->input, "closed surface: .off .obj .stl .ply")->required();
  c->add_option("-o,--output-dir", o->out_dir,
                "write treemesh.vtu, tetgen.vtu, tetgen-matched.vtu and dihedrals.png here");
  c->add_option("--tetgen", o->tetgen, "TetGen switches (without '-'; Q and z are added)")
      ->capture_default_str();
  c->add_option("--min-size", o->min_size, "treemesh: finest cell side (0: bounding box / 32)")
      ->capture_default_str()
      ->check(number_in(0.0, HUGE_VAL));
  c->add_option("--json", o->json, "write the table as JSON to this file ('-': stdout only)")
      ->expected(0, 1)
      ->default_str("-");
  return [o]() { return run_compare(*o); };
}

}  // namespace treemesh::cli
