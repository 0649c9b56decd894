#pragma once
/// @file text_tokens.h
/// Internal: the text helpers shared by the file readers (point_reader.cpp, poly_reader.cpp and
/// the mesh readers of io/detail/token_reader.h): reading a whole file, walking it line by line,
/// stripping '#' comments, splitting into blank-separated fields and parsing whole fields as
/// numbers. Not part of the public API.
///
/// Number syntax (one definition for every reader):
/// - A field is a number only when std::from_chars consumes all of it. An empty field is
///   never a number; this is checked before from_chars is called.
/// - A leading '+' is skipped unless another sign follows it: "+1" and "+.5" parse, "+-1",
///   "++1" and a lone "+" do not. (The mesh readers used to skip any one '+', taking "+-1" for
///   -1; the stricter rule is kept.) parse_int can refuse the '+' altogether
///   (PlusSign::Rejected), as the mesh readers' integers always have.
/// - nan and inf spellings parse as reals: callers that need finite values check.
/// - A real outside double's range: by default (OutOfRange::Saturate) as strtod gives it,
///   +-HUGE_VAL on overflow (so a caller's finiteness check rejects it) and the correctly
///   rounded tiny value on underflow (accepted), as the point and .poly readers have it; with
///   OutOfRange::Reject, not a number, as the mesh readers have it.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace treemesh::io::detail {

/// A blank within a line: space, tab, CR, VT, FF (not '\n').
inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/// `s` without a '#' comment (from the first '#' to the end).
std::string_view strip_comment(std::string_view s);

/// Splits `s` on blanks into `out` (cleared first); empty fields are not produced.
void split_ws(std::string_view s, std::vector<std::string_view>& out);

/// "'s'", for messages.
std::string in_quotes(std::string_view s);

/// s without leading and trailing blanks.
std::string_view trim(std::string_view s);

/// How parse_double treats a real outside double's range (see the file comment).
enum class OutOfRange { Saturate, Reject };
/// Whether parse_int accepts a leading '+' (see the file comment).
enum class PlusSign { Allowed, Rejected };

/// A whole field as a double; nullopt when it is not a number.
std::optional<double> parse_double(std::string_view tok, OutOfRange range = OutOfRange::Saturate);

/// A whole field as a signed integer; nullopt when it is not one or does not fit.
std::optional<long long> parse_int(std::string_view tok, PlusSign plus = PlusSign::Allowed);

/// The whole file at `path`, byte for byte. @throws IoError "cannot open PATH: REASON" + `why`
/// or "cannot read PATH: REASON".
std::string read_text_file(const std::string& path, const std::string& why = "");

/// Walks a buffer line by line, keeping the 1-based number of the line last returned and the
/// byte offset just past it (where binary PLY data begins). The buffer must outlive the cursor.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text, std::size_t pos = 0, std::size_t line = 0)
      : text_(text), pos_(pos), line_(line) {}

  /// The next line without its terminator ('\n', and a '\r' before it); false at the end.
  bool next(std::string_view& out);

  /// The fields of the next line that has any once its comment is stripped (blank and
  /// comment-only lines are skipped); false, with `tok` empty, at the end.
  bool next_fields(std::vector<std::string_view>& tok);

  std::size_t line() const { return line_; }
  std::size_t pos() const { return pos_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t line_;
};

}  // namespace treemesh::io::detail
