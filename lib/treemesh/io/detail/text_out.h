#pragma once
/// @file text_out.h
/// Internal to io: buffered text output for the hand-written mesh formats, numbers as the
/// shortest decimal strings that read back to the same value (std::to_chars).

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

#include "treemesh/core/error.h"

namespace treemesh::io::detail {

// ---------------------------------------------------------------------------------------------
// Text output

/// A buffered text file written to `tmp` and named `target` in messages.
class TextOut {
 public:
  TextOut(const std::string& tmp, std::string target) : target_(std::move(target)) {
    f_ = std::fopen(tmp.c_str(), "wb");
    if (!f_) throw IoError("cannot write " + target_ + ": " + std::strerror(errno));
    buf_.reserve(kFlush + 256);
  }
  TextOut(const TextOut&) = delete;
  TextOut& operator=(const TextOut&) = delete;
  ~TextOut() {
    if (f_) std::fclose(f_);
  }

  TextOut& put(std::string_view s) {
    buf_.append(s);
    if (buf_.size() >= kFlush) flush();
    return *this;
  }
  TextOut& put(char c) {
    buf_.push_back(c);
    return *this;
  }
  /// Shortest decimal that reads back to the same double.
  TextOut& num(double x) {
    char s[32];
    auto r = std::to_chars(s, s + sizeof s, x);
    return put(std::string_view(s, static_cast<std::size_t>(r.ptr - s)));
  }
  TextOut& num(std::int64_t x) {
    char s[24];
    auto r = std::to_chars(s, s + sizeof s, x);
    return put(std::string_view(s, static_cast<std::size_t>(r.ptr - s)));
  }
  TextOut& num(std::uint64_t x) { return num(static_cast<std::int64_t>(x)); }
  TextOut& num(int x) { return num(static_cast<std::int64_t>(x)); }
  TextOut& num(std::uint32_t x) { return num(static_cast<std::int64_t>(x)); }

  /// Raw bytes (the binary sections of .vtu and .msh).
  TextOut& bytes(const void* p, std::size_t n) {
    buf_.append(static_cast<const char*>(p), n);
    if (buf_.size() >= kFlush) flush();
    return *this;
  }
  /// `count` values of type T, value i = get(i), in the machine's (little-endian) byte order,
  /// converted a chunk at a time.
  template <class T, class F>
  TextOut& values(std::size_t count, F&& get) {
    constexpr std::size_t kChunk = 8192;
    T chunk[kChunk];
    for (std::size_t b = 0; b < count; b += kChunk) {
      const std::size_t n = std::min(kChunk, count - b);
      for (std::size_t i = 0; i < n; ++i) chunk[i] = get(b + i);
      bytes(chunk, n * sizeof(T));
    }
    return *this;
  }

  /// Writes what is buffered and closes the file. @throws IoError.
  void close() {
    flush();
    const bool bad = std::fflush(f_) != 0 || std::ferror(f_);
    const int err = errno;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (bad || !closed)
      throw IoError("cannot write " + target_ + ": " + std::strerror(err ? err : EIO));
  }

 private:
  static constexpr std::size_t kFlush = 1 << 20;
  void flush() {
    if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
      throw IoError("cannot write " + target_ + ": " + std::strerror(errno));
    buf_.clear();
  }
  std::FILE* f_ = nullptr;
  std::string target_;
  std::string buf_;
};

}  // namespace treemesh::io::detail
