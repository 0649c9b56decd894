#pragma once
/// @file atomic_file.h
/// All-or-nothing output: writers write to temporary names beside the targets, and `commit`
/// renames them all at the end. A failure (or an exception before commit) removes the temporary
/// files, so no half-written output is ever left under the target name.

#include <string>
#include <vector>

namespace treemesh::io {

class OutputTransaction {
 public:
  OutputTransaction() = default;
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  /// Removes the temporary files of an uncommitted transaction.
  ~OutputTransaction();

  /// Registers `target` and returns the temporary path to write it to ("TARGET.tmp-PID").
  /// @throws IoError when the target's directory does not exist.
  std::string add(const std::string& target);
  /// Renames every temporary file onto its target. @throws IoError naming the file that failed
  /// (the temporaries are removed).
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;  // (temporary, target)
  bool committed_ = false;
};

}  // namespace treemesh::io
