#pragma once
/// @file poly_reader.h
/// Reader for Triangle's `.poly` files (https://www.cs.cmu.edu/~quake/triangle.poly.html),
/// the 2D mesher's input. Sections, in order (`#` starts a comment anywhere on a line; blank
/// lines are skipped):
///
/// | section   | header line                                        | then, one per line          |
/// |-----------|----------------------------------------------------|-----------------------------|
/// | vertices  | `<#vertices> <dim = 2> <#attributes> <#markers>`   | `id x y [attr...] [marker]` |
/// | segments  | `<#segments> <#markers>`                           | `id a b [marker]`           |
/// | holes     | `<#holes>`                                         | `id x y`                    |
/// | regions   | `<#regions>` (the whole section is optional)       | `id x y [attribute [area]]` |
///
/// - `#vertices = 0`: the vertices are read from `BASE.node` next to the file (the same header
///   and vertex lines). Omitted trailing header fields default as in Triangle (dim 2,
///   0 attributes, 0 markers; 0 segment markers); `#markers` must be 0 or 1.
/// - Numbering: the first vertex id (0 or 1) sets the base; vertex, segment, hole and region ids
///   must then run consecutively from it, and segment endpoints use it.
/// - Every data line has exactly the columns its header announces (Triangle fills missing
///   attributes and markers with 0 and ignores extra columns; we reject both, naming the counts).
/// - Regions: `id x y v` uses v as both the attribute and the area constraint, as Triangle does;
///   `id x y` (which Triangle rejects) has attribute 0 and no constraint; a zero or negative area
///   means no constraint (stored as -1).
///
/// The result keeps the file's numbering in `first_index` and each element's 1-based source
/// line in the `*_line` fields. Vertices read from the companion `.node` file get line 0, since
/// `Pslg::source` names the `.poly` file only (errors while reading the `.node` name it).

#include <string>

#include "treemesh/core/export.h"
#include "treemesh/geometry/pslg.h"

namespace treemesh::io {

/// Reads a Triangle `.poly` file completely into a Pslg (indices 0-based whatever the file used).
/// Does not check geometry (crossings, duplicates): see mesh::check_pslg.
/// @throws ParseError ("FILE:LINE: what") for malformed content: missing or extra fields,
///   non-numeric tokens, NaN/Inf values, ids out of sequence, counts that disagree with the data,
///   a truncated file, a segment endpoint naming a vertex that does not exist;
///   InputError for an empty file (nothing but blanks and comments);
///   IoError when the file (or the `.node` companion) cannot be opened or read.
/// Complexity: linear in the file size.
TREEMESH_API mesh::Pslg read_poly(const std::string& path);

}  // namespace treemesh::io
