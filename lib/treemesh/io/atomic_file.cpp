#include "treemesh/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "treemesh/core/error.h"

namespace treemesh::io {

namespace fs = std::filesystem;

namespace {
thread_local OutputTransaction* t_outer = nullptr;  // the innermost OutputScope's

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TREEMESH_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define TREEMESH_SANITIZED 1
#endif
#endif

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
  if (t_outer != nullptr && t_outer != this) {
    // An OutputScope is open: the outer transaction names these files with its own.
    for (auto& f : files_) t_outer->files_.push_back(f);
    files_.clear();
    committed_ = true;
    return;
  }
  // The renames run in a child process: SIGKILL stops only the parent (which waits for the
  // child), so once the first file is named the others follow, and a killed run leaves
  // nothing or the whole set (the set appears a few system calls after the parent's death).
  // The child only makes system calls on strings prepared here.
  const std::size_t n = files_.size();
  std::vector<std::string> from(n);
  for (std::size_t i = 0; i < n; ++i)
    from[i] = files_[i].fd >= 0 ? named_temporary(files_[i].target) : files_[i].write_path;
  int pipe_fd[2];
  if (::pipe2(pipe_fd, O_CLOEXEC) != 0)
    throw IoError("cannot write " + (n ? files_[0].target : std::string()) + ": " +
                  std::strerror(errno));
    // vfork() (no copy of the address space; called here, as a vfork()ed child must not return
    // from the function that forked); fork() under the sanitizers, whose run-time state a
    // vfork()ed child would share with its parent. The child only makes system calls.
#ifdef TREEMESH_SANITIZED
  const pid_t pid = ::fork();
#else
  const pid_t pid = ::vfork();
#endif
  if (pid == 0) {
    for (std::size_t i = 0; i < n; ++i) {
      const File& f = files_[i];
      int failed = 0;
      if (f.fd >= 0) {
        // A temporary name first, then the rename onto the target (linkat cannot replace).
        ::unlink(from[i].c_str());
        if (::linkat(AT_FDCWD, f.write_path.c_str(), AT_FDCWD, from[i].c_str(),
                     AT_SYMLINK_FOLLOW) != 0)
          failed = errno;
      }
      if (!failed && ::rename(from[i].c_str(), f.target.c_str()) != 0) {
        failed = errno;
        ::unlink(from[i].c_str());
      }
      if (failed) {
        const int report[2] = {static_cast<int>(i), failed};
        (void)!::write(pipe_fd[1], report, sizeof report);
        ::_exit(1);
      }
    }
    ::_exit(0);
  }
  ::close(pipe_fd[1]);
  int status = 0;
  const bool started = pid > 0;
  if (started)
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  int report[2] = {-1, 0};
  const bool reported = ::read(pipe_fd[0], report, sizeof report) == sizeof report;
  ::close(pipe_fd[0]);
  if (!started)
    throw IoError("cannot write the output: vfork failed: " + std::string(std::strerror(errno)));
  if (reported && report[0] >= 0 && static_cast<std::size_t>(report[0]) < n)
    throw IoError("cannot write " + files_[report[0]].target + ": " + std::strerror(report[1]));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw IoError("cannot write " + (n ? files_[0].target : std::string()) +
                  ": the renaming process failed");
  committed_ = true;
}

OutputScope::OutputScope(OutputTransaction& outer) : prev_(t_outer) { t_outer = &outer; }

OutputScope::~OutputScope() { t_outer = prev_; }

}  // namespace treemesh::io
