#pragma once
/// @file format.h
/// Small helpers to put numbers and points into error messages.

#include <charconv>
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

/// The shortest decimal that reads back to the same double ("1", "0.1", "1e-300").
inline std::string number_string(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace treemesh
