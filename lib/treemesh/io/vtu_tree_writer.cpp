// Tree -> VTK XML .vtu through VTK's own writer (vtkXMLUnstructuredGridWriter), binary appended
// data, zlib compression. Leaf corners are shared: each corner is keyed by its integer position
// on the grid of the deepest leaf level.
#include "treemesh/io/vtu_tree_writer.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"

namespace treemesh::io {

std::string points_path_for(const std::string& tree_path) {
  const std::string ext = ".vtu";
  if (tree_path.size() > ext.size() &&
      tree_path.compare(tree_path.size() - ext.size(), ext.size(), ext) == 0)
    return tree_path.substr(0, tree_path.size() - ext.size()) + ".points.vtu";
  return tree_path + ".points.vtu";
}

namespace {

struct KeyHash {
  template <class A>
  std::size_t operator()(const A& a) const {
    std::size_t h = 1469598103934665603ull;
    for (auto v : a) h = (h ^ v) * 1099511628211ull;
    return h;
  }
};

void write_grid(vtkUnstructuredGrid* grid, const std::string& path) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetFileName(path.c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  if (w->Write() != 1) throw IoError("cannot write " + path + ": VTK writer failed");
}

}  // namespace

template <int Dim>
void write_tree_vtu(const tree::Orthtree<Dim>& t, const std::string& tree_path,
                    const std::string& points_path) {
  using Tree = tree::Orthtree<Dim>;
  OutputTransaction tx;
  const std::string tree_tmp = tx.add(tree_path);
  const std::string points_tmp = points_path.empty() ? std::string() : tx.add(points_path);

  const int depth = t.depth();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIntArray> level, count;
  level->SetName("level");
  count->SetName("point_count");
  std::unordered_map<std::array<std::uint64_t, Dim>, vtkIdType, KeyHash> corner_id;
  // VTK corner order: quad (0,0) (1,0) (1,1) (0,1); hexahedron the same at z = 0 then z = 1.
  static constexpr int kOrder2[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  t.for_each_leaf([&](tree::NodeId n) {
    const auto& nd = t.node(n);
    const int shift = depth - nd.level;
    vtkIdType ids[8];
    for (int c = 0; c < Tree::kChildren; ++c) {
      std::array<std::uint64_t, Dim> key;
      const int layer = c / 4;
      const int* off = kOrder2[c % 4];
      for (int a = 0; a < Dim; ++a) {
        const int bit = a < 2 ? off[a] : layer;
        key[a] = (nd.coord[a] + bit) << shift;
      }
      auto [it, fresh] = corner_id.try_emplace(key, 0);
      if (fresh) {
        double xyz[3] = {0, 0, 0};
        const double h = t.side(depth);
        for (int a = 0; a < Dim; ++a) xyz[a] = t.origin()[a] + static_cast<double>(key[a]) * h;
        it->second = pts->InsertNextPoint(xyz);
      }
      ids[c] = it->second;
    }
    cells->InsertNextCell(Tree::kChildren, ids);
    level->InsertNextValue(nd.level);
    count->InsertNextValue(static_cast<int>(nd.count));
  });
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

template void write_tree_vtu<2>(const tree::Orthtree<2>&, const std::string&, const std::string&);
template void write_tree_vtu<3>(const tree::Orthtree<3>&, const std::string&, const std::string&);

}  // namespace treemesh::io
