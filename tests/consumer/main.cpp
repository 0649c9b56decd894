// Builds and balances a small quadtree through the installed treemesh; exit 0 when valid.
#include <treemesh/tree/balance.h>
#include <treemesh/tree/orthtree.h>
#include <treemesh/tree/validate.h>

#include <vector>

int main() {
  std::vector<treemesh::Vec<2>> pts{{0.1, 0.1}, {0.11, 0.1}, {0.9, 0.8}, {0.5, 0.5}};
  auto t = treemesh::tree::Quadtree::build(pts);
  treemesh::tree::balance(t);
  const bool ok = treemesh::tree::is_valid(t).ok &&
                  treemesh::tree::is_balanced(t, treemesh::tree::BalanceKind::face).ok;
  return ok ? 0 : 1;
}
