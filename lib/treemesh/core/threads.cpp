// The thread count of the parallel stages (threads.h), on oneTBB's task arenas.
#include "treemesh/core/threads.h"

#include "treemesh/core/error.h"
#include "treemesh/core/parallel.h"

namespace treemesh {

int thread_count(int threads) {
  if (threads < 0) throw ParameterError("threads must be >= 0 (0: all cores)");
  return parallel::thread_count(threads);
}

void with_threads(int threads, const std::function<void()>& f) {
  parallel::with_threads(thread_count(threads), f);
}

void concurrently(const std::function<void()>& a, const std::function<void()>& b) {
  parallel::both(a, b);
}

}  // namespace treemesh
