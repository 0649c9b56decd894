#pragma once
// Shared pieces of the treemesh CLI: exit codes, error mapping, progress on stderr, timers, and a
// minimal JSON writer for --stats. The CLI owns all messages and exit codes (the library throws).

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "treemesh/core/progress.h"

namespace treemesh::cli {

/// Exit codes of every subcommand (docs/cli.md).
enum ExitCode : int {
  kOk = 0,
  kInternal = 1,      ///< unexpected failure (a bug)
  kUsage = 2,         ///< bad command line or out-of-range option
  kInvalidInput = 3,  ///< the input data is malformed or unusable
  kIo = 4,            ///< a file cannot be read or written
  kCheckFailed = 5,   ///< a validator rejected our own result (a bug; please report)
};

/// Runs f, maps treemesh exceptions to messages on stderr ("treemesh: error: ...") and exit codes.
/// `message` with the CLI option after each library parameter name it mentions
/// ("lower min_size" -> "lower min_size (--min-size)"): the library names its parameters, the
/// CLI adds its flags.
std::string with_flags(const std::string& message);

int run_guarded(const std::function<int()>& f);

/// Progress line on stderr for stages running longer than about a second; silent when quiet or
/// when stderr is not a terminal.
class Progress {
 public:
  explicit Progress(bool quiet);
  ~Progress();
  /// The callback to hand to the library.
  ProgressFn callback();
  /// Clears the line (call when a stage ends).
  void done();
  /// Starts a stage of the CLI itself (checks, output, ...) and shows it at once, with what it
  /// works on ("[checks] 1654769 tets"), until the next stage or done().
  void stage(const std::string& name, const std::string& what);

 private:
  bool enabled_;
  bool drawn_ = false;
  std::string stage_;
  std::chrono::steady_clock::time_point stage_start_, last_draw_;
};

/// Peak resident memory of this process over a stretch of work (Linux: `reset` writes 5 to
/// /proc/self/clear_refs, which resets VmHWM; `bytes` is VmHWM minus the resident size at the
/// reset). 0 when /proc is unavailable.
class PeakMemory {
 public:
  PeakMemory() { reset(); }
  void reset();
  double bytes() const;

 private:
  double base_ = 0;
};

/// Wall-clock seconds since construction.
class Stopwatch {
 public:
  Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  std::chrono::steady_clock::time_point t0_;
};

/// A flat-or-nested JSON object built in insertion order.
class Json {
 public:
  Json& add(const std::string& key, double v);
  Json& add(const std::string& key, long long v);
  Json& add(const std::string& key, unsigned long long v) { return add(key, (long long)v); }
  Json& add(const std::string& key, int v) { return add(key, (long long)v); }
  Json& add(const std::string& key, unsigned v) { return add(key, (long long)v); }
  Json& add(const std::string& key, unsigned long v) { return add(key, (long long)v); }
  Json& add(const std::string& key, bool v);
  Json& add(const std::string& key, const std::string& v);
  Json& add(const std::string& key, const char* v) { return add(key, std::string(v)); }
  Json& add(const std::string& key, const Json& v);
  Json& add(const std::string& key, const std::vector<std::string>& v);
  Json& add(const std::string& key, const std::vector<std::size_t>& v);
  std::string str() const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;  // key, serialised value
};

std::string json_quote(const std::string& s);

/// An option check: a number in [lo, hi], NaN rejected (CLI11's Range lets NaN through, since
/// every comparison with it is false, and prints huge bounds in full). hi = +infinity: any
/// finite number >= lo.
CLI::Validator number_in(double lo, double hi);

/// A byte count: a number >= 1 with an optional binary suffix K, M, G or T (also KB/KiB, ...),
/// or "none" (SIZE_MAX). nullopt when `s` is not one.
std::optional<std::size_t> parse_byte_count(const std::string& s);
/// The option check of parse_byte_count.
CLI::Validator byte_count();

/// Fails early, before any work, when `path` cannot be an output: @throws IoError "cannot write
/// PATH: directory DIR does not exist" (the wording of io::OutputTransaction).
void check_output_directory(const std::string& path);

/// Writes text to `path` all-or-nothing (temporary file, then rename). @throws IoError.
void write_text_file(const std::string& path, const std::string& text);

/// The `--json [FILE]` convention of the subcommands: "-" prints j on stdout (one line), any
/// other target is a file written all-or-nothing. @throws IoError.
void emit_json(const std::string& target, const Json& j);

}  // namespace treemesh::cli
