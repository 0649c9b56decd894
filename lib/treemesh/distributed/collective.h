#pragma once
/// @file collective.h
/// Errors agreed by all ranks (docs/distributed.md, "Errors"): a stage that throws on one rank
/// while the others go on to the next collective call would hang them all. `collectively(comm,
/// f)` runs f on every rank, and if it threw anywhere, every rank throws the exception of the
/// lowest failing rank, with its message and its type (ParameterError, LimitError, InputError,
/// IoError, Error; anything else becomes Error). Collective.

#include <mpi.h>

#include <functional>

namespace treemesh::distributed {

void collectively(MPI_Comm comm, const std::function<void()>& f);

}  // namespace treemesh::distributed
