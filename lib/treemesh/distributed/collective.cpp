// Errors agreed by all ranks (collective.h).
#include "treemesh/distributed/collective.h"

#include <climits>
#include <new>
#include <string>

#include "treemesh/core/error.h"

namespace treemesh::distributed {

namespace {
enum Kind : int { kNone, kParameter, kLimit, kInput, kIo, kError };
}

void collectively(MPI_Comm comm, const std::function<void()>& f) {
  int kind = kNone;
  std::string message;
  try {
    f();
  } catch (const ParameterError& e) {
    kind = kParameter, message = e.what();
  } catch (const LimitError& e) {
    kind = kLimit, message = e.what();
  } catch (const InputError& e) {
    kind = kInput, message = e.what();
  } catch (const IoError& e) {
    kind = kIo, message = e.what();
  } catch (const std::bad_alloc&) {
    kind = kError, message = "out of memory";
  } catch (const std::exception& e) {
    kind = kError, message = e.what();
  }
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const int mine = kind == kNone ? INT_MAX : rank;
  int first = INT_MAX;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == INT_MAX) return;
  int length = static_cast<int>(message.size());
  MPI_Bcast(&kind, 1, MPI_INT, first, comm);
  MPI_Bcast(&length, 1, MPI_INT, first, comm);
  message.resize(static_cast<std::size_t>(length));
  MPI_Bcast(message.data(), length, MPI_CHAR, first, comm);
  switch (kind) {
    case kParameter:
      throw ParameterError(message);
    case kLimit:
      throw LimitError(message);
    case kInput:
      throw InputError(message);
    case kIo:
      throw IoError(message);
    default:
      throw Error(message);
  }
}

}  // namespace treemesh::distributed
