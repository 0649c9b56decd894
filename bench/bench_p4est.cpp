// p4est's 2:1 balance on the leaves of a linear octree, for `treemesh-bench balance`: the same
// tree built as a p8est forest of one tree (the unit cube) on one MPI rank, then
// p8est_balance(P8EST_CONNECT_FACE) timed on a fresh copy per repeat. Compiled against
// Debian's p4est when bench/CMakeLists.txt finds it (TREEMESH_BENCH_P4EST); otherwise the
// function reports that p4est is not available.
#include "bench_p4est.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

#ifdef TREEMESH_BENCH_P4EST
#include <mpi.h>
#include <p8est.h>
#include <p8est_bits.h>
extern "C" {  // Debian's p4est 2.2: this header lacks the C++ guards of the others
#include <p8est_build.h>
}
#include <p8est_extended.h>
#include <p8est_ghost.h>
#endif

#ifdef TREEMESH_BENCH_P4EST

namespace {

/// MPI, libsc and p4est, initialised at the first use and finalised at exit (one rank, no log).
class P4estSession {
 public:
  static void ensure() { static P4estSession s; }

 private:
  P4estSession() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      MPI_Init(nullptr, nullptr);
      own_mpi_ = true;
    }
    sc_init(sc_MPI_COMM_WORLD, 0, 0, nullptr, SC_LP_SILENT);
    p4est_init(nullptr, SC_LP_SILENT);
  }
  ~P4estSession() {
    sc_finalize();
    if (own_mpi_) MPI_Finalize();
  }
  bool own_mpi_ = false;
};

/// The forest whose leaves are t's (t's leaves tile the root in Morton order, which is p4est's
/// order within a tree: child id x + 2 y + 4 z in both).
p8est_t* forest_of(const treemesh::tree::LinearOctree& t, p8est_connectivity_t* conn) {
  p8est_t* root = p8est_new(sc_MPI_COMM_WORLD, conn, 0, nullptr, nullptr);
  p8est_build_t* b = p8est_build_new(root, 0, nullptr, nullptr);
  for (std::size_t i = 0; i < t.leaf_count(); ++i) {
    const auto c = t.leaf_coord(i);
    const int l = t.leaf_level(i);
    p8est_quadrant_t q;
    P8EST_QUADRANT_INIT(&q);
    q.x = static_cast<p4est_qcoord_t>(c[0] << (P8EST_MAXLEVEL - l));
    q.y = static_cast<p4est_qcoord_t>(c[1] << (P8EST_MAXLEVEL - l));
    q.z = static_cast<p4est_qcoord_t>(c[2] << (P8EST_MAXLEVEL - l));
    q.level = static_cast<std::int8_t>(l);
    p8est_build_add(b, 0, &q);
  }
  p8est_t* f = p8est_build_complete(b);
  p8est_destroy(root);
  return f;
}

}  // namespace

constexpr std::size_t kCheckedOctants = 4'000'000;

int p4est_max_level() { return P8EST_QMAXLEVEL; }

P4estBalance time_p4est_balance(const treemesh::tree::LinearOctree& t, int repeats) {
  P4estBalance r;
  if (t.depth() > P8EST_QMAXLEVEL) {
    r.note = "tree depth " + std::to_string(t.depth()) + " exceeds p8est's " +
             std::to_string(P8EST_QMAXLEVEL);
    return r;
  }
  P4estSession::ensure();
  p8est_connectivity_t* conn = p8est_connectivity_new_unitcube();
  p8est_t* base = forest_of(t, conn);
  r.available = true;
  r.note = "p8est_balance P8EST_CONNECT_FACE, 1 rank";
  r.leaves_before = static_cast<std::size_t>(base->global_num_quadrants);
  for (int i = 0; i < repeats; ++i) {
    p8est_t* f = p8est_copy(base, 0);
    const auto t0 = std::chrono::steady_clock::now();
    p8est_balance(f, P8EST_CONNECT_FACE, nullptr);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.seconds = std::min(r.seconds, s);
    if (i == 0) {
      r.leaves_after = static_cast<std::size_t>(f->global_num_quadrants);
      // p8est_is_balanced searches every neighbour (minutes at 40M octants): smaller trees only.
      r.balanced_checked = r.leaves_after <= kCheckedOctants;
      r.balanced = r.balanced_checked && p8est_is_balanced(f, P8EST_CONNECT_FACE) != 0;
    }
    p8est_destroy(f);
  }
  p8est_destroy(base);
  p8est_connectivity_destroy(conn);
  return r;
}

#else

int p4est_max_level() { return 0; }

P4estBalance time_p4est_balance(const treemesh::tree::LinearOctree&, int) {
  P4estBalance r;
  r.note = "not built (p4est/MPI not found by bench/CMakeLists.txt)";
  return r;
}

#endif
