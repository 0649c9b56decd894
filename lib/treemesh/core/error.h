#pragma once
/// @file error.h
/// The library's exception hierarchy. The library never prints or exits: it throws one of these,
/// and the CLI maps each kind to an exit code (docs/conventions.md).
///
///   Error                   any treemesh failure
///   +-- ParameterError      an out-of-range option (capacity 0, unrepresentable depth, ...)
///   +-- InputError          the input data is unusable (empty, NaN, degenerate, ...)
///   |   +-- ParseError      a file is malformed; carries file and line
///   |   +-- LimitError      the result would exceed a resource limit (max_tets, max_memory)
///   +-- IoError             a file cannot be opened, read or written

#include <cstddef>
#include <stdexcept>
#include <string>

#include "treemesh/core/export.h"

namespace treemesh {

class TREEMESH_API Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TREEMESH_API ParameterError : public Error {
 public:
  using Error::Error;
};

class TREEMESH_API InputError : public Error {
 public:
  using Error::Error;
};

/// A malformed file: the message reads "FILE:LINE: what is wrong".
class TREEMESH_API ParseError : public InputError {
 public:
  ParseError(std::string file, std::size_t line, const std::string& what)
      : InputError(file + ":" + std::to_string(line) + ": " + what),
        file_(std::move(file)),
        line_(line) {}
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

/// The mesh would exceed a resource limit the caller set (or the default memory limit): raised
/// from an estimate before the big arrays are allocated, naming the limit and the estimate.
class TREEMESH_API LimitError : public InputError {
 public:
  using InputError::InputError;
};

class TREEMESH_API IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace treemesh
