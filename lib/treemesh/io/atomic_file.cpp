#include "treemesh/io/atomic_file.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "treemesh/core/error.h"

namespace treemesh::io {

namespace fs = std::filesystem;

OutputTransaction::~OutputTransaction() {
  if (committed_) return;
  for (const auto& [tmp, target] : files_) {
    std::error_code ec;
    fs::remove(tmp, ec);
  }
}

std::string OutputTransaction::add(const std::string& target) {
  const fs::path p(target);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError("cannot write " + target + ": directory " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw IoError("cannot write " + target + ": it is a directory");
  std::string tmp = target + ".tmp-" + std::to_string(::getpid());
  files_.emplace_back(tmp, target);
  return tmp;
}

void OutputTransaction::commit() {
  for (const auto& [tmp, target] : files_) {
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) throw IoError("cannot write " + target + ": " + ec.message());
  }
  committed_ = true;
}

}  // namespace treemesh::io
