#pragma once
/// @file segmented_vector.h
/// A growable array of trivially copyable elements stored in fixed-size blocks (2^BlockBits
/// elements each). Growing never moves existing elements: no copy of the whole array when a tree
/// of hundreds of MB gains nodes (std::vector's reallocation doubled the time of a large
/// balance), and blocks are allocated uninitialised, so only pages that are written get touched.
/// Indexing costs one extra load (the block pointer).

#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

namespace treemesh {

template <class T, int BlockBits = 18>
class SegmentedVector {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);

 public:
  static constexpr std::size_t kBlock = std::size_t(1) << BlockBits;

  SegmentedVector() = default;
  SegmentedVector(SegmentedVector&&) noexcept = default;
  SegmentedVector& operator=(SegmentedVector&&) noexcept = default;
  SegmentedVector(const SegmentedVector& o) { *this = o; }
  SegmentedVector& operator=(const SegmentedVector& o) {
    if (this == &o) return *this;
    clear();
    for (std::size_t b = 0; b < o.blocks_.size(); ++b) {
      blocks_.push_back(new_block());
      const std::size_t n = std::min(kBlock, o.size_ - b * kBlock);
      std::memcpy(static_cast<void*>(blocks_.back().get()), o.blocks_[b].get(), n * sizeof(T));
    }
    size_ = o.size_;
    return *this;
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) { return blocks_[i >> BlockBits][i & (kBlock - 1)]; }
  const T& operator[](std::size_t i) const { return blocks_[i >> BlockBits][i & (kBlock - 1)]; }

  /// Appends `n` copies of `value`.
  void append(std::size_t n, const T& value) {
    for (std::size_t k = 0; k < n; ++k) {
      if ((size_ >> BlockBits) == blocks_.size()) blocks_.push_back(new_block());
      new (&(*this)[size_]) T(value);
      ++size_;
    }
  }
  void clear() {
    blocks_.clear();
    size_ = 0;
  }

 private:
  struct FreeBlock {
    void operator()(T* p) const { ::operator delete(static_cast<void*>(p)); }
  };
  using Block = std::unique_ptr<T[], FreeBlock>;
  static Block new_block() { return Block(static_cast<T*>(::operator new(kBlock * sizeof(T)))); }

  std::vector<Block> blocks_;
  std::size_t size_ = 0;
};

}  // namespace treemesh
