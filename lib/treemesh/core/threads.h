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

/// Runs a() and b(), at the same time when the enclosing with_threads leaves a thread to spare
/// (with one thread: a, then b, which is skipped when a throws). Their parallel stages share the
/// threads. Both finish before it returns; if either throws, a's exception propagates if it
/// threw, else b's. For independent work only (e.g. a validator and a quality report reading
/// the same mesh).
TREEMESH_API void concurrently(const std::function<void()>& a, const std::function<void()>& b);

}  // namespace treemesh
