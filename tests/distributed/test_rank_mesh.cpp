// The distributed mesh (distributed/rank_mesh.h, rank_tags.h, pvtu_writer.h) against the serial
// mesher: the union of the ranks' tets is the serial mesh_surface's, tet for tet (each as its
// sorted vertex coordinates) with its region, and so are the boundary facets with their markers;
// the global ids name each point once; the merged mesh is conforming; the gathered mesh, the
// pieces read back and the gathered files read back are the serial mesh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <iterator>
#include <map>
#include <set>
#include <string>

#include "distributed/mpi_support.h"
#include "treemesh/check/conformity.h"
#include "treemesh/core/error.h"
#include "treemesh/distributed/pvtu_writer.h"
#include "treemesh/distributed/rank_mesh.h"
#include "treemesh/distributed/rank_tags.h"
#include "treemesh/io/mesh_file.h"

namespace treemesh::testing {
namespace {

using Tet = std::array<double, 12>;  // four points, sorted lexicographically
using TetKey = std::array<double, 13>;    // the tet, then its region
using FacetKey = std::array<double, 10>;  // three points sorted, then the marker

Tet tet_of(const mesh::TetMesh& m, const std::array<std::uint32_t, 4>& c) {
  std::array<Vec<3>, 4> p{m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], m.vertices[c[3]]};
  std::sort(p.begin(), p.end());
  Tet t;
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a < 3; ++a) t[3 * i + a] = p[i][a];
  return t;
}

TetKey tet_key(const mesh::TetMesh& m, std::size_t c) {
  const Tet t = tet_of(m, m.cells[c]);
  TetKey k;
  std::copy(t.begin(), t.end(), k.begin());
  k[12] = m.cell_region[c];
  return k;
}

FacetKey facet_key(const mesh::TetMesh& m, std::size_t f) {
  const auto& b = m.boundary[f];
  std::array<Vec<3>, 3> p{m.vertices[b[0]], m.vertices[b[1]], m.vertices[b[2]]};
  std::sort(p.begin(), p.end());
  FacetKey k;
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) k[3 * i + a] = p[i][a];
  k[9] = m.boundary_marker[f];
  return k;
}

/// A mesh's tets with regions and facets with markers, each list sorted.
struct MeshKeys {
  std::vector<TetKey> tets;
  std::vector<FacetKey> facets;
  bool operator==(const MeshKeys&) const = default;
};

MeshKeys keys_of(const mesh::TetMesh& m) {
  MeshKeys k;
  for (std::size_t c = 0; c < m.cells.size(); ++c) k.tets.push_back(tet_key(m, c));
  for (std::size_t f = 0; f < m.boundary.size(); ++f) k.facets.push_back(facet_key(m, f));
  std::sort(k.tets.begin(), k.tets.end());
  std::sort(k.facets.begin(), k.facets.end());
  return k;
}

/// The first differences of two key lists, for a failure message.
template <class K>
std::string first_difference(const std::vector<K>& got, const std::vector<K>& want) {
  std::vector<K> extra, missing;
  std::set_difference(got.begin(), got.end(), want.begin(), want.end(), std::back_inserter(extra));
  std::set_difference(want.begin(), want.end(), got.begin(), got.end(),
                      std::back_inserter(missing));
  return std::to_string(got.size()) + " against " + std::to_string(want.size()) + ", " +
         std::to_string(extra.size()) + " extra, " + std::to_string(missing.size()) + " missing" +
         (extra.empty() ? "" : ", first extra tag " + std::to_string(extra[0].back())) +
         (missing.empty() ? "" : ", first missing tag " + std::to_string(missing[0].back()));
}

