#pragma once
// The factor for the tests' wall-time bounds: 1 in a normal build, 4 under AddressSanitizer
// (scripts/test --sanitize, where GCC defines __SANITIZE_ADDRESS__). The instrumented build ran
// SurfaceCorpus.every_surface_reads_and_is_closed 2.3 times as long as the Release build
// (10.6 s against 4.6 s) and so failed its 3 s bound per file on bunny00 (3.7 s).

namespace treemesh::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr double time_scale = 4;
#else
inline constexpr double time_scale = 1;
#endif

}  // namespace treemesh::testing
