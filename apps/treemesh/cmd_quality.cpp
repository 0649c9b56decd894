// `treemesh quality MESH [--json]`: quality report of any .vtu, .msh, .node/.ele or .mesh mesh,
// ours or not, with the conformity validator's verdict.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>

#include "cli_support.h"
#include "commands.h"
#include "quality_summary.h"
#include "treemesh/fem/jacobian_condition.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/check/conformity.h"
#include "treemesh/check/quality.h"
#include "treemesh/core/threads.h"

namespace treemesh::cli {

namespace {

struct QualityOptions {
  std::string input, json;
  double bin_width = 5.0;
  bool no_check = false;
  int threads = 0;  // the parallel stages' threads (0: all cores)
};

template <int Dim>
int run_quality(const QualityOptions& o) {
  Stopwatch sw;
  const mesh::SimplexMesh<Dim> m = io::read_mesh<Dim>(o.input);
  mesh::QualityParams qp;
  qp.angle_bin_width = o.bin_width;
  const mesh::QualityReport q = mesh::quality_report(m, qp);
  // The FEM shape measure: the element Jacobian's condition number (1 = regular simplex).
  const std::vector<double> kappa = fem::jacobian_conditions(m);
  double kappa_max = 0, kappa_mean = 0;
  for (double k : kappa) kappa_max = std::max(kappa_max, k), kappa_mean += k / double(kappa.size());
  tree::Validation conf;
  if (!o.no_check) {
    mesh::ConformityParams cp;
    cp.allow_unreferenced_vertices = true;  // foreign meshes often carry them
    conf = mesh::is_conforming(m, cp);
  }
  const double s = sw.seconds();
  if (o.json.empty() || o.json != "-") {
    std::printf("treemesh quality: %s (%dD, %zu vertices, %zu %s, %zu boundary facets)\n",
                o.input.c_str(), Dim, m.vertices.size(), m.cells.size(),
                Dim == 2 ? "triangles" : "tetrahedra", m.boundary.size());
    print_quality(q);
    std::printf("  Jacobian condition number (FEM shape measure, 1 = regular): max %.4g, mean %.4g\n",
                kappa_max, kappa_mean);
    if (!o.no_check)
      std::printf("  is_conforming %s%s%s\n", conf.ok ? "ok" : "FAILED: ", conf.ok ? "" : "",
                  conf.ok ? "" : conf.message.c_str());
    std::printf("  %.3f s\n", s);
  }
  if (!o.json.empty()) {
    Json j;
    j.add("command", "quality").add("input", o.input).add("dim", Dim)
        .add("boundary_facets", m.boundary.size()).add("quality", quality_json(q))
        .add("jacobian_condition_max", kappa_max).add("jacobian_condition_mean", kappa_mean)
        .add("checked", !o.no_check).add("is_conforming", conf.ok);
    if (!conf.ok) j.add("is_conforming_message", conf.message);
    emit_json(o.json, j);
  }
  return conf.ok ? kOk : kCheckFailed;
}

}  // namespace

std::function<int()> add_quality_command(CLI::App& app) {
  auto o = std::make_shared<QualityOptions>();
  CLI::App* c = app.add_subcommand(
      "quality", "Quality report (angles, radius ratio, histogram) and conformity of a mesh");
  c->add_option("MESH", o->input, "mesh: .vtu .msh (4.1/2.2 ASCII) .node/.ele .mesh")
      ->required();
  c->add_option("--json", o->json, "write the report as JSON to this file ('-': stdout only)")
      ->expected(0, 1)->default_str("-");
  c->add_option("--bin-width", o->bin_width, "histogram bin width, degrees")
      ->capture_default_str()->check(number_in(0.01, 180.0));
  c->add_flag("--no-check", o->no_check, "skip the conformity validator");
  c->add_option("--threads", o->threads, "threads of the quality report (0: all cores)")
      ->default_str("0")->check(number_in(0, 1024));
  return [o]() {
    int rc = kOk;
    with_threads(o->threads, [&] {
      rc = io::mesh_file_dimension(o->input) == 2 ? run_quality<2>(*o) : run_quality<3>(*o);
    });
    return rc;
  };
}

}  // namespace treemesh::cli
