// treemesh-bench mesh3d SURFACE...: the 3D mesher against TetGen (libtet, -pq1.414) on closed
// surfaces given on the command line (the corpus's bunny00, armadillo, fandisk for the issue's
// table), at about 1M of our tets.
//
// Size: one untimed treemesh run at the default size gives n0 tets; the finest side is then
// halved k times (k = 0..3) with k minimising |log(n0 4^k / 1M)| (the band around a surface grows
// about 4x per halving). --quick: the default size, no calibration (a smoke run).
//
// Every run (the calibration too) happens in a forked child process, so that its peak resident
// memory is its own: "*_peak_bytes" is the child's maximum RSS (getrusage) minus its RSS at the fork (the
// surface and the parent's heap), "*_bytes_per_tet" that over the tet count. The time is the
// library call alone (treemesh: mesh_surface, which includes building the surface index; TetGen:
// tetrahedralize), best of R repeats (default 1: these runs are long); reading the file and
// checking the surface are outside.
//
// One JSON object per input on stdout: "case", "ours_*" and "peer_*" (seconds, tets, tets_per_s,
// min/max dihedral, peak bytes, bytes per tet), "ratio" = ours tets/s over TetGen's (> 1: we are
// faster), "min_dihedral_above_peer", and our seconds per stage ("ours_refine_s", "_lattice_s",
// "_stuffing_s", "_repair_s", "_tags_s": Mesh3dStats) with the lattice's tet count.
// Targets of issue 4: ratio >= 20, ours_bytes_per_tet <= 100.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "treemesh/io/surface_reader.h"
#include "treemesh/mesh3d/mesh3d.h"
#include "treemesh/check/quality.h"
#include "treemesh/surface/surface_check.h"
#include "treemesh/peers/tetgen_peer.h"

namespace {

using treemesh::mesh::TetMesh;

struct Run {
  double seconds = 0, min_dihedral = 0, max_dihedral = 0, peak_bytes = 0;
  double tets = 0;
  double finest_side = 0;  ///< treemesh runs: the finest side used
  /// treemesh runs: seconds per stage (Mesh3dStats) and the lattice's size
  double refine_s = 0, lattice_s = 0, stuffing_s = 0, repair_s = 0, tags_s = 0;
  double lattice_tets = 0;
};

double rss_bytes() {
  std::ifstream f("/proc/self/statm");
  long pages = 0, resident = 0;
  f >> pages >> resident;
  return double(resident) * double(sysconf(_SC_PAGESIZE));
}

/// Runs `mesher` (returning the mesh and the seconds it took, and setting the finest side for
/// treemesh) in a child process, so that the parent's heap never holds a mesh (its freed pages
/// would be reused by later children and hide their growth).
Run in_child(const std::function<TetMesh(double&, Run&)>& mesher) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    Run r;
    int status = 0;
    try {
      const double base = rss_bytes();
      double s = 0;
      const TetMesh m = mesher(s, r);
      rusage u{};
      getrusage(RUSAGE_SELF, &u);
      r.seconds = s;
      r.tets = double(m.cells.size());
      r.peak_bytes = double(u.ru_maxrss) * 1024.0 - base;
      const auto q = treemesh::mesh::quality_report(m);
      r.min_dihedral = q.min_angle;
      r.max_dihedral = q.max_angle;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "treemesh-bench: mesh3d: %s\n", e.what());
      status = 1;
    }
    if (write(fd[1], &r, sizeof r) != sizeof r) status = 1;
    close(fd[1]);
    _exit(status);
  }
  close(fd[1]);
  Run r;
  const bool got = read(fd[0], &r, sizeof r) == sizeof r;
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!got || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("a measured mesher run failed");
  return r;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Run best_of(int repeats, const std::function<TetMesh(double&, Run&)>& mesher) {
  Run best;
  for (int i = 0; i < repeats; ++i) {
    const Run r = in_child(mesher);
    if (i == 0 || r.seconds < best.seconds) best = r;
  }
  return best;
}

}  // namespace

