#pragma once
/// @file format.h
/// Small helpers to put numbers and points into error messages.

#include <sstream>
#include <string>

#include "treemesh/core/vec.h"

namespace treemesh {

/// "(x, y[, z])" with enough digits to tell nearby values apart.
template <int Dim>
std::string to_string(const Vec<Dim>& p) {
  std::ostringstream s;
  s.precision(17);
  s << '(';
  for (int a = 0; a < Dim; ++a) s << (a ? ", " : "") << p[a];
  s << ')';
  return s.str();
}

}  // namespace treemesh
