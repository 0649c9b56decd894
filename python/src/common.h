#pragma once
// What the bindings share: numpy arrays to and from the library's vectors (the big arrays
// leave without a copy: the vector moves into the array's owner), the progress bridge (GIL,
// Ctrl-C, the user's callback), and the error classes (errors.cpp).

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/progress.h"
#include "treemesh/core/vec.h"

namespace treemesh::python {

namespace nb = nanobind;

/// Read-only C-contiguous float64 / int64 matrices and vectors from numpy (the Python layer
/// converts dtypes and checks shapes first: treemesh/_arrays.py).
using DoubleMatrix = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using IndexMatrix = nb::ndarray<const std::int64_t, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using IntVector = nb::ndarray<const std::int64_t, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

/// The (n, Dim) rows of `a` as points. @throws InputError for a wrong column count.
template <int Dim>
std::vector<Vec<Dim>> points_from(const DoubleMatrix& a, const char* what) {
  if (a.shape(1) != static_cast<std::size_t>(Dim))
    throw InputError(std::string(what) + " must have " + std::to_string(Dim) + " columns, not " +
                     std::to_string(a.shape(1)));
  std::vector<Vec<Dim>> out(a.shape(0));
  const double* d = a.data();
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int k = 0; k < Dim; ++k) out[i][k] = d[i * Dim + k];
  return out;
}

/// The (m, N) rows of `a` as vertex indices below `n`. @throws InputError naming the first row
/// with an index out of range.
template <std::size_t N>
std::vector<std::array<std::uint32_t, N>> indices_from(const IndexMatrix& a, std::size_t n,
                                                       const char* what) {
  if (a.shape(1) != N)
    throw InputError(std::string(what) + " must have " + std::to_string(N) + " columns, not " +
                     std::to_string(a.shape(1)));
  std::vector<std::array<std::uint32_t, N>> out(a.shape(0));
  const std::int64_t* d = a.data();
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t k = 0; k < N; ++k) {
      const std::int64_t v = d[i * N + k];
      if (v < 0 || static_cast<std::uint64_t>(v) >= n)
        throw InputError(std::string(what) + "[" + std::to_string(i) + "] refers to vertex " +
                         std::to_string(v) + ", but there are " + std::to_string(n) + " vertices");
      out[i][k] = static_cast<std::uint32_t>(v);
    }
  return out;
}

std::vector<int> ints_from(const IntVector& a, std::size_t n, const char* what);

/// A numpy array that owns `v` (moved, not copied): shape (#v, N) of T.
template <class T, std::size_t N>
nb::ndarray<nb::numpy, T, nb::ndim<2>> to_numpy(std::vector<std::array<T, N>>&& v) {
  auto* owner = new std::vector<std::array<T, N>>(std::move(v));
  if (owner->empty()) owner->reserve(1);  // a valid data pointer for an empty array
  nb::capsule cap(owner,
                  [](void* p) noexcept { delete static_cast<std::vector<std::array<T, N>>*>(p); });
  return nb::ndarray<nb::numpy, T, nb::ndim<2>>(owner->data(), {owner->size(), N}, cap);
}

/// A numpy vector that owns `v` (moved, not copied).
template <class T>
nb::ndarray<nb::numpy, T, nb::ndim<1>> to_numpy(std::vector<T>&& v) {
  auto* owner = new std::vector<T>(std::move(v));
  if (owner->empty()) owner->reserve(1);
  nb::capsule cap(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T, nb::ndim<1>>(owner->data(), {owner->size()}, cap);
}

/// Thrown through the library when a Python callback raised: the Python error is already set
/// (restored) and the binding turns this into it once the GIL is held again (rethrow_callback).
struct CallbackRaised {};

/// The library's ProgressFn for a call made without the GIL: each report takes the GIL, checks
/// for Ctrl-C (KeyboardInterrupt ends the run) and calls `callback(stage, done, total)` when it
/// is not None. The handle is borrowed: the caller keeps the callable alive during the call (so
/// copies of the function, made without the GIL, never touch a reference count).
ProgressFn progress_bridge(nb::handle callback);

/// A size function (point -> size) that calls the Python callable `f` with a float array of
/// the point's Dim coordinates, under the GIL (borrowed, as for progress_bridge); None: none.
template <int Dim>
std::function<double(const Vec<Dim>&)> size_function_bridge(nb::handle f);

/// Runs `f` without the GIL; a Python error raised in a callback comes back as itself.
template <class F>
auto without_gil(F&& f) {
  try {
    nb::gil_scoped_release release;
    return f();
  } catch (const CallbackRaised&) {
    throw nb::python_error();
  }
}

void register_errors(nb::module_& m);
void bind_mesh(nb::module_& m);
void bind_tree(nb::module_& m);

}  // namespace treemesh::python

namespace treemesh::python {

/// A validator rejected the library's own result (treemesh.CheckError; the CLI's exit 5).
class CheckFailed : public Error {
 public:
  using Error::Error;
};

}  // namespace treemesh::python
