// The user's feature edges (feature_edge_reader.h).
#include "treemesh/io/feature_edge_reader.h"

#include <string_view>

#include "treemesh/core/error.h"
#include "treemesh/io/text_tokens.h"

namespace treemesh::io {

std::vector<std::array<std::uint32_t, 2>> read_feature_edges(const std::string& path) {
  const std::string text = detail::read_text_file(path);
  detail::LineCursor cur(text);
  std::vector<std::string_view> tok;
  std::vector<std::array<std::uint32_t, 2>> edges;
  while (cur.next_fields(tok)) {
    if (tok.size() != 2)
      throw ParseError(
          path, cur.line(),
          "expected two vertex indices, found " + std::to_string(tok.size()) + " fields");
    std::array<std::uint32_t, 2> e{};
    for (int k = 0; k < 2; ++k) {
      const auto v = detail::parse_int(tok[k]);
      if (!v || *v < 0 || *v >= (1LL << 32))
        throw ParseError(
            path, cur.line(),
            "vertex index " + detail::in_quotes(tok[k]) + " is not an integer in [0, 2^32)");
      e[k] = static_cast<std::uint32_t>(*v);
    }
    edges.push_back(e);
  }
  return edges;
}

}  // namespace treemesh::io
