// `treemesh tree INPUT -o OUT.vtu`: point set -> quadtree/octree -> optional 2:1 balance ->
// validators -> .vtu (leaves) + _points.vtu (points) + .pvd (both), with a summary and optional JSON stats.
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "cli_support.h"
#include "commands.h"
#include "treemesh/io/point_reader.h"
#include "treemesh/io/vtk_collection.h"
#include "treemesh/io/vtu_tree_writer.h"
#include "treemesh/tree/balance.h"
#include "treemesh/tree/orthtree.h"
#include "treemesh/tree/validate.h"

namespace treemesh::cli {

namespace {

struct TreeOptions {
  std::string input, output, stats;
  unsigned capacity = 1;
  int max_depth = 32;
  std::string balance = "none";
  bool quiet = false, no_points = false, no_check = false;
};

template <int Dim>
int run_tree(const TreeOptions& o, const io::PointSet& ps, double read_s) {
  Progress progress(o.quiet);
  std::vector<Vec<Dim>> pts(ps.points.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int a = 0; a < Dim; ++a) pts[i][a] = ps.points[i][a];

  tree::OrthtreeParams params;
  params.capacity = o.capacity;
  params.max_depth = o.max_depth;
  params.progress = progress.callback();
  Stopwatch sw_tree;
  auto t = tree::Orthtree<Dim>::build(pts, params);
  const double tree_s = sw_tree.seconds();
  progress.done();
  const std::size_t nodes_before = t.node_count();
  const std::size_t leaves_before = t.leaf_count();
  const int depth_before = t.depth();

  tree::BalanceStats bs;
  double balance_s = 0;
  const bool balanced = o.balance != "none";
  tree::BalanceKind kind = tree::BalanceKind::face;
  if (balanced) {
    kind = tree::parse_balance_kind(o.balance);
    Stopwatch sw;
    bs = tree::balance(t, {.kind = kind, .progress = progress.callback()});
    balance_s = sw.seconds();
    progress.done();
  }

  double check_s = 0;
  tree::Validation valid, bal;
  if (!o.no_check) {
    Stopwatch sw;
    valid = tree::is_valid(t);
    if (balanced) bal = tree::is_balanced(t, kind);
    check_s = sw.seconds();
  }

  Stopwatch sw_write;
  const std::string points_out = o.no_points ? std::string() : io::points_path_for(o.output);
  if (valid.ok && bal.ok) io::write_tree_vtu(t, o.output, points_out, progress.callback());
  progress.done();
  const double write_s = sw_write.seconds();

  const std::size_t leaves = t.leaf_count();
  const int depth = t.depth();
  const double total_s = read_s + tree_s + balance_s + check_s + write_s;
  if (!o.quiet) {
    std::printf("treemesh tree: %s (%dD, %zu points)\n", o.input.c_str(), Dim, pts.size());
    std::printf("  %-8s %8.3f s  %zu nodes, %zu leaves, depth %d (capacity %u, max depth %d)\n",
                "tree", tree_s, nodes_before, leaves_before, depth_before, o.capacity,
                o.max_depth);
    if (balanced)
      std::printf("  %-8s %8.3f s  %zu nodes, %zu leaves, depth %d (%s, %zu splits)\n",
                  "balance", balance_s, bs.nodes_after, leaves, depth, o.balance.c_str(),
                  bs.splits);
    if (!o.no_check)
      std::printf("  %-8s %8.3f s  is_valid %s%s%s\n", "checks", check_s,
                  valid.ok ? "ok" : "FAILED", balanced ? ", is_balanced " : "",
                  balanced ? (bal.ok ? "ok" : "FAILED") : "");
    if (valid.ok && bal.ok) {
      const std::string pvd = points_out.empty() ? std::string() : io::collection_path_for(o.output);
      std::printf("  %-8s %8.3f s  %s%s%s%s%s\n", "output", write_s, o.output.c_str(),
                  points_out.empty() ? "" : " + ", points_out.c_str(), pvd.empty() ? "" : " + ",
                  pvd.c_str());
      std::printf("  total %.3f s. Open in ParaView: paraview %s\n", total_s,
                  (pvd.empty() ? o.output : pvd).c_str());
    }
  }
  if (!o.stats.empty()) {
    Json sec;
    sec.add("read", read_s).add("tree", tree_s).add("balance", balance_s).add("check", check_s)
        .add("write", write_s).add("total", total_s);
    Json j;
    j.add("command", "tree").add("input", o.input).add("dim", Dim)
        .add("points", static_cast<long long>(pts.size())).add("capacity", o.capacity)
        .add("max_depth", o.max_depth).add("balance", o.balance)
        .add("nodes_before_balance", static_cast<long long>(nodes_before))
        .add("leaves_before_balance", static_cast<long long>(leaves_before))
        .add("nodes", static_cast<long long>(t.node_count()))
        .add("leaves", static_cast<long long>(leaves)).add("depth", depth)
        .add("splits", static_cast<long long>(bs.splits)).add("root_side", t.side())
        .add("checked", !o.no_check).add("is_valid", valid.ok);
    if (balanced) j.add("is_balanced", bal.ok);
    if (!valid.ok) j.add("is_valid_message", valid.message);
    if (!bal.ok) j.add("is_balanced_message", bal.message);
    std::vector<std::string> outs;
    if (valid.ok && bal.ok) {
      outs.push_back(o.output);
      if (!points_out.empty()) {
        outs.push_back(points_out);
        outs.push_back(io::collection_path_for(o.output));
      }
    }
    j.add("outputs", outs).add("seconds", sec);
    write_text_file(o.stats, j.str() + "\n");
  }
  if (!valid.ok || !bal.ok) {
    std::cerr << "treemesh: internal check failed (no output written): "
              << (valid.ok ? bal.message : valid.message) << "\n";
    return kCheckFailed;
  }
  return kOk;
}

}  // namespace

std::function<int()> add_tree_command(CLI::App& app) {
  auto o = std::make_shared<TreeOptions>();
  CLI::App* c = app.add_subcommand(
      "tree", "Build a quadtree/octree of a point set, optionally 2:1 balance it, write .vtu");
  c->add_option("INPUT", o->input, "point file: .xyz .txt .csv .node .ply")->required();
  c->add_option("-o,--output", o->output, "output .vtu (leaves); points go to OUT_points.vtu, both into OUT.pvd")
      ->required();
  c->add_option("-k,--capacity", o->capacity, "bucket capacity k: max points per leaf")
      ->capture_default_str()->check(CLI::Range(1u, 1u << 30));
  c->add_option("-d,--max-depth", o->max_depth, "maximum depth of a leaf")
      ->capture_default_str()->check(CLI::Range(0, 62));
  c->add_option("-b,--balance", o->balance, "2:1 balance kind")
      ->capture_default_str()->check(CLI::IsMember({"none", "face", "face_edge", "corner"}));
  c->add_option("--stats", o->stats, "write the summary as JSON to this file");
  c->add_flag("-q,--quiet", o->quiet, "no summary and no progress");
  c->add_flag("--no-points", o->no_points, "do not write OUT_points.vtu (nor OUT.pvd)");
  c->add_flag("--no-check", o->no_check, "skip the validators is_valid / is_balanced");
  return [o]() {
    // Fail before any work when an output cannot be written (nothing is left half-written).
    check_output_directory(o->output);
    if (!o->no_points) check_output_directory(io::points_path_for(o->output));
    if (!o->stats.empty()) check_output_directory(o->stats);
    Stopwatch sw;
    const io::PointSet ps = io::read_points(o->input);
    const double read_s = sw.seconds();
    return ps.dim == 2 ? run_tree<2>(*o, ps, read_s) : run_tree<3>(*o, ps, read_s);
  };
}

}  // namespace treemesh::cli
