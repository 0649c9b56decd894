#pragma once
// p4est's 2:1 balance on the same tree, for `treemesh-bench balance` (bench_p4est.cpp).

#include <cstddef>
#include <limits>
#include <string>

#include "treemesh/tree/linear_octree.h"

/// p4est's balance of the tree t (its leaves as p8est quadrants). `available` is false, with the
/// reason in `note`, when the bench is built without p4est or t is deeper than p4est's octants go.
struct P4estBalance {
  bool available = false;
  std::string note;
  double seconds = std::numeric_limits<double>::infinity();  // best of the repeats
  std::size_t leaves_before = 0, leaves_after = 0;
  bool balanced_checked = false;  // p8est_is_balanced ran (untimed; for up to 4M octants)
  bool balanced = false;          // and said yes
};

P4estBalance time_p4est_balance(const treemesh::tree::LinearOctree& t, int repeats);

/// The deepest level of a p8est octant (P8EST_QMAXLEVEL), or 0 without p4est.
int p4est_max_level();
