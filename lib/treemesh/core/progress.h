#pragma once
/// @file progress.h
/// Progress reporting from long-running library stages. The library only calls the callback;
/// what is shown (and whether) is the caller's choice (the CLI draws a line on stderr).

#include <cstdint>
#include <functional>
#include <string_view>

namespace treemesh {

/// One progress report: `done` of `total` work units of the named stage (total 0 = unknown).
struct ProgressEvent {
  std::string_view stage;
  std::uint64_t done = 0;
  std::uint64_t total = 0;
};

/// Called from the thread running the algorithm, at most every few thousand work units.
using ProgressFn = std::function<void(const ProgressEvent&)>;

}  // namespace treemesh
