#pragma once
/// @file threads.h
/// The thread count of the library's parallel stages (docs/architecture.md, "Threads"): the
/// lattice, stuffing, boundary tags, quality and fidelity run on oneTBB, and their results are
/// the same, bit for bit, for every thread count. A call runs with all cores unless a caller
/// limits it: Mesh3dParams::threads for mesh_surface, or with_threads around any calls.

#include <functional>

#include "treemesh/core/export.h"

namespace treemesh {

/// The threads a request means: n >= 1 as it is but at most the cores this process may use, 0
/// as many as the enclosing with_threads allows (outside one: those cores).
/// @throws ParameterError for n < 0.
TREEMESH_API int thread_count(int threads);

/// Runs f() with at most thread_count(threads) threads for the parallel stages inside it (the
/// calling thread among them). Exceptions from f propagate. @throws ParameterError for threads < 0.
TREEMESH_API void with_threads(int threads, const std::function<void()>& f);

}  // namespace treemesh
