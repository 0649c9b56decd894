// libFuzzer harness: io::read_mesh of a VTK .vtu mesh, as treemesh quality/solve read it.
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return treemesh::fuzz::fuzz_mesh(data, size, "vtu");
}
