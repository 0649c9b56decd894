#pragma once
/// @file feature_edge_reader.h
/// The user's feature edges for the exact-boundary mode (`treemesh mesh --feature-edges FILE`):
/// one edge per line as two vertex indices of the surface file, counted from 0 in the file's
/// vertex order (surface_reader.h: vertex k is the file's k-th vertex, also for OBJ); blank
/// lines and '#' comments are skipped.
///
///   # the rim of the inlet
///   0 4
///   4 6

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "treemesh/core/export.h"

namespace treemesh::io {

/// @throws IoError when the file cannot be read; ParseError ("FILE:LINE: what") for a line
/// that is not two non-negative integers below 2^32.
TREEMESH_API std::vector<std::array<std::uint32_t, 2>> read_feature_edges(const std::string& path);

}  // namespace treemesh::io
