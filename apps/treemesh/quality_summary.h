#pragma once
// Quality summaries shared by `treemesh mesh` and `treemesh quality`: the text lines and the JSON
// object of a mesh::QualityReport.

#include <algorithm>
#include <limits>

#include "cli_support.h"
#include "treemesh/check/quality.h"
#include "treemesh/check/surface_distance.h"

namespace treemesh::cli {

/// Smallest and largest angle over a subset of cells (0 / 0 when empty).
struct AngleRange {
  double min = std::numeric_limits<double>::infinity();
  double max = 0;
  std::size_t cells = 0;
  void add(double lo, double hi) {
    min = std::min(min, lo);
    max = std::max(max, hi);
    ++cells;
  }
  double min_or_zero() const { return cells ? min : 0.0; }
};

/// Prints the quality lines of the summary (angles, radius ratio, histogram of smallest angles).
void print_quality(const mesh::QualityReport& q);

/// The report as JSON: min/max angle, means, ratios, degenerate/inverted counts, histogram.
Json quality_json(const mesh::QualityReport& q);

/// Boundary fidelity as JSON: both one-sided distances, the Hausdorff distance, its ratio to
/// `cell` (the finest cell side; omitted when 0) and the sample count.
Json distance_json(const mesh::SurfaceDistance& d, double cell);

}  // namespace treemesh::cli
