#pragma once
/// @file histogram_png.h
/// A histogram of several series on one plot, written as PNG without any display or OpenGL
/// context: the pixels are drawn here, the text by VTK's FreeType tools (its embedded font),
/// the file by vtkPNGWriter. Made for `treemesh compare -o DIR` (dihedral angles of treemesh
/// and TetGen on one plot), usable for any values.
///
///   x: [x_min, x_max] in bins of `bin`; y: the fraction of each series' values per bin, on a
///   log scale from 1e-6 (or linear from 0) to 1; one step outline per series in its colour;
///   the legend gives each label with its count and extremes.

#include <array>
#include <string>
#include <vector>

#include "treemesh/core/export.h"

namespace treemesh::io {

struct HistogramSeries {
  std::string label;
  std::array<unsigned char, 3> rgb{0, 0, 0};
  std::vector<double> values;  ///< non-finite values are ignored; outside [x_min, x_max] clamped
};

struct HistogramPlot {
  std::string title, x_label = "value";
  double x_min = 0, x_max = 180, bin = 2.5, x_tick = 20;
  bool log_y = true;
  int width = 1000, height = 600;
};

/// Writes the plot to `path` (all or nothing). @throws ParameterError for an empty range,
/// bin <= 0 or a size below 200 x 150; IoError when the file cannot be written.
TREEMESH_API void write_histogram_png(const std::string& path, const HistogramPlot& plot,
                                      const std::vector<HistogramSeries>& series);

}  // namespace treemesh::io
