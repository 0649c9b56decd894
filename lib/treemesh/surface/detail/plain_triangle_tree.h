#pragma once
/// @file plain_triangle_tree.h
/// A CGAL AABB tree over a vector of triangles in plain doubles (no exact predicates), for the
/// refinement's sizing queries (thin_parts.cpp, surface_deviation.cpp): heuristics where a
/// triangle that round-off keeps or drops at a box's face changes nothing. Exact predicates
/// were most of their cost on axis-aligned faces, which lie on the lattice's planes.

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <vector>

#include "treemesh/core/vec.h"

namespace treemesh::mesh::detail {

using PlainKernel = CGAL::Simple_cartesian<double>;
using PlainTriangles = std::vector<PlainKernel::Triangle_3>;
using PlainTrianglePrimitive =
    CGAL::AABB_triangle_primitive<PlainKernel, PlainTriangles::const_iterator>;
using PlainTriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<PlainKernel, PlainTrianglePrimitive>>;

inline PlainKernel::Point_3 plain_point(const Vec<3>& p) { return {p[0], p[1], p[2]}; }
inline PlainKernel::Iso_cuboid_3 plain_box(const Box<3>& b) {
  return {plain_point(b.lo), plain_point(b.hi)};
}

}  // namespace treemesh::mesh::detail
