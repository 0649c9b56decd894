#include "treemesh/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "treemesh/core/error.h"

namespace treemesh::io {

namespace fs = std::filesystem;

namespace {
std::string named_temporary(const std::string& target) {
  return target + ".tmp-" + std::to_string(::getpid());
}

/// An unnamed file in `dir` that can be reopened through /proc/self/fd, or -1.
int unnamed_file(const fs::path& dir) {
#ifdef O_TMPFILE
  const int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0666);
  if (fd < 0) return -1;
  // Reopening through /proc needs /proc; without it the named temporary is used.
  struct stat st;
  const std::string proc = "/proc/self/fd/" + std::to_string(fd);
  if (::stat(proc.c_str(), &st) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
#else
  (void)dir;
  return -1;
#endif
}
}  // namespace

OutputTransaction::~OutputTransaction() {
  for (const auto& f : files_) {
    if (f.fd >= 0) {
      ::close(f.fd);  // an unnamed file disappears with its last descriptor
    } else if (!committed_) {
      std::error_code ec;
      fs::remove(f.write_path, ec);
    }
  }
}

std::string OutputTransaction::add(const std::string& target) {
  const fs::path p(target);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError("cannot write " + target + ": directory " + dir.string() + " does not exist");
  if (fs::is_directory(p, ec)) throw IoError("cannot write " + target + ": it is a directory");
  File f{.write_path = named_temporary(target), .target = target, .fd = unnamed_file(dir)};
  if (f.fd >= 0) f.write_path = "/proc/self/fd/" + std::to_string(f.fd);
  files_.push_back(f);
  return f.write_path;
}

void OutputTransaction::commit() {
  for (auto& f : files_) {
    std::string from = f.write_path;
    if (f.fd >= 0) {
      // Give the unnamed file a temporary name, then rename it onto the target (linkat cannot
      // replace an existing file).
      from = named_temporary(f.target);
      ::unlink(from.c_str());
      if (::linkat(AT_FDCWD, f.write_path.c_str(), AT_FDCWD, from.c_str(), AT_SYMLINK_FOLLOW) != 0)
        throw IoError("cannot write " + f.target + ": " + std::strerror(errno));
    }
    std::error_code ec;
    fs::rename(from, f.target, ec);
    if (ec) {
      fs::remove(from, ec);
      throw IoError("cannot write " + f.target + ": " + ec.message());
    }
  }
  committed_ = true;
}

}  // namespace treemesh::io
