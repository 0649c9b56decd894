#pragma once
// A gtest fixture base for the tests that read and write files: every test gets a fresh, empty
// directory of its own, removed after the test, and helpers to name and write files in it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace treemesh::testing {

class TempDirTest : public ::testing::Test {
 protected:
  /// Creates TMP/treemesh_SUITE_TEST_PID (the '/' of typed and parameterised names replaced
  /// by '_'), empty.
  TempDirTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" + info->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = std::filesystem::temp_directory_path() /
           ("treemesh_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDirTest() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  /// The test's directory.
  const std::filesystem::path& dir() const { return dir_; }

  /// The path of the file `name` in the test's directory.
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  /// Writes `content` byte for byte to the file `name` in the test's directory; returns its path.
  std::string write(const std::string& name, const std::string& content) const {
    std::ofstream(dir_ / name, std::ios::binary) << content;
    return path(name);
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace treemesh::testing
