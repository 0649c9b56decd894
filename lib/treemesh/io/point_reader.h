#pragma once
/// @file point_reader.h
/// Readers for point-set files. The format is chosen by the file extension:
///
/// | extension     | format                                                                  |
/// |---------------|-------------------------------------------------------------------------|
/// | .xyz .txt     | one point per line, whitespace-separated "x y" or "x y z" (all lines    |
/// |               | alike; extra columns ignored only when every line has them); `#` comment |
/// | .csv          | comma (or semicolon) separated; optional header line naming x,y[,z]     |
/// | .node         | Triangle/TetGen: "<#points> <dim> <#attr> <#markers>", then             |
/// |               | "id x y [z] attrs [marker]"; `#` comments; numbering from 0 or 1        |
/// | .ply          | the vertex element's x, y[, z] properties; ascii, binary_little_endian,  |
/// |               | binary_big_endian; other elements are skipped                           |
///
/// The dimension is 3 when a z coordinate is present (PLY: a z property; .node: dim 3).

#include <cstddef>
#include <string>
#include <vector>

#include "treemesh/core/export.h"
#include "treemesh/core/vec.h"

namespace treemesh::io {

struct PointSet {
  int dim = 0;                     ///< 2 or 3
  std::vector<Vec<3>> points;      ///< #points by 3; z = 0 when dim == 2
  std::vector<std::size_t> lines;  ///< source line of each point (1-based; 0 in binary data)
};

/// Reads a point file. @throws ParseError ("FILE:LINE: what") for malformed content,
/// non-numeric or non-finite coordinates, a wrong count; InputError for an empty file or one
/// without points; IoError when the file cannot be opened or read; ParameterError for an
/// unknown extension.
TREEMESH_API PointSet read_points(const std::string& path);

}  // namespace treemesh::io
