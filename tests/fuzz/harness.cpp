#include "harness.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <typeinfo>

#include "treemesh/core/error.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/point_reader.h"
#include "treemesh/io/surface_reader.h"
#include "treemesh/surface/surface_check.h"

namespace treemesh::fuzz {

namespace {

namespace fs = std::filesystem;

/// This process's scratch directory, made on first use and removed at exit.
const fs::path& scratch_dir() {
  static const fs::path dir = [] {
    std::error_code ec;
    const fs::path base =
        fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("treemesh-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

}  // namespace

std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const fs::path path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz harness: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path.string();
}

void expect_treemesh_errors(void (*f)(const std::string& path), const std::string& path) {
  try {
    f(path);
  } catch (const Error&) {
    // The documented answer to bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz harness: %s escaped (not a treemesh::Error): %s\n", typeid(e).name(),
                 e.what());
    std::abort();
  }
}

int fuzz_surface(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  expect_treemesh_errors(
      [](const std::string& path) { mesh::check_closed_surface(io::read_surface(path)); },
      input_file(data, size, "input." + ext));
  return 0;
}

int fuzz_points(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  expect_treemesh_errors([](const std::string& path) { (void)io::read_points(path); },
                         input_file(data, size, "input." + ext));
  return 0;
}

int fuzz_mesh(const std::uint8_t* data, std::size_t size, const std::string& ext) {
  expect_treemesh_errors(
      [](const std::string& path) {
        if (io::mesh_file_dimension(path) == 3)
          (void)io::read_mesh<3>(path);
        else
          (void)io::read_mesh<2>(path);
      },
      input_file(data, size, "input." + ext));
  return 0;
}

}  // namespace treemesh::fuzz
