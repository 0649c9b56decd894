// libFuzzer harness: io::read_points of a .xyz point file.
#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return treemesh::fuzz::fuzz_points(data, size, "xyz");
}
