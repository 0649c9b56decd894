// Tree -> VTK XML .vtu through VTK's own writer (vtkXMLUnstructuredGridWriter), binary appended
// data, zlib compression (level 1). Leaf corners are shared: each corner is keyed by its integer
// position on the grid of the deepest leaf level (a flat hash table); the cell arrays are filled
// directly.
#include "treemesh/io/vtu_tree_writer.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/vtk_collection.h"

namespace treemesh::io {

std::string points_path_for(const std::string& tree_path) {
  return companion_vtu_path(tree_path, "_points");
}

namespace {

void write_grid(vtkUnstructuredGrid* grid, const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  w->SetCompressionLevel(1);  // fastest: large trees write several times faster than level 5
  if (w->Write() != 1) throw IoError("cannot write " + path + ": VTK writer failed");
}

}  // namespace

/// Corner ids by integer corner position on the grid of the deepest level: an open-addressing
/// table on the linear grid index (2^depth + 1)^Dim when it fits 64 bits, else a std::map.
template <int Dim>
class CornerIndex {
 public:
  CornerIndex(int depth, std::size_t expected) : depth_(depth) {
    linear_ = depth * Dim < 62 && expected < (std::size_t(1) << 30);
    if (linear_) {
      std::size_t cap = 16;
      bits_ = 4;
      while (cap < 2 * expected) cap <<= 1, ++bits_;
      keys_.assign(cap, kEmpty);
      ids_.resize(cap);
    }
  }
  /// Returns {id, inserted}; a new corner gets id `next`.
  std::pair<vtkIdType, bool> insert(const std::array<std::uint64_t, Dim>& c, vtkIdType next) {
    if (!linear_) {
      auto [it, fresh] = map_.try_emplace(c, next);
      return {it->second, fresh};
    }
    std::uint64_t key = 0;
    for (int a = Dim - 1; a >= 0; --a) key = key * ((std::uint64_t(1) << depth_) + 1) + c[a];
    const std::size_t mask = keys_.size() - 1;
    std::size_t h = static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> (64 - bits_));
    while (keys_[h] != kEmpty) {
      if (keys_[h] == key) return {static_cast<vtkIdType>(ids_[h]), false};
      h = (h + 1) & mask;
    }
    keys_[h] = key;
    ids_[h] = static_cast<std::uint32_t>(next);
    return {next, true};
  }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t(0);
  int depth_;
  int bits_ = 0;
  bool linear_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
  std::map<std::array<std::uint64_t, Dim>, vtkIdType> map_;
};

template <int Dim>
void write_tree_vtu(const tree::Orthtree<Dim>& t, const std::string& tree_path,
                    const std::string& points_path, const ProgressFn& progress) {
  using Tree = tree::Orthtree<Dim>;
  OutputTransaction tx;
  const std::string tree_tmp = tx.add(tree_path);
  const std::string points_tmp = points_path.empty() ? std::string() : tx.add(points_path);
  if (!points_path.empty()) {
    const std::string pvd = collection_path_for(tree_path);
    write_collection(tx.add(pvd), pvd, {{"leaves", tree_path}, {"points", points_path}});
  }

  const int depth = t.depth();
  const std::size_t leaves = t.leaf_count();
  const double h = t.side(depth);
  // Distinct corners: about 1.2 per leaf (each corner is shared by up to 2^Dim leaves).
  CornerIndex<Dim> index(depth, leaves + leaves / 4 + 64);
  std::vector<double> xyz;
  xyz.reserve(3 * (leaves + leaves / 4 + 64));
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(leaves + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(leaves * Tree::kChildren));
  vtkNew<vtkIntArray> level, count;
  level->SetName("level");
  count->SetName("point_count");
  level->SetNumberOfValues(static_cast<vtkIdType>(leaves));
  count->SetNumberOfValues(static_cast<vtkIdType>(leaves));
  // VTK corner order: quad (0,0) (1,0) (1,1) (0,1); hexahedron the same at z = 0 then z = 1.
  static constexpr int kOrder2[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  vtkIdType cell = 0, conn = 0, npts = 0;
  t.for_each_leaf([&](tree::NodeId n) {
    const auto& nd = t.node(n);
    const int shift = depth - nd.level;
    offsets->SetValue(cell, conn);
    for (int c = 0; c < Tree::kChildren; ++c) {
      std::array<std::uint64_t, Dim> key;
      const int* off = kOrder2[c % 4];
      for (int a = 0; a < Dim; ++a) key[a] = (nd.coord[a] + (a < 2 ? off[a] : c / 4)) << shift;
      auto [id, fresh] = index.insert(key, npts);
      if (fresh) {
        ++npts;
        for (int a = 0; a < 3; ++a)
          xyz.push_back(a < Dim ? t.origin()[a] + static_cast<double>(key[a]) * h : 0.0);
      }
      connectivity->SetValue(conn++, id);
    }
    level->SetValue(cell, nd.level);
    count->SetValue(cell, static_cast<int>(nd.count));
    ++cell;
    if (progress && (cell & 0xfffff) == 0) progress({"write", std::uint64_t(cell), leaves});
  });
  offsets->SetValue(cell, conn);
  vtkNew<vtkDoubleArray> coords;
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(npts);
  std::copy(xyz.begin(), xyz.end(), coords->GetPointer(0));
  vtkNew<vtkPoints> pts;
  pts->SetData(coords);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(pts);
  grid->SetCells(Dim == 2 ? VTK_QUAD : VTK_HEXAHEDRON, cells);
  grid->GetCellData()->AddArray(level);
  grid->GetCellData()->AddArray(count);
  write_grid(grid, tree_tmp);

  if (!points_tmp.empty()) {
    vtkNew<vtkPoints> ppts;
    ppts->SetDataTypeToDouble();
    vtkNew<vtkCellArray> verts;
    vtkNew<vtkIntArray> leaf_level;
    leaf_level->SetName("leaf_level");
    for (tree::PointId i = 0; i < t.point_id_count(); ++i) {
      if (!t.is_live(i)) continue;
      double xyz[3] = {0, 0, 0};
      for (int a = 0; a < Dim; ++a) xyz[a] = t.point(i)[a];
      vtkIdType id = ppts->InsertNextPoint(xyz);
      verts->InsertNextCell(1, &id);
      leaf_level->InsertNextValue(t.node(t.leaf_of(i)).level);
    }
    vtkNew<vtkUnstructuredGrid> pg;
    pg->SetPoints(ppts);
    pg->SetCells(VTK_VERTEX, verts);
    pg->GetPointData()->AddArray(leaf_level);
    write_grid(pg, points_tmp);
  }
  tx.commit();
}

template void write_tree_vtu<2>(const tree::Orthtree<2>&, const std::string&, const std::string&,
                                 const ProgressFn&);
template void write_tree_vtu<3>(const tree::Orthtree<3>&, const std::string&, const std::string&,
                                 const ProgressFn&);

}  // namespace treemesh::io
