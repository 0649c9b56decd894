#pragma once
/// @file p4est_session.h
/// libsc and p4est initialised for the lifetime of an object (docs/distributed.md): the caller
/// owns MPI (MPI_Init before, MPI_Finalize after); this class owns sc_init / p4est_init and
/// sc_finalize. Logging at SC_LP_ERROR only (not even the version banners) (the library prints
/// nothing of its own; the Debian build's default threshold would log every call).

#include <mpi.h>

namespace treemesh::distributed {

class P4estSession {
 public:
  /// Precondition: MPI initialised; one session at a time per process.
  explicit P4estSession(MPI_Comm comm);
  ~P4estSession();
  P4estSession(const P4estSession&) = delete;
  P4estSession& operator=(const P4estSession&) = delete;
};

}  // namespace treemesh::distributed
