#include "cli_support.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <utility>

#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"

namespace treemesh::cli {

std::string with_flags(const std::string& message) {
  // The library's parameter names and the options that set them (docs/cli.md).
  static const std::pair<const char*, const char*> kFlags[] = {
      {"min_size", "--min-size"},   {"max_size", "--max-size"}, {"min_angle", "--min-angle"},
      {"max_depth", "--max-depth"}, {"capacity", "--capacity"}, {"convex_hull", "--convex-hull"},
      {"margin", "--margin"},       {"max_tets", "--max-tets"}, {"max_memory", "--max-memory"}};
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  std::string out = message;
  for (const auto& [name, flag] : kFlags) {
    const std::string n = name;
    for (std::size_t p = out.find(n); p != std::string::npos; p = out.find(n, p + 1)) {
      const std::size_t e = p + n.size();
      if ((p > 0 && word(out[p - 1])) || (e < out.size() && word(out[e]))) continue;
      const std::string add = std::string(" (") + flag + ")";
      if (out.compare(e, add.size(), add) == 0) continue;
      out.insert(e, add);
      p = e + add.size() - 1;
    }
  }
  return out;
}

int run_guarded(const std::function<int()>& f) {
  try {
    return f();
  } catch (const ParameterError& e) {
    std::cerr << "treemesh: error: " << with_flags(e.what()) << "\n";
    return kUsage;
  } catch (const InputError& e) {
    std::cerr << "treemesh: error: invalid input: " << with_flags(e.what()) << "\n";
    return kInvalidInput;
  } catch (const IoError& e) {
    std::cerr << "treemesh: error: " << e.what() << "\n";
    return kIo;
  } catch (const std::bad_alloc&) {
    std::cerr << "treemesh: error: out of memory\n";
    return kInternal;
  } catch (const std::exception& e) {
    std::cerr << "treemesh: internal error: " << e.what() << "\n";
    return kInternal;
  }
}

namespace {
/// A "Key:   N kB" line of /proc/self/status, in bytes (0 when absent).
double status_kb(const char* key) {
  std::ifstream f("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(f, line))
    if (line.compare(0, k.size(), k) == 0) return 1024.0 * std::atof(line.c_str() + k.size());
  return 0;
}
}  // namespace

void PeakMemory::reset() {
  std::ofstream("/proc/self/clear_refs") << "5";
  base_ = status_kb("VmRSS");
}

double PeakMemory::bytes() const { return std::max(0.0, status_kb("VmHWM") - base_); }

Progress::Progress(bool quiet) : enabled_(!quiet && ::isatty(2)) {}
Progress::~Progress() { done(); }

ProgressFn Progress::callback() {
  if (!enabled_) return {};
  return [this](const ProgressEvent& e) {
    const auto now = std::chrono::steady_clock::now();
    if (e.stage != stage_) {
      done();
      stage_ = std::string(e.stage);
      stage_start_ = now;
      return;
    }
    if (now - stage_start_ < std::chrono::seconds(1) ||
        now - last_draw_ < std::chrono::milliseconds(100))
      return;
    last_draw_ = now;
    char line[160];
    if (e.total > 0)
      std::snprintf(line, sizeof line, "\r[%s] %llu / %llu (%.0f%%)   ", stage_.c_str(),
                    (unsigned long long)e.done, (unsigned long long)e.total,
                    100.0 * double(e.done) / double(e.total));
    else
      std::snprintf(line, sizeof line, "\r[%s] %llu   ", stage_.c_str(),
                    (unsigned long long)e.done);
    std::fputs(line, stderr);
    std::fflush(stderr);
    drawn_ = true;
  };
}

void Progress::stage(const std::string& name, const std::string& what) {
  if (!enabled_) return;
  done();
  stage_ = name;
  stage_start_ = std::chrono::steady_clock::now();
  std::fprintf(stderr, "\r[%s] %s   ", name.c_str(), what.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::done() {
  if (drawn_) std::fputs("\r\033[K", stderr);
  drawn_ = false;
  stage_.clear();
}

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += c;
        }
    }
  }
  return o + "\"";
}

Json& Json::add(const std::string& key, double v) {
  if (!std::isfinite(v)) {
    fields_.emplace_back(key, "null");
  } else {
    std::ostringstream s;
    s.precision(10);
    s << v;
    fields_.emplace_back(key, s.str());
  }
  return *this;
}
Json& Json::add(const std::string& key, long long v) {
  fields_.emplace_back(key, std::to_string(v));
  return *this;
}
Json& Json::add(const std::string& key, bool v) {
  fields_.emplace_back(key, v ? "true" : "false");
  return *this;
}
Json& Json::add(const std::string& key, const std::string& v) {
  fields_.emplace_back(key, json_quote(v));
  return *this;
}
Json& Json::add(const std::string& key, const Json& v) {
  fields_.emplace_back(key, v.str());
  return *this;
}
Json& Json::add(const std::string& key, const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json_quote(v[i]);
  fields_.emplace_back(key, s + "]");
  return *this;
}
Json& Json::add(const std::string& key, const std::vector<std::size_t>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  fields_.emplace_back(key, s + "]");
  return *this;
}
std::string Json::str() const {
  std::string s = "{";
  for (std::size_t i = 0; i < fields_.size(); ++i)
    s += (i ? ", " : "") + json_quote(fields_[i].first) + ": " + fields_[i].second;
  return s + "}";
}

CLI::Validator number_in(double lo, double hi) {
  std::ostringstream d;
  if (std::isinf(hi))
    d << "NUMBER >= " << lo;
  else
    d << "NUMBER in [" << lo << ", " << hi << "]";
  const std::string desc = d.str();
  return CLI::Validator(
      [lo, hi, desc](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
          return "value " + s + " is not a " + desc;
        return {};
      },
      desc);
}

std::optional<std::size_t> parse_byte_count(const std::string& s) {
  if (s == "none") return std::numeric_limits<std::size_t>::max();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || !std::isfinite(v) || v < 1) return std::nullopt;
  std::string unit(end);
  double scale = 1;
  if (!unit.empty()) {
    const std::string units = "KMGT";
    const auto k = units.find(static_cast<char>(std::toupper(static_cast<unsigned char>(unit[0]))));
    if (k == std::string::npos) return std::nullopt;
    scale = std::ldexp(1.0, 10 * int(k + 1));
    unit.erase(0, 1);
    if (unit != "" && unit != "B" && unit != "iB") return std::nullopt;
  }
  const double bytes = std::floor(v * scale);
  if (!(bytes < 0x1p63)) return std::nullopt;
  return static_cast<std::size_t>(bytes);
}

CLI::Validator byte_count() {
  const std::string desc = "BYTES (e.g. 8G, 512M, 1e9) or none";
  return CLI::Validator(
      [desc](std::string& s) -> std::string {
        return parse_byte_count(s) ? std::string() : "value " + s + " is not " + desc;
      },
      desc);
}

void check_output_directory(const std::string& path) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError("cannot write " + path + ": directory " + dir.string() + " does not exist");
}

void write_text_file(const std::string& path, const std::string& text) {
  io::OutputTransaction tx;
  const std::string tmp = tx.add(path);
  {
    std::ofstream f(tmp);
    if (!f) throw IoError("cannot write " + path);
    f << text;
    f.close();
    if (!f) throw IoError("cannot write " + path);
  }
  tx.commit();
}

void emit_json(const std::string& target, const Json& j) {
  if (target == "-")
    std::printf("%s\n", j.str().c_str());
  else
    write_text_file(target, j.str() + "\n");
}

}  // namespace treemesh::cli
