// Every error path of the tree module, with its message.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "treemesh/core/error.h"
#include "treemesh/tree/direction.h"
#include "treemesh/tree/orthtree.h"

namespace treemesh::tree {
namespace {

template <class E, class F>
void expect_error(F&& f, const std::string& needle) {
  try {
    f();
    FAIL() << "no exception; expected one containing '" << needle << "'";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TreeErrors, empty_point_set) {
  expect_error<InputError>([] { Quadtree::build(std::vector<Vec<2>>{}); }, "empty point set");
}

TEST(TreeErrors, nan_and_inf_coordinates_name_the_point) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_error<InputError>([&] { Quadtree::build(std::vector<Vec<2>>{{0, 0}, {1, 1}, {nan, 2}}); },
                           "point 2 (0-based) has a non-finite coordinate (nan, 2)");
  expect_error<InputError>([&] { Octree::build(std::vector<Vec<3>>{{0, 0, inf}}); },
                           "point 0 (0-based) has a non-finite coordinate");
}

TEST(TreeErrors, zero_capacity) {
  expect_error<ParameterError>(
      [] { Quadtree::build(std::vector<Vec<2>>{{0, 0}, {1, 1}}, {.capacity = 0}); },
      "capacity must be at least 1 (got 0)");
}

TEST(TreeErrors, unrepresentable_and_negative_depth) {
  // Root [0,1]: planes below depth 53 are not exact doubles.
  expect_error<ParameterError>(
      [] { Quadtree::build(std::vector<Vec<2>>{{0, 0}, {1, 1}}, {.max_depth = 60}); },
      "max_depth 60 cannot be represented");
  // Far from the origin far fewer levels are exact.
  expect_error<ParameterError>(
      [] { Octree::build(std::vector<Vec<3>>{{1e12, 0, 0}, {1e12 + 1, 1, 1}}, {.max_depth = 40}); },
      "below depth 13");
  expect_error<ParameterError>(
      [] { Quadtree::build(std::vector<Vec<2>>{{0, 0}, {1, 1}}, {.max_depth = -1}); },
      "max_depth must be >= 0");
  EXPECT_EQ(Quadtree::max_representable_depth({0, 0}, 1.0), 53);
}

TEST(TreeErrors, all_points_identical) {
  expect_error<InputError>(
      [] { Octree::build(std::vector<Vec<3>>(4, Vec<3>{0.5, 0.25, 1})); },
      "all 4 points are identical at (0.5, 0.25, 1)");
  // A single point is fine: a cube around it.
  auto t = Quadtree::build(std::vector<Vec<2>>{{3, 3}});
  EXPECT_EQ(t.size(), 1u);
}

TEST(TreeErrors, explicit_root_must_be_aligned_and_contain_the_points) {
  const std::vector<Vec<2>> pts{{0.5, 0.5}};
  expect_error<ParameterError>([&] { Quadtree::build(pts, {0, 0}, 3.0); }, "power of two");
  // An origin off the grid of the deepest cells makes deep planes inexact.
  expect_error<ParameterError>([&] { Quadtree::build(pts, {0.1, 0}, 1.0, {.max_depth = 53}); },
                               "cannot be represented");
  EXPECT_NO_THROW(Quadtree::build(pts, {0.25, 0}, 1.0));
  expect_error<InputError>([&] { Quadtree::build(pts, {2, 2}, 2.0); },
                           "point 0 (0-based) at (0.5, 0.5) lies outside the root cube");
}

TEST(TreeErrors, insert_and_remove) {
  auto t = Quadtree::build(std::vector<Vec<2>>{{0.1, 0.1}, {0.9, 0.9}});
  expect_error<InputError>([&] { t.insert({5, 5}); }, "outside the root cube");
  expect_error<InputError>([&] { t.insert({std::nan(""), 0}); }, "non-finite");
  t.remove(0);
  expect_error<InputError>([&] { t.remove(0); }, "cannot remove point 0");
  expect_error<InputError>([&] { t.remove(77); }, "cannot remove point 77");
  Quadtree empty;
  expect_error<InputError>([&] { empty.insert({0, 0}); }, "empty tree");
}

TEST(TreeErrors, unknown_balance_kind) {
  expect_error<ParameterError>([] { parse_balance_kind("edgy"); }, "unknown balance kind 'edgy'");
  EXPECT_EQ(parse_balance_kind("face_edge"), BalanceKind::face_edge);
}

}  // namespace
}  // namespace treemesh::tree
