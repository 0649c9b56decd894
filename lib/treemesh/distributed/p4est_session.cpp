// libsc / p4est set-up and tear-down (p4est_session.h).
#include "treemesh/distributed/p4est_session.h"

#include <p4est_base.h>
#include <sc.h>

namespace treemesh::distributed {

P4estSession::P4estSession(MPI_Comm comm) {
  // No signal handlers, no backtraces: errors are the caller's to report.
  sc_init(comm, 0, 0, nullptr, SC_LP_ERROR);
  p4est_init(nullptr, SC_LP_ERROR);
}

P4estSession::~P4estSession() { sc_finalize(); }

}  // namespace treemesh::distributed
