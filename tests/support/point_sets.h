#pragma once
// Point-set generators and brute-force helpers shared by the tree tests.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "treemesh/core/vec.h"

namespace treemesh::testing {

template <int Dim>
std::vector<Vec<Dim>> uniform_points(std::size_t n, unsigned seed, double lo = 0, double hi = 1) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<Vec<Dim>> p(n);
  for (auto& q : p)
    for (auto& c : q) c = u(rng);
  return p;
}

/// Gaussian mixture: `centres` centres uniform in [0.25, 0.75]^Dim, spread sigma, duplicates removed.
template <int Dim>
std::vector<Vec<Dim>> clustered_points(std::size_t n, std::size_t centres, double sigma,
                                       unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.25, 0.75);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<Vec<Dim>> c(centres);
  for (auto& q : c)
    for (auto& x : q) x = u(rng);
  std::set<Vec<Dim>> seen;
  std::vector<Vec<Dim>> p;
  while (p.size() < n) {
    Vec<Dim> q = c[rng() % centres];
    for (auto& x : q) x += g(rng);
    if (seen.insert(q).second) p.push_back(q);
  }
  return p;
}

/// A regular grid of m^Dim points with spacing `h` starting at `lo`.
template <int Dim>
std::vector<Vec<Dim>> grid_points(int m, double h, double lo = 0) {
  std::vector<Vec<Dim>> p;
  int total = 1;
  for (int a = 0; a < Dim; ++a) total *= m;
  for (int i = 0; i < total; ++i) {
    Vec<Dim> q;
    int x = i;
    for (int a = 0; a < Dim; ++a, x /= m) q[a] = lo + h * (x % m);
    p.push_back(q);
  }
  return p;
}

/// Smallest distance between two points (brute force).
template <int Dim>
double min_distance(const std::vector<Vec<Dim>>& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      best = std::min(best, squared_distance<Dim>(p[i], p[j]));
  return std::sqrt(best);
}

}  // namespace treemesh::testing
