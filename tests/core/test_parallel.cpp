// The deterministic parallel loops (core/parallel.h, core/threads.h): chunks combined in chunk
// order even when they finish out of order, the lowest chunk's exception rethrown, the thread
// count honoured, and bad counts refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/parallel.h"
#include "treemesh/core/threads.h"

namespace {

using namespace treemesh;

// Later chunks finish first: chunk k sleeps (chunks - k) ms. A pipeline that consumed in
// completion order would see them reversed.
TEST(Parallel, OrderedConsumesInChunkOrderWhenChunksFinishOutOfOrder) {
  if (tbb::info::default_concurrency() < 2) GTEST_SKIP() << "one core: nothing runs out of order";
  const std::size_t n = 40, grain = 4, chunks = n / grain;
  std::vector<std::size_t> consumed;
  std::atomic<int> finished_early{0};  // a chunk done before some earlier chunk was
  std::atomic<std::size_t> highest_done{0};
  with_threads(4, [&] {
    parallel::ordered<std::vector<std::size_t>>(
        n, grain,
        [&](std::size_t b, std::size_t e) {
          std::this_thread::sleep_for(std::chrono::milliseconds(3 * (chunks - b / grain)));
          std::size_t k = b / grain, seen = highest_done.load();
          if (seen > k) ++finished_early;
          while (seen < k && !highest_done.compare_exchange_weak(seen, k)) {
          }
          std::vector<std::size_t> v;
          for (std::size_t i = b; i < e; ++i) v.push_back(i);
          return v;
        },
        [&](std::vector<std::size_t>&& v, std::size_t b, std::size_t e) {
          EXPECT_EQ(v.size(), e - b);
          consumed.insert(consumed.end(), v.begin(), v.end());
        });
  });
  ASSERT_EQ(consumed.size(), n);
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(consumed[i], i);
  // The delays did reorder the work (else this test would prove nothing).
  EXPECT_GT(finished_early.load(), 0);
}

TEST(Parallel, ForChunksRethrowsTheLowestChunksException) {
  for (int threads : {1, 2, 4}) {
    std::string what;
    try {
      with_threads(threads, [&] {
        parallel::for_chunks(100, 10, [&](std::size_t b, std::size_t) {
          // Chunk 7 throws at once, chunk 3 late: the error is still chunk 3's.
          if (b == 30) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            throw InputError("chunk 3");
          }
          if (b == 70) throw InputError("chunk 7");
        });
      });
    } catch (const InputError& e) {
      what = e.what();
    }
    EXPECT_EQ(what, "chunk 3") << threads << " threads";
  }
}

TEST(Parallel, OrderedRethrowsAfterConsumingTheChunksBeforeIt) {
  std::vector<std::size_t> consumed;
  EXPECT_THROW(
      with_threads(3,
                   [&] {
                     parallel::ordered<std::size_t>(
                         50, 5,
                         [&](std::size_t b, std::size_t) -> std::size_t {
                           if (b == 25 || b == 40) throw InputError("bad");
                           return b;
                         },
                         [&](std::size_t&& b, std::size_t, std::size_t) { consumed.push_back(b); });
                   }),
      InputError);
  EXPECT_EQ(consumed, (std::vector<std::size_t>{0, 5, 10, 15, 20}));
}

TEST(Parallel, WithThreadsLimitsTheWorkers) {
  for (int threads : {1, 2, 3}) {
    std::mutex mu;
    std::set<std::thread::id> ids;
    with_threads(threads, [&] {
      EXPECT_EQ(parallel::thread_count(0), std::min(threads, tbb::info::default_concurrency()));
      parallel::for_chunks(64, 1, [&](std::size_t, std::size_t) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        std::lock_guard<std::mutex> lock(mu);
        ids.insert(std::this_thread::get_id());
      });
    });
    EXPECT_LE(ids.size(), static_cast<std::size_t>(threads));
    if (threads == 1) EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
  }
  EXPECT_GE(thread_count(0), 1);
  EXPECT_EQ(thread_count(5), std::min(5, tbb::info::default_concurrency()));
  EXPECT_EQ(thread_count(100000), tbb::info::default_concurrency());  // never more than the cores
  EXPECT_THROW(thread_count(-1), ParameterError);
  EXPECT_THROW(with_threads(-2, [] {}), ParameterError);
}

TEST(Parallel, ConcurrentlyRunsBothAndRethrowsTheFirstsException) {
  // One thread: a, then b, on the calling thread; a's exception skips b.
  with_threads(1, [] {
    std::vector<int> order;
    concurrently([&] { order.push_back(1); }, [&] { order.push_back(2); });
    EXPECT_EQ(order, (std::vector<int>{1, 2}));
    bool b_ran = false;
    EXPECT_THROW(concurrently([] { throw std::runtime_error("a"); }, [&] { b_ran = true; }),
                 std::runtime_error);
    EXPECT_FALSE(b_ran);
  });
  // Two threads (where the machine has them): both run, and when both throw, a's error wins
  // whichever finishes first; each may run parallel loops of its own.
  with_threads(2, [] {
    std::atomic<int> sum{0};
    concurrently(
        [&] { parallel::for_chunks(100, 7, [&](std::size_t b, std::size_t e) { sum += e - b; }); },
        [&] { parallel::for_chunks(50, 3, [&](std::size_t b, std::size_t e) { sum += e - b; }); });
    EXPECT_EQ(sum.load(), 150);
    for (int slow : {0, 1}) {
      try {
        concurrently(
            [&] {
              if (slow == 0) std::this_thread::sleep_for(std::chrono::milliseconds(20));
              throw std::runtime_error("a");
            },
            [&] {
              if (slow == 1) std::this_thread::sleep_for(std::chrono::milliseconds(20));
              throw std::logic_error("b");
            });
        ADD_FAILURE() << "nothing thrown";
      } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "a");
      } catch (...) {
        ADD_FAILURE() << "b's exception instead of a's";
      }
    }
    bool a_ran = false;
    EXPECT_THROW(concurrently([&] { a_ran = true; }, [] { throw std::logic_error("b"); }),
                 std::logic_error);
    EXPECT_TRUE(a_ran);
  });
}

}  // namespace
