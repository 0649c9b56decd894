// The distributed mesh (distributed/rank_mesh.h) against the serial mesher: the union of the
// ranks' tets is the serial mesh_surface's, tet for tet (each as its sorted vertex
// coordinates); the global ids name each point once; the merged mesh is conforming.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <map>

#include "distributed/mpi_support.h"
#include "treemesh/check/conformity.h"
#include "treemesh/core/error.h"
#include "treemesh/distributed/pvtu_writer.h"
#include "treemesh/distributed/rank_mesh.h"

namespace treemesh::testing {
namespace {

using Tet = std::array<double, 12>;  // four points, sorted lexicographically

Tet tet_of(const mesh::TetMesh& m, const std::array<std::uint32_t, 4>& c) {
  std::array<Vec<3>, 4> p{m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]};
  std::sort(p.begin(), p.end());
  Tet t;
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a) t[3 * i + a] = p[i][a];
  return t;
}

/// Every rank's doubles, concatenated in rank order, on every rank.
std::vector<double> gather_doubles(const std::vector<double>& mine) {
  const auto counts64 = all_gather(static_cast<std::int64_t>(mine.size()));
  std::vector<int> counts(counts64.begin(), counts64.end()), offsets(counts.size());
  int total = 0;
  for (std::size_t r = 0; r < counts.size(); ++r) offsets[r] = total, total += counts[r];
  std::vector<double> all(static_cast<std::size_t>(total));
  MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), counts.data(),
                 offsets.data(), MPI_DOUBLE, MPI_COMM_WORLD);
  return all;
}

class RankMeshTest : public ::testing::TestWithParam<const char*> {};

TEST_P(RankMeshTest, the_union_of_the_ranks_tets_is_the_serial_mesh_and_conforms) {
  const auto s = mpi_input(GetParam());
  const mesh::SurfaceIndex index(s);
  const auto p = band_params(index);
  const double hf = std::ldexp(p.side, -p.depth);
  // The serial mesher at the same finest side (an explicit size: no halving, no repair).
  mesh::Mesh3dParams sp;
  sp.min_size = hf;
  mesh::Mesh3dStats st;
  const mesh::TetMesh serial = mesh::mesh_surface(s, sp, &st);
  ASSERT_EQ(st.non_manifold_edges, 0u) << "the reference would be repaired";
  ASSERT_EQ(st.depth, p.depth);

  const distributed::BandForest f(MPI_COMM_WORLD, index, p);
  const distributed::RankMesh rm = distributed::mesh_rank(f, index);
  EXPECT_GE(rm.halo_layers, distributed::RankMeshParams{}.first_layers);
  EXPECT_EQ(rm.global_cells, static_cast<std::int64_t>(serial.cells.size()));

  // Tets: the gathered coordinate tuples against the serial ones, as sorted lists.
  std::vector<double> mine;
  for (const auto& c : rm.mesh.cells) {
    const Tet t = tet_of(rm.mesh, c);
    mine.insert(mine.end(), t.begin(), t.end());
  }
  const auto flat = gather_doubles(mine);
  std::vector<Tet> got(flat.size() / 12), want;
  for (std::size_t k = 0; k < got.size(); ++k)
    std::copy(flat.begin() + 12 * k, flat.begin() + 12 * (k + 1), got[k].begin());
  for (const auto& c : serial.cells) want.push_back(tet_of(serial, c));
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got.size(), want.size());
  EXPECT_TRUE(got == want) << "the distributed tets differ from the serial ones";

  // Global ids: one point per id, one id per point, ids 0 .. global_vertices - 1.
  std::vector<double> ids;
  for (std::size_t v = 0; v < rm.mesh.vertices.size(); ++v)
    ids.insert(ids.end(), {static_cast<double>(rm.global_id[v]), rm.mesh.vertices[v][0],
                           rm.mesh.vertices[v][1], rm.mesh.vertices[v][2]});
  const auto all_ids = gather_doubles(ids);
  std::map<std::int64_t, Vec<3>> by_id;
  std::map<Vec<3>, std::int64_t> by_point;
  bool consistent = true;
  for (std::size_t k = 0; k < all_ids.size(); k += 4) {
    const auto g = static_cast<std::int64_t>(all_ids[k]);
    const Vec<3> x{all_ids[k + 1], all_ids[k + 2], all_ids[k + 3]};
    consistent = consistent && by_id.emplace(g, x).first->second == x;
    consistent = consistent && by_point.emplace(x, g).first->second == g;
  }
  EXPECT_TRUE(consistent) << "an id names two points or a point has two ids";
  EXPECT_EQ(static_cast<std::int64_t>(by_id.size()), rm.global_vertices);
  EXPECT_EQ(by_id.size(), serial.vertices.size());
  ASSERT_FALSE(by_id.empty());
  EXPECT_EQ(by_id.begin()->first, 0);
  EXPECT_EQ(by_id.rbegin()->first, rm.global_vertices - 1);

  // The merged mesh through the ids: conforming.
  std::vector<double> cells;
  for (const auto& c : rm.mesh.cells)
    for (auto v : c) cells.push_back(static_cast<double>(rm.global_id[v]));
  const auto all_cells = gather_doubles(cells);
  mesh::TetMesh merged;
  merged.vertices.resize(by_id.size());
  for (const auto& [g, x] : by_id) merged.vertices[static_cast<std::size_t>(g)] = x;
  for (std::size_t k = 0; k < all_cells.size(); k += 4) {
    merged.cells.push_back({static_cast<std::uint32_t>(all_cells[k]),
                            static_cast<std::uint32_t>(all_cells[k + 1]),
                            static_cast<std::uint32_t>(all_cells[k + 2]),
                            static_cast<std::uint32_t>(all_cells[k + 3])});
    merged.cell_region.push_back(0);
  }
  const auto v = mesh::is_conforming(merged);
  EXPECT_TRUE(v.ok) << v.message;
}

INSTANTIATE_TEST_SUITE_P(Inputs, RankMeshTest, ::testing::Values("torus", "cylinder", "shell"));

}  // namespace
}  // namespace treemesh::testing

namespace treemesh::testing {
namespace {

// One leaf (a depth-0 root) on every rank count: ranks 1.. hold no leaf. Its lattice has no BCC
// tet, so rank 0's stuffing refuses the surface; every rank must throw that same error (a rank
// left waiting in a collective call would hang the run).
TEST(RankMesh, ranks_without_leaves_and_an_error_on_one_rank_fail_together) {
  const auto s = mpi_input("cylinder");
  const mesh::SurfaceIndex index(s);
  auto p = band_params(index);
  p.origin = {-4, -4, -3};
  p.side = 8;
  p.depth = 0;
  const distributed::BandForest f(MPI_COMM_WORLD, index, p);
  EXPECT_EQ(f.global_leaves(), 1);
  EXPECT_EQ(f.local_leaves(), mpi_rank() == 0 ? 1 : 0);
  try {
    distributed::mesh_rank(f, index);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("crosses a graded lattice tet"), std::string::npos)
        << e.what();
  }
}

TEST(RankMesh, a_piece_that_cannot_be_written_fails_every_rank_with_an_io_error) {
  distributed::RankMesh rm;
  try {
    distributed::write_pvtu(MPI_COMM_WORLD, "/nonexistent-dir/out.pvtu", rm);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nonexistent-dir"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace treemesh::testing
