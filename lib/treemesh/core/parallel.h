#pragma once
/// @file parallel.h
/// Deterministic parallel loops on oneTBB (internal: not installed; docs/architecture.md,
/// "Threads"). The rule: the output of every parallel stage is the serial output, bit for bit,
/// for every thread count. So work is split into fixed chunks whose bounds depend on the input
/// size only (never on the thread count), chunk results are combined in chunk order (or are
/// exact: integer counts, min, max), and when chunks throw, the exception of the lowest chunk is
/// the one rethrown (the error the serial loop would have met first).
///
///   with_threads(n, f)   runs f with at most n threads (0: as many as the current arena, all
///                        cores outside one); the loops below, called inside f, use that arena
///   for_chunks(n, g, f)  f(begin, end) on the chunks [k g, min(n, (k + 1) g)) in parallel
///   ordered(n, g, p, c)  p(begin, end) -> T in parallel, c(T&&, begin, end) on one thread at a
///                        time in chunk order (a TBB pipeline; a bounded window of chunks alive)
///   both(a, b)           a() and b() concurrently when the arena has a thread to spare (each
///                        may run parallel loops itself); a's exception first

#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstddef>
#include <exception>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace treemesh::parallel {

/// The thread count for a request: n >= 1 as it is but at most the cores this process may use
/// (more would only oversubscribe them, and TBB would print a warning), 0 (or less) the current
/// arena's (outside any with_threads: those cores).
inline int thread_count(int requested) {
  if (requested < 1) return tbb::this_task_arena::max_concurrency();
  return std::min(requested, tbb::info::default_concurrency());
}

/// Runs f() in an arena of thread_count(threads) threads (the calling thread among them).
template <class F>
decltype(auto) with_threads(int threads, F&& f) {
  tbb::task_arena arena(thread_count(threads));
  return arena.execute(std::forward<F>(f));
}

/// The number of chunks of `grain` covering [0, n).
inline std::size_t chunk_count(std::size_t n, std::size_t grain) { return (n + grain - 1) / grain; }

/// f(begin, end) for every chunk of `grain` items of [0, n), in parallel. If chunks throw, all
/// chunks still finish and the exception of the lowest throwing chunk is rethrown.
template <class F>
void for_chunks(std::size_t n, std::size_t grain, F&& f) {
  const std::size_t chunks = chunk_count(n, grain);
  if (chunks == 0) return;
  std::vector<std::exception_ptr> errors(chunks);
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, chunks, 1),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t k = r.begin(); k < r.end(); ++k) {
          try {
            f(k * grain, std::min(n, (k + 1) * grain));
          } catch (...) {
            errors[k] = std::current_exception();
          }
        }
      },
      tbb::simple_partitioner());
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

/// a() and b(), concurrently when the arena allows; both finish, and if either throws, a's
/// exception is rethrown if it threw, else b's. With one thread: a(), then b() (not run when a
/// throws).
template <class A, class B>
void both(A&& a, B&& b) {
  if (tbb::this_task_arena::max_concurrency() < 2) {
    a();  // an exception from a: b is not needed
    b();
    return;
  }
  std::exception_ptr ea, eb;
  auto guarded = [](auto& f, std::exception_ptr& e) {
    try {
      f();
    } catch (...) {
      e = std::current_exception();
    }
  };
  tbb::parallel_invoke([&] { guarded(a, ea); }, [&] { guarded(b, eb); });
  if (ea) std::rethrow_exception(ea);
  if (eb) std::rethrow_exception(eb);
}

/// produce(begin, end) -> T for the chunks of `grain` items of [0, n) in parallel (at most
/// `window` chunks alive at once), consume(T&&, begin, end) in chunk order, one at a time (on any
/// of the arena's threads). An exception in produce is rethrown when its chunk's turn to be
/// consumed comes: the chunks before it are consumed first, as in the serial loop.
template <class T, class P, class C>
void ordered(std::size_t n, std::size_t grain, P&& produce, C&& consume, std::size_t window = 0) {
  struct Item {
    std::size_t begin = 0, end = 0;
    std::optional<T> value;
    std::exception_ptr error;
  };
  const std::size_t chunks = chunk_count(n, grain);
  if (chunks == 0) return;
  if (window == 0) window = 4 * static_cast<std::size_t>(tbb::this_task_arena::max_concurrency());
  // A token's slot: the live chunks are consecutive (taken and consumed in order) and at most
  // `window`, so chunk k's slot k % window is free when k is taken; nothing leaks on a throw.
  std::vector<Item> slots(std::min(window, chunks));
  std::size_t next = 0;
  tbb::parallel_pipeline(
      slots.size(),
      tbb::make_filter<void, Item*>(tbb::filter_mode::serial_in_order,
                                    [&](tbb::flow_control& fc) -> Item* {
                                      if (next == chunks) {
                                        fc.stop();
                                        return nullptr;
                                      }
                                      Item* it = &slots[next % slots.size()];
                                      it->begin = next * grain;
                                      it->end = std::min(n, (next + 1) * grain);
                                      ++next;
                                      return it;
                                    }) &
          tbb::make_filter<Item*, Item*>(tbb::filter_mode::parallel,
                                         [&](Item* it) {
                                           try {
                                             it->value.emplace(produce(it->begin, it->end));
                                           } catch (...) {
                                             it->error = std::current_exception();
                                           }
                                           return it;
                                         }) &
          tbb::make_filter<Item*, void>(tbb::filter_mode::serial_in_order, [&](Item* it) {
            if (it->error) std::rethrow_exception(it->error);
            consume(std::move(*it->value), it->begin, it->end);
            it->value.reset();
          }));
}

/// Is this the thread that called into the library (for progress callbacks, which the library
/// promises to call from that thread only)?
class CallerThread {
 public:
  bool here() const { return std::this_thread::get_id() == id_; }

 private:
  std::thread::id id_ = std::this_thread::get_id();
};

}  // namespace treemesh::parallel
