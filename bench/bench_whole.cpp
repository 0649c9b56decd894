// treemesh-bench whole SURFACE[@MIN_SIZE]...: the whole `treemesh mesh` command against the
// whole `tetgen -pq1.414 -a<V>` command, both run as child processes, as a user times them.
//
// Ours: `treemesh mesh SURFACE -o OUT.vtu --min-size MIN_SIZE --stats OUT.json --quiet` with its
// default checks and output (and the same with -o OUT.msh); MIN_SIZE defaults to the CLI's own
// default. The CLI is $TREEMESH_CLI, else build/apps/treemesh beside this bench's build folder.
// TetGen: $TETGEN (default `tetgen` on the PATH) on a copy of SURFACE in a scratch folder (it
// writes its .node/.ele/.face beside its input). V is calibrated so that TetGen's tet count is
// within 20 % of ours: first V = 2.2 vol / n (vol, n: our mesh's volume and tet count; TetGen's
// mean tet volume is about 0.45 V), then V *= n_tetgen / n, at most 4 runs; every calibration run
// is also a measurement, and "calibrated" says whether the count came within 20 %.
//
// Times are wall clock (steady_clock around fork/exec/wait4), peak memory the child's
// ru_maxrss from wait4; best of R repeats (--repeat, default 1; with R > 1 the runs alternate
// ours / TetGen). --quick: no calibration beyond the first V (a smoke run).
//
// One JSON object per input: "case", "ours_s", "ours_msh_s", "ours_tets", "ours_peak_bytes",
// "ours_bytes_per_tet", "ours_tets_per_s", our seconds per stage from --stats ("ours_stage_*"),
// "peer": "tetgen -pq1.414 -a<V>", "peer_a", "peer_s", "peer_tets", "peer_peak_bytes",
// "peer_bytes_per_tet", "peer_tets_per_s", "ratio" = our tets/s over TetGen's (> 1: we are
// faster), "ratio_msh" the same with .msh output, "count_ratio" = peer_tets / ours_tets.
// With $TREEMESH_CLI_BASELINE (another build of the CLI), that one runs too, right after ours
// in every repeat, on a line "whole-baseline/..." of its own ("ratio" against the same TetGen
// runs, "speedup" = base_s / ours_s). Threads: ours runs with the CLI's default (all cores;
// "ours_threads" says how many) and once more with --threads 1 ("ours_1thread_s",
// "ours_1thread_peak_bytes"); "thread_speedup" = ours_1thread_s / ours_s, "ratio_1thread" the
// ratio of that single-thread run (TetGen is single-threaded; the 20x is single thread).
// Targets of issue 12: ratio >= 20, ours_bytes_per_tet <= 100, check <= 10 % of ours_s.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "treemesh/io/mesh_file.h"

