#pragma once
// What the libFuzzer harnesses (tests/fuzz/fuzz_*.cpp) share. A treemesh::Error is the expected
// answer to bad input; anything else is a finding: another exception aborts here with its type
// and message, and a crash, a sanitizer report, a hang (-timeout) or a memory blow-up
// (-rss_limit_mb) is caught by libFuzzer itself.

#include <cstddef>
#include <cstdint>
#include <string>

namespace treemesh::fuzz {

/// Writes the input to a file called `name` (e.g. "input.off") in this process's scratch
/// directory (under /dev/shm when it exists, removed at exit) and returns its path: the readers
/// take paths and choose the format by the extension.
std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name);

/// Runs `f`, the reading of one input; returns normally on success and on a treemesh::Error.
/// Any other exception: prints it and aborts (a finding).
void expect_treemesh_errors(void (*f)(const std::string& path), const std::string& path);

/// io::read_surface of the input as "input.EXT" and, when it reads, mesh::check_closed_surface.
int fuzz_surface(const std::uint8_t* data, std::size_t size, const std::string& ext);

/// io::read_points of the input as "input.EXT".
int fuzz_points(const std::uint8_t* data, std::size_t size, const std::string& ext);

/// io::mesh_file_dimension, then io::read_mesh of that dimension (as `treemesh quality` and
/// `treemesh solve` do) of the input as "input.EXT".
int fuzz_mesh(const std::uint8_t* data, std::size_t size, const std::string& ext);

}  // namespace treemesh::fuzz
