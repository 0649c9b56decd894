// libFuzzer harness: io::read_surface of a PLY file (ASCII or binary), then
// mesh::check_closed_surface.
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return treemesh::fuzz::fuzz_surface(data, size, "ply");
}