namespace {

namespace fs = std::filesystem;

struct Child {
  double seconds = 0;
  double peak_bytes = 0;
};

/// Runs argv[0] with argv (PATH searched), stdout and stderr to `log`; wall time and peak RSS.
Child run_child(const std::vector<std::string>& argv, const fs::path& log) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execvp(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  rusage u{};
  if (wait4(pid, &status, 0, &u) != pid) throw std::runtime_error("wait4 failed");
  Child c;
  c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  c.peak_bytes = double(u.ru_maxrss) * 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(argv[0] + " failed (see " + log.string() + ")");
  return c;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// The number after the first "key": in `json` from `from` on (keys that occur once).
double json_number(const std::string& json, const std::string& key, std::size_t from = 0) {
  const auto at = json.find("\"" + key + "\":", from);
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

/// The mesh's tet count in the CLI's --stats: the top-level "tetrahedra", which follows the
/// nested ones ("estimate", "stuffing").
double stats_tets(const std::string& json) {
  const std::string key = "\"tetrahedra\":";
  const auto at = json.rfind(key);
  if (at == std::string::npos) return NAN;
  return std::strtod(json.c_str() + at + key.size(), nullptr);
}

/// TetGen's tet count: the first number of its .ele file.
double ele_count(const fs::path& ele) {
  std::ifstream f(ele);
  double n = NAN;
  f >> n;
  return n;
}

/// Our mesh's volume (untimed; the calibration's starting point).
double volume_of(const fs::path& vtu) {
  const auto m = treemesh::io::read_mesh<3>(vtu.string());
  double v = 0;
  for (const auto& t : m.cells) {
    const auto &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]],
               &d = m.vertices[t[3]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double x[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    v += (u[0] * (w[1] * x[2] - w[2] * x[1]) - u[1] * (w[0] * x[2] - w[2] * x[0]) +
          u[2] * (w[0] * x[1] - w[1] * x[0])) /
         6;
  }
  return v;
}

fs::path default_cli() {
  if (const char* e = std::getenv("TREEMESH_CLI")) return e;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return self.parent_path().parent_path() / "apps" / "treemesh";
}

struct Ours {
  Child run, msh;
  Child one;  // the .vtu run again with --threads 1 (run: all cores, the CLI's default)
  double tets = 0;
  std::string stats;
};

Ours run_ours(const fs::path& cli, const std::string& input, const std::string& min_size,
              const fs::path& dir, bool one_thread = true) {
  Ours o;
  std::vector<std::string> base{cli.string(), "mesh", input, "--quiet"};
  if (!min_size.empty()) base.insert(base.end(), {"--min-size", min_size});
  auto with = [&](const std::string& out) {
    auto a = base;
    a.insert(a.end(), {"-o", (dir / out).string(), "--stats", (dir / (out + ".json")).string()});
    return a;
  };
  o.run = run_child(with("ours.vtu"), dir / "ours.log");
  o.stats = slurp(dir / "ours.vtu.json");
  o.tets = stats_tets(o.stats);
  o.msh = run_child(with("ours.msh"), dir / "ours_msh.log");
  if (one_thread) {  // not for a baseline CLI, which may not know --threads
    auto one = with("ours1.vtu");
    one.insert(one.end(), {"--threads", "1"});
    o.one = run_child(one, dir / "ours1.log");
  }
  return o;
}

Child run_tetgen(const std::string& tetgen, const fs::path& copy, double a, double& tets,
                 const fs::path& dir) {
  char sw[64];
  std::snprintf(sw, sizeof sw, "-pq1.414a%.6g", a);
  const Child c = run_child({tetgen, sw, copy.string()}, dir / "tetgen.log");
  fs::path ele = copy;
  ele.replace_extension(".1.ele");
  tets = ele_count(ele);
  return c;
}

void keep_best(Child& best, const Child& c, bool first) {
  if (first || c.seconds < best.seconds) best.seconds = c.seconds;
  if (first || c.peak_bytes < best.peak_bytes) best.peak_bytes = c.peak_bytes;
}

}  // namespace

int run_whole_bench(bool quick, int repeats, const std::vector<std::string>& inputs) {
  if (inputs.empty()) {
    std::fprintf(stderr, "treemesh-bench whole: give surfaces (SURFACE[@MIN_SIZE]...)\n");
    return 2;
  }
  const fs::path cli = default_cli();
  const char* baseline = std::getenv("TREEMESH_CLI_BASELINE");
  const char* tg = std::getenv("TETGEN");
  const std::string tetgen = tg ? tg : "tetgen";
  const fs::path dir =
      fs::temp_directory_path() / ("treemesh-bench-whole-" + std::to_string(getpid()));
  fs::create_directories(dir);
  for (const std::string& arg : inputs) {
    const auto at = arg.rfind('@');
    const std::string input = at == std::string::npos ? arg : arg.substr(0, at);
    const std::string min_size = at == std::string::npos ? "" : arg.substr(at + 1);
    std::fprintf(stderr, "whole: %s: ours\n", input.c_str());
    Ours ours = run_ours(cli, input, min_size, dir);
    Ours base;
    if (baseline) {
      std::fprintf(stderr, "whole: %s: baseline %s\n", input.c_str(), baseline);
      base = run_ours(baseline, input, min_size, dir, false);
    }
    const double vol = volume_of(dir / "ours.vtu");
    const fs::path copy = dir / fs::path(input).filename();
    fs::copy_file(input, copy, fs::copy_options::overwrite_existing);
    // Calibrate V (each run measured), then the remaining repeats alternate.
    double a = 2.2 * vol / ours.tets, peer_a = a, peer_tets = 0;
    Child peer;
    int peer_runs = 0;
    for (int k = 0; k < (quick ? 1 : 4); ++k) {
      std::fprintf(stderr, "whole: %s: tetgen -a%g\n", input.c_str(), a);
      double n = 0;
      const Child c = run_tetgen(tetgen, copy, a, n, dir);
      const bool close = std::abs(n / ours.tets - 1) <= 0.2;
      if (close || k == 0 || std::abs(n / ours.tets - 1) < std::abs(peer_tets / ours.tets - 1)) {
        peer = c, peer_tets = n, peer_a = a, peer_runs = 1;
      }
      if (close) break;
      a *= n / ours.tets;
    }
    const bool calibrated = std::abs(peer_tets / ours.tets - 1) <= 0.2;
    for (int r = 1; r < repeats; ++r) {
      const Ours o = run_ours(cli, input, min_size, dir);
      keep_best(ours.run, o.run, false);
      keep_best(ours.msh, o.msh, false);
      keep_best(ours.one, o.one, false);
      if (baseline) {
        const Ours b = run_ours(baseline, input, min_size, dir, false);
        keep_best(base.run, b.run, false);
        keep_best(base.msh, b.msh, false);
      }
      double n = 0;
      keep_best(peer, run_tetgen(tetgen, copy, peer_a, n, dir), peer_runs++ == 0);
    }
    const auto seconds_at = ours.stats.find("\"seconds\"");
    const double ours_tps = ours.tets / ours.run.seconds, peer_tps = peer_tets / peer.seconds;
    std::printf(
        "{\"case\": \"whole/%s\", \"ours_s\": %.3f, \"ours_msh_s\": %.3f, "
        "\"ours_tets\": %.0f, \"ours_peak_bytes\": %.0f, \"ours_bytes_per_tet\": %.1f, "
        "\"ours_tets_per_s\": %.0f",
        fs::path(input).filename().c_str(), ours.run.seconds, ours.msh.seconds, ours.tets,
        ours.run.peak_bytes, ours.run.peak_bytes / ours.tets, ours_tps);
    for (const char* k : {"read", "refine", "lattice", "stuffing", "repair", "tags", "mesh",
                          "check", "quality", "fidelity", "write", "total"})
      std::printf(", \"ours_stage_%s_s\": %.3f", k, json_number(ours.stats, k, seconds_at));
    // The same command on one thread: the whole-process speedup of the default (all cores).
    std::printf(", \"ours_threads\": %.0f, \"ours_1thread_s\": %.3f, "
                "\"ours_1thread_peak_bytes\": %.0f, \"thread_speedup\": %.3f",
                json_number(ours.stats, "threads"), ours.one.seconds, ours.one.peak_bytes,
                ours.one.seconds / ours.run.seconds);
    std::printf(
        ", \"peer\": \"tetgen -pq1.414 -a%.6g\", \"peer_a\": %.6g, \"peer_s\": %.3f, "
        "\"peer_tets\": %.0f, \"peer_peak_bytes\": %.0f, \"peer_bytes_per_tet\": %.1f, "
        "\"peer_tets_per_s\": %.0f, \"count_ratio\": %.3f, \"ratio\": %.3f, "
        "\"ratio_msh\": %.3f, \"ratio_1thread\": %.3f, \"calibrated\": %s}\n",
        peer_a, peer_a, peer.seconds, peer_tets, peer.peak_bytes, peer.peak_bytes / peer_tets,
        peer_tps, peer_tets / ours.tets, ours_tps / peer_tps,
        ours.tets / ours.msh.seconds / peer_tps, ours.tets / ours.one.seconds / peer_tps,
        calibrated ? "true" : "false");
    if (baseline) {
      const auto at_b = base.stats.find("\"seconds\"");
      std::printf(
          "{\"case\": \"whole-baseline/%s\", \"base_cli\": \"%s\", \"base_s\": %.3f, "
          "\"base_msh_s\": %.3f, \"base_tets\": %.0f, \"base_peak_bytes\": %.0f, "
          "\"base_bytes_per_tet\": %.1f",
          fs::path(input).filename().c_str(), baseline, base.run.seconds, base.msh.seconds,
          base.tets, base.run.peak_bytes, base.run.peak_bytes / base.tets);
      for (const char* k : {"mesh", "check", "quality", "fidelity", "write", "total"})
        std::printf(", \"base_stage_%s_s\": %.3f", k, json_number(base.stats, k, at_b));
      std::printf(", \"ratio\": %.3f, \"speedup\": %.3f}\n",
                  base.tets / base.run.seconds / peer_tps, base.run.seconds / ours.run.seconds);
    }
    std::fflush(stdout);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
