// libFuzzer harness: io::read_feature_edges (treemesh mesh --feature-edges FILE).
#include "harness.h"
#include "treemesh/io/feature_edge_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  treemesh::fuzz::expect_treemesh_errors(
      [](const std::string& path) { (void)treemesh::io::read_feature_edges(path); },
      treemesh::fuzz::input_file(data, size, "input.edges"));
  return 0;
}