void expect_same(const MeshKeys& got, const MeshKeys& want, const std::string& what) {
  EXPECT_TRUE(got.tets == want.tets)
      << what << ": tets with regions differ: " << first_difference(got.tets, want.tets);
  EXPECT_TRUE(got.facets == want.facets)
      << what << ": facets with markers differ: " << first_difference(got.facets, want.facets);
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

/// The union of the ranks' keys, on every rank.
MeshKeys union_keys(const mesh::TetMesh& m) {
  const MeshKeys mine = keys_of(m);
  std::vector<double> t, f;
  for (const auto& k : mine.tets) t.insert(t.end(), k.begin(), k.end());
  for (const auto& k : mine.facets) f.insert(f.end(), k.begin(), k.end());
  const auto all_t = gather_doubles(t), all_f = gather_doubles(f);
  MeshKeys all;
  all.tets.resize(all_t.size() / 13);
  all.facets.resize(all_f.size() / 10);
  for (std::size_t i = 0; i < all.tets.size(); ++i)
    std::copy(all_t.begin() + 13 * i, all_t.begin() + 13 * (i + 1), all.tets[i].begin());
  for (std::size_t i = 0; i < all.facets.size(); ++i)
    std::copy(all_f.begin() + 10 * i, all_f.begin() + 10 * (i + 1), all.facets[i].begin());
  std::sort(all.tets.begin(), all.tets.end());
  std::sort(all.facets.begin(), all.facets.end());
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
  distributed::RankMesh rm = distributed::mesh_rank(f, index);
  EXPECT_GE(rm.halo_layers, distributed::RankMeshParams{}.first_layers);
  const std::size_t regions = distributed::tag_rank_mesh(MPI_COMM_WORLD, rm, s, index);
  EXPECT_EQ(regions, st.regions);
  EXPECT_EQ(rm.mesh.marker_names, serial.marker_names);
  // Tets with their regions, facets with their markers: the union is the serial mesh.
  expect_same(union_keys(rm.mesh), keys_of(serial), "the union of the ranks");
  if (std::string(GetParam()) == "groups") {  // the case is not trivial: 2 regions, 4 markers
    EXPECT_EQ(st.regions, 2u);
    EXPECT_EQ(std::set<int>(serial.boundary_marker.begin(), serial.boundary_marker.end()).size(),
              4u);
  }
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

INSTANTIATE_TEST_SUITE_P(Inputs, RankMeshTest,
                         ::testing::Values("torus", "cylinder", "shell", "groups"));

/// A directory every rank sees (rank 0's pid), empty, removed at the end.
class SharedDir {
 public:
  explicit SharedDir(const std::string& name) {
    long pid = ::getpid();
    MPI_Bcast(&pid, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    dir_ = std::filesystem::temp_directory_path() /
           ("treemesh_mpi_" + name + "_" + std::to_string(pid));
    if (mpi_rank() == 0) {
      std::filesystem::remove_all(dir_);
      std::filesystem::create_directories(dir_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  ~SharedDir() {
    MPI_Barrier(MPI_COMM_WORLD);
    std::error_code ec;
    if (mpi_rank() == 0) std::filesystem::remove_all(dir_, ec);
  }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

 private:
  std::filesystem::path dir_;
};

class GatherTest : public ::testing::TestWithParam<const char*> {};

// The pieces read back (io::read_mesh, each with its boundary file), the gathered mesh and the
// gathered .msh and .vtu read back: each the serial mesh with its regions and markers; the
// gathered mesh conforming, with the serial names.
TEST_P(GatherTest, pieces_and_the_gathered_mesh_read_back_as_the_serial_mesh) {
  const auto s = mpi_input(GetParam());
  const mesh::SurfaceIndex index(s);
  const auto p = band_params(index);
  mesh::Mesh3dParams sp;
  sp.min_size = std::ldexp(p.side, -p.depth);
  const mesh::TetMesh serial = mesh::mesh_surface(s, sp);
  const MeshKeys want = keys_of(serial);
  const distributed::BandForest f(MPI_COMM_WORLD, index, p);
  distributed::RankMesh rm = distributed::mesh_rank(f, index);
  distributed::tag_rank_mesh(MPI_COMM_WORLD, rm, s, index);
  const SharedDir dir(std::string("gather_") + GetParam());

  distributed::write_pvtu(MPI_COMM_WORLD, dir.path("out.pvtu"), rm);
  const auto piece = io::read_mesh<3>(distributed::piece_path(dir.path("out.pvtu"), mpi_rank()));
  EXPECT_EQ(piece.marker_names, serial.marker_names);
  expect_same(union_keys(piece), want, "the pieces read back");
  if (mpi_rank() == 0)
    for (const char* f : {"out.pvtu", "out_boundary.pvtu", "out.pvd"})
      EXPECT_TRUE(std::filesystem::exists(dir.path(f))) << f;

  const mesh::TetMesh whole = distributed::gather_mesh(MPI_COMM_WORLD, rm);
  if (mpi_rank() != 0) {
    EXPECT_TRUE(whole.cells.empty());
    return;
  }
  EXPECT_EQ(whole.vertices.size(), serial.vertices.size());
  EXPECT_EQ(whole.marker_names, serial.marker_names);
  expect_same(keys_of(whole), want, "the gathered mesh");
  const auto v = mesh::is_conforming(whole);
  EXPECT_TRUE(v.ok) << v.message;
  for (const char* file : {"whole.msh", "whole.vtu"}) {
    io::write_mesh(whole, dir.path(file));
    const auto back = io::read_mesh<3>(dir.path(file));
    expect_same(keys_of(back), want, file);
    const auto bv = mesh::is_conforming(back);
    EXPECT_TRUE(bv.ok) << file << ": " << bv.message;
    // .msh names every physical group ("marker_k" when unnamed): the serial names are among them.
    for (const auto& [k, name] : serial.marker_names)
      EXPECT_EQ(back.marker_names.count(k) ? back.marker_names.at(k) : "", name) << file;
    if (std::string(file) == "whole.vtu") EXPECT_EQ(back.marker_names, serial.marker_names);
  }
}

INSTANTIATE_TEST_SUITE_P(Inputs, GatherTest, ::testing::Values("torus", "groups"));

// The last rank's piece cannot be written (a directory holds its name): every rank gets the
// IoError, and rank 0 writes no index (a .pvtu naming a missing piece would be a broken result).
TEST(RankMesh, a_failed_piece_leaves_no_index) {
  const SharedDir dir("failed_piece");
  const std::string out = dir.path("out.pvtu");
  if (mpi_rank() == 0) std::filesystem::create_directory(distributed::piece_path(out, mpi_size() - 1));
  MPI_Barrier(MPI_COMM_WORLD);
  distributed::RankMesh rm;
  try {
    distributed::write_pvtu(MPI_COMM_WORLD, out, rm);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("_" + std::string(mpi_size() - 1 < 10 ? "000" : "00") +
                                         std::to_string(mpi_size() - 1)),
              std::string::npos)
        << e.what();
  }
  if (mpi_rank() == 0)
    for (const char* f : {"out.pvtu", "out_boundary.pvtu", "out.pvd"})
      EXPECT_FALSE(std::filesystem::exists(dir.path(f))) << f;
}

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
