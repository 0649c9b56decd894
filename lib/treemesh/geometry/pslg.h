#pragma once
/// @file pslg.h
/// A planar straight-line graph: the 2D mesher's input, as Triangle's `.poly` describes it
/// (https://www.cs.cmu.edu/~quake/triangle.poly.html). Indices are 0-based here whatever the file
/// used; `*_line` fields keep the source line (1-based, 0 when not from a file) for messages.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/core/vec.h"

namespace treemesh::mesh {

struct Pslg {
  std::vector<Vec<2>> vertices;                         ///< #V
  std::vector<std::vector<double>> vertex_attributes;   ///< #V, each of the file's attribute count
  std::vector<int> vertex_markers;                      ///< #V (0 when the file has none)
  std::vector<std::array<std::uint32_t, 2>> segments;   ///< #S, indices into vertices
  std::vector<int> segment_markers;                     ///< #S (0 when the file has none)
  std::vector<Vec<2>> holes;                            ///< hole seed points

  struct Region {
    Vec<2> point;            ///< seed point
    double attribute = 0;    ///< regional attribute (the region id when all are integers)
    double max_area = -1;    ///< area constraint; negative = none
  };
  std::vector<Region> regions;

  // Provenance, for error messages.
  std::string source;                     ///< file name ("" when built in code)
  std::vector<std::size_t> vertex_line;   ///< #V
  std::vector<std::size_t> segment_line;  ///< #S
  std::vector<std::size_t> hole_line;     ///< #holes
  std::vector<std::size_t> region_line;   ///< #regions
  int first_index = 0;                    ///< numbering the file used (0 or 1), for messages
};

}  // namespace treemesh::mesh
