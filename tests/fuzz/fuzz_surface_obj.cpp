// libFuzzer harness: io::read_surface of a Wavefront OBJ file, then mesh::check_closed_surface.
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return treemesh::fuzz::fuzz_surface(data, size, "obj");
}
