#pragma once
/// @file surface_reader.h
/// Reader for triangle surfaces, the 3D mesher's input. The format is chosen by the extension
/// (case-insensitive):
///
/// | extension | format                                                                        |
/// |-----------|-------------------------------------------------------------------------------|
/// | .off      | OFF, with the optional ST/C/N prefixes (`COFF`, `NOFF`, ...; the extra vertex |
/// |           | columns and face colours are ignored); the `OFF` keyword may be left out and  |
/// |           | the counts may follow it on the same line; `#` comments; one vertex or face   |
/// |           | per line; vertices numbered from 0. Not supported: binary OFF, 4OFF, nOFF     |
/// | .obj      | Wavefront OBJ: `v x y z [...]`, `f` with `v`, `v/vt`, `v//vn`, `v/vt/vn`      |
/// |           | corners, numbered from 1 or negative (relative); `g`/`o` and `usemtl` groups; |
/// |           | `\` joins lines; other statements (vt, vn, l, p, s, mtllib, ...) are ignored  |
/// | .stl      | STL, binary or ASCII (one or more `solid NAME ... endsolid` blocks)           |
/// | .ply      | PLY 1.0, ascii / binary_little_endian / binary_big_endian: the `vertex`       |
/// |           | element's x, y, z (any numeric type), the `face` element's `vertex_indices`   |
/// |           | (or `vertex_index`) list and optional `tag` / `region` / `label` property,    |
/// |           | and `tristrips` (strips separated by -1); other elements and properties are   |
/// |           | skipped. In ascii data each element instance is one line.                     |
/// | .smesh    | TetGen surface mesh: part 1 nodes ("<#points> 3 <#attr> <markers>", indices   |
/// |           | from 0 or 1 in sequence; 0 points: from BASE.node), part 2 facets "<#corners> |
/// |           | c1 .. ck [marker]"; parts 3-4 (holes, regions) are not read                   |
/// | .poly     | TetGen 3D PLC: as .smesh, but each facet is "<#polygons> [#holes] [marker]"   |
/// |           | followed by its polygons; polygons of 1 or 2 corners (points, segments in a   |
/// |           | facet) add nothing; facet holes are refused (ParseError)                      |
/// | .msh      | Gmsh MSH 4.1 / 2.2 ASCII surface mesh: its triangles (other elements skipped) |
///
/// What the result holds (mesh::TriangleSurface):
///
/// - `vertices`: the file's vertices in file order, unreferenced ones included (so vertex k is
///   the file's k-th vertex counting from 0, also for OBJ), except for STL: STL is a triangle
///   soup, so its corners are welded: corners with equal coordinates (compared as doubles, so
///   0 and -0 merge) become one vertex, numbered in the order of first appearance. Nothing else
///   is welded; a duplicate in an indexed format is left for mesh::check_closed_surface to
///   report.
/// - `triangles`: each face in file order; a polygon (more than three corners) becomes
///   consecutive triangles: a fan from its first corner when it is convex (in the plane
///   perpendicular to its dominant Newell normal axis), otherwise ear clipping in that plane
///   with exact orientation predicates (an ear: a corner turning the polygon's way whose
///   triangle with its two neighbours holds no other corner, not even on its boundary; so a
///   simple polygon, collinear corners included, gets non-degenerate triangles inside it). What
///   remains of a polygon without an ear (it crosses itself in projection, or is far from
///   planar) is fanned; the checker then reports the result. Corner order (orientation) is
///   kept. PLY
///   tristrips: triangle k of a strip is (s[k], s[k+1], s[k+2]), the corners of odd k swapped
///   to keep the orientation; strip triangles with a repeated vertex (the joints of stitched
///   strips) are dropped.
/// - `triangle_tag` and `tag_names`, when the file has groups:
///   - OBJ: a group is named by the latest `g` or `o` statement (the rest of the line; "default"
///     when it is empty; faces before any statement are in group "default"); tags are numbered
///     0, 1, ... in the order of the groups' first faces, a group reopened later keeps its tag,
///     and `tag_names[tag]` is the name. The file has groups when it has a `g` or `o` statement.
///   - STL: with two or more solids, the tag is the solid's number (0, 1, ... in file order) and
///     `tag_names` the names after `solid` (possibly empty). A single solid is no group.
///     Without `g`/`o`, `usemtl` statements name the groups the same way.
///   - PLY: the face property `tag`, `region` or `label` (the first of those in the header),
///     used as it is (an integer value; `tag_names` stays empty). Strips get tag 0.
///   - .smesh / .poly with facet markers (the facet header's second field 1): the marker (0
///     when a facet line has none); `tag_names` stays empty.
///   - .msh: the physical tag - 1 (the elementary entity tag - 1 without one); `tag_names` from
///     $PhysicalNames of dimension 2 (named tags up to 2^20).
///
///   Otherwise (OFF, binary STL, single-solid STL, PLY without such a property, .smesh / .poly
///   without markers) the tag is the connected component (mesh::components: triangles sharing
///   an edge, numbered from the component of the first triangle) and `tag_names` is empty.
/// - Orientation: as in the file, except for .smesh, .poly and .msh, whose triangles are
///   oriented consistently per component (mesh::orient_consistently, the first triangle's way):
///   TetGen's facets have no orientation, and Gmsh's surfaces need not agree.
/// - `source`: `path`.
///
/// Coordinates must be finite. Numbers follow text_tokens.h (from_chars, nan/inf rejected here).

#include <string>

#include "treemesh/core/export.h"
#include "treemesh/geometry/surface.h"

namespace treemesh::io {

/// Reads the triangle surface in `path` (formats above). Does not check the surface (closed,
/// manifold, self-intersections): see mesh::check_closed_surface.
/// @throws ParameterError for an unknown extension (before the file is opened);
///   IoError when the file cannot be opened or read;
///   ParseError ("FILE:LINE: what"; LINE 0 in binary data, where the message gives the element)
///   for malformed content: bad or missing fields, non-numeric tokens, a NaN or infinite
///   coordinate (naming the vertex, or the STL facet and corner), a face with fewer than three
///   corners or naming a vertex that does not exist, counts that disagree with the data, a
///   truncated binary file, an unsupported variant (binary OFF, 4OFF, nOFF);
///   InputError for an empty file or one without any triangle.
/// Complexity: linear in the file size (expected, for the STL welding hash), plus O(n^2) per
/// non-convex n-gon (O(n^3) in contrived cases).
TREEMESH_API mesh::TriangleSurface read_surface(const std::string& path);

}  // namespace treemesh::io
