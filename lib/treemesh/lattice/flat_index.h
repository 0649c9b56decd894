#pragma once
/// @file flat_index.h
/// Open-addressing hash tables (linear probing, power-of-two capacity, load <= 1/2) for the
/// lattice and stuffing passes: integer keys to dense 32-bit ids, no per-entry allocation.
/// Internal to lattice/ and stuffing/ (not part of the documented API).

#include <cstdint>
#include <vector>

namespace treemesh::lattice {

/// Mixes a 64-bit key (the finaliser of splitmix64).
inline std::uint64_t mix64(std::uint64_t x) {
  x ^= x >> 30;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  x *= 0x94D049BB133111EBull;
  x ^= x >> 31;
  return x;
}

/// 64-bit keys (never ~0) to 32-bit values.
class FlatMap64 {
 public:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint32_t kNone = 0xffffffffu;

  explicit FlatMap64(std::size_t expected = 16) { rehash(capacity_for(expected)); }

  std::size_t size() const { return size_; }

  /// The value of `key`, or kNone.
  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t i = mix64(key) & mask_;; i = (i + 1) & mask_) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmpty) return kNone;
    }
  }

  /// Inserts key -> value unless present; returns the stored value (the old one if present).
  std::uint32_t insert(std::uint64_t key, std::uint32_t value) {
    if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
    for (std::size_t i = mix64(key) & mask_;; i = (i + 1) & mask_) {
      if (keys_[i] == key) return values_[i];
      if (keys_[i] == kEmpty) {
        keys_[i] = key;
        values_[i] = value;
        ++size_;
        return value;
      }
    }
  }

 private:
  static std::size_t capacity_for(std::size_t n) {
    std::size_t c = 16;
    while (c < 2 * n) c *= 2;
    return c;
  }
  void rehash(std::size_t capacity) {
    std::vector<std::uint64_t> keys(capacity, kEmpty);
    std::vector<std::uint32_t> values(capacity);
    const std::size_t mask = capacity - 1;
    for (std::size_t k = 0; k < keys_.size(); ++k) {
      if (keys_[k] == kEmpty) continue;
      std::size_t i = mix64(keys_[k]) & mask;
      while (keys[i] != kEmpty) i = (i + 1) & mask;
      keys[i] = keys_[k];
      values[i] = values_[k];
    }
    keys_.swap(keys);
    values_.swap(values);
    mask_ = capacity - 1;
  }

  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> values_;
  std::size_t mask_ = 0, size_ = 0;
};

}  // namespace treemesh::lattice
