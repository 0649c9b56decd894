// The PNG histogram writer (io/histogram_png.h): a valid PNG of the requested size (signature
// and IHDR read back), all or nothing on errors, parameter checks.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "support/temp_dir_test.h"
#include "treemesh/core/error.h"
#include "treemesh/io/histogram_png.h"

namespace treemesh::io {
namespace {

class HistogramPng : public testing::TempDirTest {};

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(static_cast<unsigned char>(s[at])) << 24) |
         (std::uint32_t(static_cast<unsigned char>(s[at + 1])) << 16) |
         (std::uint32_t(static_cast<unsigned char>(s[at + 2])) << 8) |
         std::uint32_t(static_cast<unsigned char>(s[at + 3]));
}

TEST_F(HistogramPng, writes_a_png_of_the_requested_size) {
  std::mt19937 rng(3);
  std::normal_distribution<double> a(60, 15), b(90, 30);
  HistogramSeries s1{"first", {200, 0, 0}, {}}, s2{"second", {0, 0, 200}, {}};
  for (int i = 0; i < 20000; ++i) s1.values.push_back(a(rng)), s2.values.push_back(b(rng));
  s2.values.push_back(std::nan(""));  // ignored
  s2.values.push_back(500);           // clamped into the last bin
  HistogramPlot p;
  p.title = "test";
  p.width = 640;
  p.height = 400;
  const std::string out = path("h.png");
  write_histogram_png(out, p, {s1, s2, {"empty", {0, 0, 0}, {}}});
  std::ifstream f(out, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), {});
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(bytes, 16), 640u);
  EXPECT_EQ(be32(bytes, 20), 400u);
  p.log_y = false;
  EXPECT_NO_THROW(write_histogram_png(path("lin.png"), p, {s1}));
}

TEST_F(HistogramPng, bad_parameters_and_unwritable_paths_leave_nothing) {
  HistogramPlot p;
  p.x_max = p.x_min;
  EXPECT_THROW(write_histogram_png(path("a.png"), p, {}), ParameterError);
  p = {};
  p.bin = 0;
  EXPECT_THROW(write_histogram_png(path("a.png"), p, {}), ParameterError);
  p = {};
  p.width = 100;
  EXPECT_THROW(write_histogram_png(path("a.png"), p, {}), ParameterError);
  EXPECT_THROW(write_histogram_png(path("no/such/dir/a.png"), {}, {}), IoError);
  EXPECT_TRUE(std::filesystem::is_empty(dir()));
}

}  // namespace
}  // namespace treemesh::io