int run_mesh3d_bench(bool quick, int repeats, const std::vector<std::string>& inputs) {
  namespace mesh = treemesh::mesh;
  if (inputs.empty())
    throw std::invalid_argument("mesh3d needs surface files, e.g. ../shared/corpus/surfaces/bunny00.off");
  for (const auto& path : inputs) {
    const mesh::TriangleSurface s = treemesh::io::read_surface(path);
    mesh::check_closed_surface(s);
    const std::string name = std::filesystem::path(path).stem().string();
    std::fprintf(stderr, "treemesh-bench: mesh3d/%s: calibrating\n", name.c_str());
    mesh::Mesh3dParams p;
    int halvings = 0;
    if (!quick) {
      const Run cal = in_child([&](double&, Run& r) {
        mesh::Mesh3dStats st;
        TetMesh m = mesh::mesh_surface(s, p, &st);
        r.finest_side = st.finest_side;
        return m;
      });
      const double n0 = cal.tets;
      double best = 1e300;
      for (int k = 0; k <= 3; ++k) {
        const double miss = std::fabs(std::log(n0 * std::pow(4.0, k) / 1e6));
        if (miss < best) best = miss, halvings = k;
      }
      p.min_size = std::ldexp(cal.finest_side, -halvings);
    }
    std::fprintf(stderr, "treemesh-bench: mesh3d/%s: treemesh (min size %g)\n", name.c_str(),
                 p.min_size);
    const Run ours = best_of(repeats, [&](double& secs, Run& r) {
      mesh::Mesh3dStats st;
      const double t0 = now_s();
      TetMesh m = mesh::mesh_surface(s, p, &st);
      secs = now_s() - t0;
      r.finest_side = st.finest_side;
      r.refine_s = st.refine_s, r.lattice_s = st.lattice_s, r.stuffing_s = st.stuffing_s;
      r.repair_s = st.repair_s, r.tags_s = st.tags_s;
      r.lattice_tets = double(st.lattice_tets);
      return m;
    });
    std::fprintf(stderr, "treemesh-bench: mesh3d/%s: TetGen -pq1.414\n", name.c_str());
    const Run peer = best_of(repeats, [&](double& secs, Run&) {
      treemesh::peers::TetgenStats ts;
      TetMesh m = treemesh::peers::tetgen_mesh(s, "pq1.414", &ts);
      secs = ts.seconds;
      return m;
    });
    const double ours_rate = ours.tets / ours.seconds, peer_rate = peer.tets / peer.seconds;
    std::printf(
        "{\"case\": \"mesh3d/%s\", \"input\": \"%s\", \"triangles\": %zu, \"min_size\": %.9g, "
        "\"ours_s\": %.6g, \"ours_tets\": %.0f, \"ours_tets_per_s\": %.6g, "
        "\"ours_min_dihedral\": %.6g, \"ours_max_dihedral\": %.6g, \"ours_peak_bytes\": %.6g, "
        "\"ours_bytes_per_tet\": %.6g, \"peer\": \"TetGen -pq1.414\", \"peer_s\": %.6g, "
        "\"peer_tets\": %.0f, \"peer_tets_per_s\": %.6g, \"peer_min_dihedral\": %.6g, "
        "\"peer_max_dihedral\": %.6g, \"peer_peak_bytes\": %.6g, \"peer_bytes_per_tet\": %.6g, "
        "\"ratio\": %.6g, \"min_dihedral_above_peer\": %s, \"ours_refine_s\": %.4g, "
        "\"ours_lattice_s\": %.4g, \"ours_stuffing_s\": %.4g, \"ours_repair_s\": %.4g, "
        "\"ours_tags_s\": %.4g, \"ours_lattice_tets\": %.0f}\n",
        name.c_str(), path.c_str(), s.triangles.size(), p.min_size, ours.seconds, ours.tets,
        ours_rate, ours.min_dihedral, ours.max_dihedral, ours.peak_bytes,
        ours.peak_bytes / ours.tets, peer.seconds, peer.tets, peer_rate, peer.min_dihedral,
        peer.max_dihedral, peer.peak_bytes, peer.peak_bytes / peer.tets, ours_rate / peer_rate,
        ours.min_dihedral > peer.min_dihedral ? "true" : "false", ours.refine_s, ours.lattice_s,
        ours.stuffing_s, ours.repair_s, ours.tags_s, ours.lattice_tets);
    std::fflush(stdout);
  }
  return 0;
}
