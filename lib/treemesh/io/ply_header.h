#pragma once
/// @file ply_header.h
/// The PLY header grammar, shared by the point and surface readers: 'ply', one 'format
/// <ascii|binary_little_endian|binary_big_endian> 1.0' line, 'element <name> <count>' lines each
/// followed by its 'property <type> <name>' / 'property list <count type> <item type> <name>'
/// lines, 'comment' and 'obj_info' lines anywhere, and 'end_header'. What the elements mean
/// (which element holds the vertices, which property is x) is each reader's business: they set
/// the properties' roles afterwards.

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "treemesh/io/ply_scalar.h"

namespace treemesh::io::detail {

enum class PlyFormat { Ascii, BinaryLE, BinaryBE };

/// What a property is for the reader: skipped, a coordinate (axis 0, 1, 2), the face's vertex
/// indices, a face tag.
enum class PlyRole { Skip, Coord, Indices, Tag };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< the item type for lists
  bool list = false;
  PlyType count_type = PlyType::UInt8;
  PlyRole role = PlyRole::Skip;
  int axis = -1;         ///< Coord: 0, 1, 2
  std::size_t line = 0;  ///< of its 'property' line
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::size_t line = 0;  ///< of its 'element' line
  std::vector<PlyProperty> props;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  ///< the first byte after the end_header line
  std::size_t body_line = 0;    ///< the end_header line
};

/// fail(line, message) must throw (the readers throw ParseError naming their file).
using PlyFail = std::function<void(std::size_t line, const std::string& message)>;

/// Parses the header at the start of `text`. Refuses, through fail with "bad PLY header: ...",
/// a missing 'ply' line, format or end_header, an unknown format, version or keyword, a bad
/// element count, a property before any element, an unknown type, a non-integer list count
/// type, and two properties of one name in an element.
PlyHeader parse_ply_header(std::string_view text, const PlyFail& fail);

}  // namespace treemesh::io::detail
