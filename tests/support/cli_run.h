#pragma once
// Runs the treemesh CLI (testing::cli_path(), support/paths.h) as a user would, for the CLI
// tests: exit code, stdout, stderr.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "support/paths.h"

namespace treemesh::testing {

struct CliResult {
  int code;         ///< exit code (-1 when killed by a signal)
  std::string out;  ///< stdout (and stderr, when err_file is empty)
  std::string err;  ///< stderr
};

/// Runs `cli_path() args`. stderr goes through `err_file` (removed afterwards; it must lie
/// outside a directory whose contents a test counts), or into `out` when err_file is empty.
inline CliResult run_cli(const std::string& args, const std::string& err_file = "") {
  const std::string cmd = std::string(treemesh::testing::cli_path()) + " " + args + " 2>" +
                          (err_file.empty() ? "&1" : err_file);
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  std::string err;
  if (!err_file.empty()) {
    std::stringstream e;
    e << std::ifstream(err_file, std::ios::binary).rdbuf();
    err = e.str();
    std::remove(err_file.c_str());
  }
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err};
}

}  // namespace treemesh::testing
