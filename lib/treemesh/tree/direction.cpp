#include "treemesh/tree/direction.h"

#include "treemesh/core/error.h"

namespace treemesh::tree {

std::string_view to_string(BalanceKind k) {
  switch (k) {
    case BalanceKind::face: return "face";
    case BalanceKind::face_edge: return "face_edge";
    case BalanceKind::corner: return "corner";
  }
  return "?";
}

BalanceKind parse_balance_kind(std::string_view s) {
  if (s == "face") return BalanceKind::face;
  if (s == "face_edge") return BalanceKind::face_edge;
  if (s == "corner") return BalanceKind::corner;
  throw ParameterError("unknown balance kind '" + std::string(s) +
                       "' (expected face, face_edge or corner)");
}

}  // namespace treemesh::tree
