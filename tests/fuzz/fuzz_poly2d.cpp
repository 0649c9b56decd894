// libFuzzer harness: io::read_poly of a Triangle .poly file (the 2D mesher's input).
#include "harness.h"
#include "treemesh/io/poly_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  treemesh::fuzz::expect_treemesh_errors(
      [](const std::string& path) { (void)treemesh::io::read_poly(path); },
      treemesh::fuzz::input_file(data, size, "input.poly"));
  return 0;
}
