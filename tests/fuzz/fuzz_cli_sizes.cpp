// libFuzzer harness: the CLI's parsing of sizes and other numbers. Every numeric option of the
// treemesh subcommands that takes a real number is declared as add_option(NAME, double&) with
// check(cli::number_in(LO, HI)) (cli_support.h); this harness declares each such range the same
// way and parses one fuzzed value: when CLI11 accepts it, the double must be finite and in
// [LO, HI] (what the commands rely on), else it is a finding.
//
// Input: byte 0 picks the range (and, with its top bit, the "--opt=VALUE" spelling instead of
// "--opt VALUE"); the bytes after it, up to a NUL, are the value.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "cli_support.h"

namespace {

struct Range {
  const char* option;  // one that uses it (for the message)
  double lo, hi;
};

constexpr double kInf = HUGE_VAL;
// The ranges of treemesh mesh, compare, cull, quality and solve (docs/cli.md).
constexpr Range kRanges[] = {
    {"mesh --max-size / --min-size, compare --min-size", 0, kInf},
    {"mesh --min-angle", 1, 34.9},
    {"mesh --margin", 1e-6, 100},
    {"mesh --feature-angle", 0, 179},
    {"cull --fov", 0, 180},
    {"quality --bin-width", 0.01, 180},
    {"solve --tol", 1e-300, 0.999999},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  constexpr std::size_t n = sizeof(kRanges) / sizeof(kRanges[0]);
  const Range& r = kRanges[(data[0] & 0x7f) % n];
  const bool joined = (data[0] & 0x80) != 0;
  const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::string value(bytes.c_str());  // up to the first NUL

  CLI::App app{"treemesh"};
  double v = -1;
  app.add_option("--size", v)->check(treemesh::cli::number_in(r.lo, r.hi));
  std::vector<std::string> args;  // CLI11 takes them in reverse order
  if (joined) {
    args = {"--size=" + value};
  } else {
    args = {value, "--size"};
  }
  try {
    app.parse(args);
  } catch (const CLI::Error&) {
    return 0;  // refused: the expected answer to a bad number
  }
  if (app.count("--size") == 0) return 0;
  if (!std::isfinite(v) || v < r.lo || v > r.hi) {
    std::fprintf(stderr, "fuzz harness: %s '%s' was accepted as %g, outside [%g, %g]\n", r.option,
                 value.c_str(), v, r.lo, r.hi);
    std::abort();
  }
  return 0;
}
