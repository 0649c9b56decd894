#pragma once
/// @file atomic_file.h
/// All-or-nothing output: writers write to temporary files beside the targets, and `commit`
/// gives them their names at the end. A failure (or an exception before commit) removes the
/// temporary files, so no half-written output is ever left under the target name.
///
/// Where the file system allows it (Linux O_TMPFILE: ext4, xfs, btrfs, tmpfs), a temporary file
/// has no name at all until commit: a process killed while writing (even by SIGKILL or the
/// kernel's out-of-memory killer) leaves nothing behind, because the kernel frees an unnamed
/// file when its last descriptor closes. The writer opens it through "/proc/self/fd/N". Elsewhere
/// the temporary is "TARGET.tmp-PID", removed on failure but left behind by a kill.

#include <string>
#include <vector>

#include "treemesh/core/export.h"

namespace treemesh::io {

class TREEMESH_API OutputTransaction {
 public:
  OutputTransaction() = default;
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  /// Removes (or closes) the temporary files of an uncommitted transaction.
  ~OutputTransaction();

  /// Registers `target` and returns the path to write it to: "/proc/self/fd/N" (an unnamed file
  /// in the target's directory) or "TARGET.tmp-PID".
  /// @throws IoError when the target's directory does not exist or the target is a directory.
  std::string add(const std::string& target);
  /// Names every temporary file as its target (linked to "TARGET.tmp-PID", then renamed, so an
  /// existing target is replaced atomically), in a vfork()ed child, so that a SIGKILL of this
  /// process during the commit cannot stop it half-way: a killed run leaves no file or all of
  /// them. Inside an OutputScope of another transaction, hands the files to that one instead.
  /// @throws IoError naming the file that failed.
  void commit();

 private:
  friend class OutputScope;
  struct File {
    std::string write_path, target;
    int fd = -1;  ///< the unnamed file's descriptor, or -1 for a named temporary
  };
  std::vector<File> files_;
  bool committed_ = false;
};

/// While alive, commit() of every other transaction on this thread moves its files into
/// `outer`, whose own commit then names them all at once (several writers' files as one set).
class TREEMESH_API OutputScope {
 public:
  explicit OutputScope(OutputTransaction& outer);
  ~OutputScope();
  OutputScope(const OutputScope&) = delete;
  OutputScope& operator=(const OutputScope&) = delete;

 private:
  OutputTransaction* prev_;
};

}  // namespace treemesh::io
