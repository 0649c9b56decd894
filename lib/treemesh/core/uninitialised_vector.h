#pragma once
/// @file uninitialised_vector.h
/// `UninitialisedVector<T>`: a std::vector of a trivial type whose resize() leaves new elements
/// uninitialised instead of zero-filling them, for large arrays that are written right after
/// (the zero fill of 100 MB costs about 0.05 s on the project's machine, see docs/benchmarks.md).

#include <memory>
#include <type_traits>
#include <vector>

namespace treemesh {

/// std::allocator whose value-initialisation (construct without arguments) is default
/// initialisation; every other construct() is std::allocator's.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  static_assert(std::is_trivially_default_constructible_v<T>);
  using std::allocator<T>::allocator;
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

template <class T>
using UninitialisedVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace treemesh
