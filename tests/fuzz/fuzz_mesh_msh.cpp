// libFuzzer harness: io::read_mesh of a Gmsh .msh mesh (MSH 4.1 ASCII/binary, 2.2 ASCII), as
// treemesh quality/solve read it.
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return treemesh::fuzz::fuzz_mesh(data, size, "msh");
}
