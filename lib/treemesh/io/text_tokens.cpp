#include "treemesh/io/text_tokens.h"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <system_error>

#include "treemesh/core/error.h"

namespace treemesh::io::detail {

using std::string_view;

string_view strip_comment(string_view s) {
  const auto hash = s.find('#');
  return hash == string_view::npos ? s : s.substr(0, hash);
}

void split_ws(string_view s, std::vector<string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_blank(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !is_blank(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
}

string_view trim(string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

std::string in_quotes(string_view s) {
  std::string r;
  r.reserve(s.size() + 2);
  r += '\'';
  r += s;
  r += '\'';
  return r;
}

namespace {

/// Drops a leading '+' that is not followed by another sign.
void skip_plus(string_view& tok) {
  if (tok.size() > 1 && tok[0] == '+' && tok[1] != '-' && tok[1] != '+') tok.remove_prefix(1);
}

}  // namespace

std::optional<double> parse_double(string_view tok, OutOfRange range) {
  skip_plus(tok);
  if (tok.empty()) return std::nullopt;
  double v = 0;
  const char* const e = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), e, v);
  if (ptr != e) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    if (range == OutOfRange::Reject) return std::nullopt;
    // from_chars leaves v untouched: strtod gives +-HUGE_VAL on overflow and the correctly
    // rounded tiny value on underflow.
    const std::string copy(tok);
    return std::strtod(copy.c_str(), nullptr);
  }
  if (ec != std::errc()) return std::nullopt;
  return v;
}

std::optional<long long> parse_int(string_view tok, PlusSign plus) {
  if (plus == PlusSign::Allowed) skip_plus(tok);
  if (tok.empty()) return std::nullopt;
  long long v = 0;
  const char* const e = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), e, v);
  if (ec != std::errc() || ptr != e) return std::nullopt;
  return v;
}

std::string read_text_file(const std::string& path, const std::string& why) {
  errno = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) throw IoError("cannot open " + path + ": " + std::strerror(errno) + why);
  std::string text;
  char buf[1 << 16];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) text.append(buf, n);
  if (std::ferror(f.get())) throw IoError("cannot read " + path + ": " + std::strerror(errno));
  return text;
}

bool LineCursor::next(string_view& out) {
  if (pos_ >= text_.size()) return false;
  const auto nl = text_.find('\n', pos_);
  const std::size_t end = nl == string_view::npos ? text_.size() : nl;
  out = text_.substr(pos_, end - pos_);
  if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
  pos_ = nl == string_view::npos ? text_.size() : nl + 1;
  ++line_;
  return true;
}

bool LineCursor::next_fields(std::vector<string_view>& tok) {
  string_view line;
  while (next(line)) {
    split_ws(strip_comment(line), tok);
    if (!tok.empty()) return true;
  }
  tok.clear();
  return false;
}

}  // namespace treemesh::io::detail
