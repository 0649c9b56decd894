#pragma once
/// @file token_reader.h
/// Internal to io: whitespace-separated tokens of a text mesh file with line numbers for
/// ParseError, and vertex references checked against the point count.

#include <array>
#include <cctype>
#include <cmath>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

#include "treemesh/core/error.h"
#include "treemesh/io/text_tokens.h"

namespace treemesh::io::detail {

/// Whitespace-separated tokens of a text file, `comment` to end of line ignored ('\0' = none),
/// with line numbers for ParseError.
class TokenReader {
 public:
  TokenReader(std::string path, char comment)
      : path_(std::move(path)), comment_(comment), data_(detail::read_text_file(path_)) {}

  const std::string& path() const { return path_; }
  std::size_t line() const { return tok_line_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError(path_, tok_line_, what);
  }

  /// Bytes not read yet.
  std::size_t remaining() const { return data_.size() - pos_; }
  /// How many items of at least `min_bytes` each the rest of the file can hold, at most
  /// `announced`: what a reader may reserve for an announced count without trusting it (a
  /// count of 1e9 in a 100-byte file must not allocate gigabytes before the file runs out).
  std::size_t reservable(std::uint64_t announced, std::size_t min_bytes) const {
    return static_cast<std::size_t>(std::min<std::uint64_t>(announced, remaining() / min_bytes));
  }
  /// True when only whitespace and comments remain.
  bool at_end() {
    skip_space();
    return pos_ >= data_.size();
  }
  /// The next token; `what` names it in the end-of-file message.
  std::string_view token(const char* what) {
    skip_space();
    // At the end, the message names the line of the last token.
    if (pos_ >= data_.size()) fail(std::string("unexpected end of file, expected ") + what);
    tok_line_ = line_;
    const std::size_t b = pos_;
    // comment_ '\0' (none) must not end a token: a NUL byte would make an empty token that
    // never advances (skip_to looped forever on "$MeshFormat\n4.1 0 8\n\0").
    while (pos_ < data_.size() && !is_space(data_[pos_]) && !(comment_ && data_[pos_] == comment_))
      ++pos_;
    return std::string_view(data_).substr(b, pos_ - b);
  }
  std::int64_t integer(const char* what) {
    const auto t = token(what);
    const auto x = detail::parse_int(t, detail::PlusSign::Rejected);
    if (!x) fail(std::string("expected ") + what + " (an integer), got " + detail::in_quotes(t));
    return *x;
  }
  /// A non-negative integer no larger than `max`.
  std::uint64_t count(const char* what, std::uint64_t max = std::uint64_t(1) << 32) {
    const std::int64_t x = integer(what);
    if (x < 0 || static_cast<std::uint64_t>(x) > max)
      fail(std::string(what) + " " + std::to_string(x) + " is out of range");
    return static_cast<std::uint64_t>(x);
  }
  int int_value(const char* what) {
    const std::int64_t x = integer(what);
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      fail(std::string(what) + " " + std::to_string(x) + " does not fit an int");
    return static_cast<int>(x);
  }
  double real(const char* what) {
    const auto t = token(what);
    const auto x = detail::parse_double(t, detail::OutOfRange::Reject);
    if (!x) fail(std::string("expected ") + what + " (a number), got " + detail::in_quotes(t));
    if (!std::isfinite(*x)) fail(std::string(what) + " is not finite: " + detail::in_quotes(t));
    return *x;
  }
  /// A double-quoted string on one line ("inlet pipe": blanks allowed), without the quotes.
  std::string quoted(const char* what) {
    skip_space();
    if (pos_ >= data_.size()) fail(std::string("unexpected end of file, expected ") + what);
    tok_line_ = line_;
    if (data_[pos_] != '"') fail(std::string("expected ") + what + " in double quotes");
    const std::size_t b = ++pos_;
    while (pos_ < data_.size() && data_[pos_] != '"' && data_[pos_] != '\n') ++pos_;
    if (pos_ >= data_.size() || data_[pos_] != '"')
      fail(std::string(what) + ": the closing double quote is missing");
    return data_.substr(b, pos_++ - b);
  }
  /// Skips the rest of the current line (the line of the last token).
  void skip_line() {
    if (line_ > tok_line_) return;  // already past it
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }
  /// Skips tokens up to and including `end`. @throws ParseError at end of file.
  void skip_to(std::string_view end) {
    while (token(std::string(end).c_str()) != end) {
    }
  }
  /// Binary data (.msh 4.1 binary) follows the current line: steps over its end ('\n').
  void end_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n' && detail::is_blank(data_[pos_])) ++pos_;
    if (pos_ >= data_.size() || data_[pos_] != '\n') fail("expected the end of the line");
    ++pos_;
    ++line_;
  }
  /// The next value of type T as raw bytes in the machine's byte order (binary data).
  template <class T>
  T binary(const char* what) {
    if (data_.size() - pos_ < sizeof(T))
      fail(std::string("unexpected end of file, expected ") + what + " (binary)");
    T x;
    std::memcpy(&x, data_.data() + pos_, sizeof x);
    pos_ += sizeof x;
    return x;
  }
  /// True when the next token starts with a letter (a keyword), without consuming it.
  bool next_is_word() {
    skip_space();
    return pos_ < data_.size() && std::isalpha(static_cast<unsigned char>(data_[pos_]));
  }

 private:
  static bool is_space(char c) { return c == '\n' || detail::is_blank(c); }
  void skip_space() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else if (comment_ && c == comment_) {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string path_;
  char comment_;
  std::string data_;
  std::size_t pos_ = 0, line_ = 1, tok_line_ = 1;
};

/// Reads `n` vertex references numbered from `base` into e; `what` names the element.
template <std::size_t N>
std::array<std::uint32_t, N> read_refs(TokenReader& in, std::size_t n_points, std::int64_t base,
                                       const char* what) {
  std::array<std::uint32_t, N> e;
  for (std::size_t i = 0; i < N; ++i) {
    const std::int64_t x = in.integer("a vertex number");
    if (x < base || x - base >= static_cast<std::int64_t>(n_points))
      in.fail(std::string(what) + " refers to vertex " + std::to_string(x) + ", but the vertices " +
              "are numbered " + std::to_string(base) + " to " +
              std::to_string(base + static_cast<std::int64_t>(n_points) - 1));
    e[i] = static_cast<std::uint32_t>(x - base);
  }
  return e;
}

}  // namespace treemesh::io::detail
