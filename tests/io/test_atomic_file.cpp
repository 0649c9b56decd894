// All-or-nothing output (io/atomic_file.h): nothing appears under a target's name before commit,
// commit replaces an existing target, an uncommitted transaction leaves no file at all, and a
// process killed by SIGKILL in the middle of writing leaves its directory as it was.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"

namespace treemesh::io {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public treemesh::testing::TempDirTest {
 protected:
  std::set<std::string> names() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir())) out.insert(e.path().filename().string());
    return out;
  }
  std::string text(const std::string& name) const {
    std::stringstream ss;
    ss << std::ifstream(path(name)).rdbuf();
    return ss.str();
  }
};

TEST_F(AtomicFile, NothingUnderTheTargetNameBeforeCommit) {
  OutputTransaction tx;
  const std::string w = tx.add(path("a.txt"));
  EXPECT_NE(w, path("a.txt"));
  std::ofstream(w) << "hello";
  EXPECT_FALSE(fs::exists(path("a.txt")));
  tx.commit();
  EXPECT_EQ(text("a.txt"), "hello");
  EXPECT_EQ(names(), (std::set<std::string>{"a.txt"}));  // no temporary left
}

TEST_F(AtomicFile, CommitReplacesAnExistingTarget) {
  write("a.txt", "old content, longer than the new");
  {
    OutputTransaction tx;
    std::ofstream(tx.add(path("a.txt"))) << "new";
    EXPECT_EQ(text("a.txt"), "old content, longer than the new");
    tx.commit();
  }
  EXPECT_EQ(text("a.txt"), "new");
  EXPECT_EQ(names(), (std::set<std::string>{"a.txt"}));
}

TEST_F(AtomicFile, UncommittedTransactionLeavesNothing) {
  {
    OutputTransaction tx;
    std::ofstream(tx.add(path("a.txt"))) << "a";
    std::ofstream(tx.add(path("b.txt"))) << "b";
  }
  EXPECT_TRUE(names().empty());
}

TEST_F(AtomicFile, RefusesAMissingDirectoryAndADirectoryTarget) {
  OutputTransaction tx;
  EXPECT_THROW(tx.add(path("no/such/dir/a.txt")), IoError);
  fs::create_directory(path("d"));
  EXPECT_THROW(tx.add(path("d")), IoError);
}

/// A child process writes two files of a transaction, the second one half, and kills itself
/// with SIGKILL before commit: no destructor runs, yet the directory must stay empty.
TEST_F(AtomicFile, KilledWriterLeavesNoFile) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    OutputTransaction tx;
    std::ofstream a(tx.add(path("a.vtu")));
    a << std::string(1 << 20, 'a');
    a.close();
    std::ofstream b(tx.add(path("b.vtu")));
    b << std::string(1 << 16, 'b');
    b.flush();
    ::raise(SIGKILL);
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_TRUE(names().empty()) << "left behind: " << *names().begin();
}

}  // namespace
}  // namespace treemesh::io
