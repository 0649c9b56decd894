// .vtu meshes through VTK's XML writer and reader (mesh_file.h has the format).
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/detail/mesh_formats.h"
#include "treemesh/io/detail/vtk_errors.h"

namespace treemesh::io::detail {

namespace fs = std::filesystem;
using mesh::SimplexMesh;

namespace {

void write_grid(vtkUnstructuredGrid* grid, const std::string& tmp, const std::string& target) {
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  vtkNew<VtkErrors> errors;
  errors->watch(w);
  w->SetFileName(tmp.c_str());
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->SetCompressorTypeToZLib();
  w->SetCompressionLevel(1);
  if (w->Write() != 1 || !errors->error.empty())
    throw IoError("cannot write " + target + ": VTK writer failed" +
                  (errors->error.empty() ? std::string() : ": " + errors->error));
}

/// Points (x, y, z) with z = 0 in 2D.
template <int Dim>
vtkNew<vtkPoints> vtk_points(const SimplexMesh<Dim>& m) {
  vtkNew<vtkDoubleArray> coords;
  coords->SetNumberOfComponents(3);
  coords->SetNumberOfTuples(static_cast<vtkIdType>(m.vertices.size()));
  double* out = coords->GetPointer(0);
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    for (int a = 0; a < 3; ++a) out[3 * v + a] = a < Dim ? m.vertices[v][a] : 0.0;
  vtkNew<vtkPoints> pts;
  pts->SetData(coords);
  return pts;
}

template <std::size_t N>
vtkNew<vtkCellArray> vtk_cells(const std::vector<std::array<std::uint32_t, N>>& cells) {
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(cells.size() + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(cells.size() * N));
  vtkIdType k = 0;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    offsets->SetValue(static_cast<vtkIdType>(c), k);
    for (auto v : cells[c]) connectivity->SetValue(k++, static_cast<vtkIdType>(v));
  }
  offsets->SetValue(static_cast<vtkIdType>(cells.size()), k);
  vtkNew<vtkCellArray> out;
  out->SetData(offsets, connectivity);
  return out;
}

/// FieldData naming integer tags the way meshio names Gmsh's physical groups (field_data):
/// one Int32 array per named tag, called by the name, holding (tag, dimension): dimension Dim
/// for regions, Dim - 1 for markers. A name used twice gets " (marker)" on its second use.
void add_tag_names(vtkUnstructuredGrid* grid, const std::map<int, std::string>& names, int dim,
                   const char* kind) {
  for (const auto& [tag, name] : names) {
    if (name.empty()) continue;
    std::string key = safe_name(name);
    if (grid->GetFieldData()->GetAbstractArray(key.c_str())) key += std::string(" (") + kind + ")";
    vtkNew<vtkIntArray> a;
    a->SetName(key.c_str());
    a->InsertNextValue(tag);
    a->InsertNextValue(dim);
    grid->GetFieldData()->AddArray(a);
  }
}

/// The names of add_tag_names read back: every two-value integer FieldData array whose
/// dimension is `dim` names tag value 0.
void read_tag_names(vtkUnstructuredGrid* grid, int dim, std::map<int, std::string>& names) {
  vtkFieldData* fd = grid->GetFieldData();
  if (!fd) return;
  for (int i = 0; i < fd->GetNumberOfArrays(); ++i) {
    vtkDataArray* a = fd->GetArray(i);
    if (!a || !a->GetName() || !vtkIntArray::SafeDownCast(a) || a->GetNumberOfComponents() != 1 ||
        a->GetNumberOfTuples() != 2 || a->GetTuple1(1) != dim)
      continue;
    const double tag = a->GetTuple1(0);
    if (std::abs(tag) <= 2e9) names[static_cast<int>(tag)] = a->GetName();
  }
}

vtkNew<vtkIntArray> vtk_ints(const char* name, const std::vector<int>& values) {
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  return a;
}

}  // namespace

template <int Dim>
void write_vtu(const SimplexMesh<Dim>& m, const std::string& path, const MeshWriteOptions& opt) {
  OutputTransaction tx;
  const std::string tmp = tx.add(path);
  const std::string bpath = boundary_vtu_path_for(path);
  const std::string btmp = opt.boundary_file ? tx.add(bpath) : std::string();
  auto pts = vtk_points(m);

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(pts);
  grid->SetCells(Dim == 2 ? VTK_TRIANGLE : VTK_TETRA, vtk_cells(m.cells));
  grid->GetCellData()->AddArray(vtk_ints("region", m.cell_region));
  add_tag_names(grid, m.region_names, Dim, "region");
  add_tag_names(grid, m.marker_names, Dim - 1, "marker");
  if (opt.quality_data) {
    vtkNew<vtkDoubleArray> min_angle, max_angle, quality;
    min_angle->SetName("min_angle");
    max_angle->SetName("max_angle");
    quality->SetName("quality");
    for (auto* a : {min_angle.Get(), max_angle.Get(), quality.Get()})
      a->SetNumberOfValues(static_cast<vtkIdType>(m.cells.size()));
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      const mesh::CellQuality q = mesh::cell_quality(m, c);
      const auto i = static_cast<vtkIdType>(c);
      min_angle->SetValue(i, q.min_angle);
      max_angle->SetValue(i, q.max_angle);
      quality->SetValue(i, q.radius_ratio);
    }
    grid->GetCellData()->AddArray(min_angle);
    grid->GetCellData()->AddArray(max_angle);
    grid->GetCellData()->AddArray(quality);
  }
  write_grid(grid, tmp, path);

  if (opt.boundary_file) {
    vtkNew<vtkUnstructuredGrid> bgrid;
    bgrid->SetPoints(pts);
    bgrid->SetCells(Dim == 2 ? VTK_LINE : VTK_TRIANGLE, vtk_cells(m.boundary));
    bgrid->GetCellData()->AddArray(vtk_ints("marker", m.boundary_marker));
    add_tag_names(bgrid, m.marker_names, Dim - 1, "marker");
    write_grid(bgrid, btmp, bpath);
  }
  tx.commit();
}

// ---- .vtu --------------------------------------------------------------------------------------

namespace {

/// Reads a .vtu into `raw` (appending when `facets_only`: then only lines and triangles, and the
/// point count must match).
void read_vtu_into(const std::string& path, RawMesh& raw, bool facets_only) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError("cannot open " + path + ": no such file");
  if (std::FILE* f = std::fopen(path.c_str(), "rb")) {
    std::fclose(f);
  } else {
    throw IoError("cannot open " + path + ": " + std::strerror(errno));
  }
  vtkNew<vtkXMLUnstructuredGridReader> r;
  vtkNew<VtkErrors> errors;
  errors->watch(r);
  r->SetReaderErrorObserver(errors);
  r->SetParserErrorObserver(errors);
  r->SetFileName(path.c_str());
  r->Update();
  vtkUnstructuredGrid* g = r->GetOutput();
  if (!errors->error.empty() || !g)
    throw InputError(path + ": not a readable VTK XML UnstructuredGrid file: " +
                     (errors->error.empty() ? std::string("no output") : errors->error));
  const vtkIdType np = g->GetNumberOfPoints();
  if (facets_only) {
    if (static_cast<std::size_t>(np) != raw.points.size())
      throw InputError(path + " has " + std::to_string(np) + " points but its mesh file has " +
                       std::to_string(raw.points.size()) + ": it is not that mesh's boundary");
  } else {
    raw.points.resize(static_cast<std::size_t>(np));
    for (vtkIdType i = 0; i < np; ++i) {
      g->GetPoint(i, raw.points[static_cast<std::size_t>(i)].data());
      if (!is_finite<3>(raw.points[static_cast<std::size_t>(i)]))
        throw InputError(path + ": point " + std::to_string(i) + " is not finite");
    }
  }
  vtkDataArray* region = g->GetCellData()->GetArray("region");
  vtkDataArray* marker = g->GetCellData()->GetArray("marker");
  if (region && region->GetNumberOfComponents() != 1) region = nullptr;
  if (marker && marker->GetNumberOfComponents() != 1) marker = nullptr;
  auto tag = [&](vtkDataArray* first, vtkDataArray* second, vtkIdType c) {
    vtkDataArray* a = first ? first : second;
    if (!a) return 0;
    const double x = a->GetTuple1(c);
    if (!std::isfinite(x) || std::abs(x) > 2e9)
      throw InputError(path + ": cell " + std::to_string(c) + " has " + a->GetName() + " " +
                       std::to_string(x) + ", not an int");
    return static_cast<int>(std::lround(x));
  };
  vtkNew<vtkIdList> ids;
  vtkNew<vtkGenericCell> generic;
  const vtkIdType nc = g->GetNumberOfCells();
  for (vtkIdType c = 0; c < nc; ++c) {
    const int type = g->GetCellType(c);
    g->GetCellPoints(c, ids);
    auto refs = [&]<std::size_t N>() {
      std::array<std::uint32_t, N> e;
      if (ids->GetNumberOfIds() != static_cast<vtkIdType>(N))
        throw InputError(path + ": cell " + std::to_string(c) + " has " +
                         std::to_string(ids->GetNumberOfIds()) + " points, expected " +
                         std::to_string(N));
      for (std::size_t i = 0; i < N; ++i) {
        const vtkIdType v = ids->GetId(static_cast<vtkIdType>(i));
        if (v < 0 || v >= np)
          throw InputError(path + ": cell " + std::to_string(c) + " refers to point " +
                           std::to_string(v) + ", but there are " + std::to_string(np));
        e[i] = static_cast<std::uint32_t>(v);
      }
      return e;
    };
    const auto key = static_cast<std::uint64_t>(c);
    if (type == VTK_LINE) {
      raw.lines.add(refs.operator()<2>(), tag(marker, region, c), key);
    } else if (type == VTK_TRIANGLE) {
      // A cell of a 2D mesh or a facet of a 3D one: the region when the file has one, else the
      // marker (a boundary file has only markers).
      raw.triangles.add(refs.operator()<3>(), facets_only ? tag(marker, region, c)
                                                          : tag(region, marker, c), key);
    } else if (type == VTK_TETRA && !facets_only) {
      raw.tetrahedra.add(refs.operator()<4>(), tag(region, marker, c), key);
    } else if (type != VTK_VERTEX && type != VTK_POLY_VERTEX && type != VTK_EMPTY_CELL) {
      generic->SetCellType(type);
      raw.add_other(generic->GetCellDimension(),
                    std::string(vtkCellTypes::GetClassNameFromTypeId(type)) + " cells");
    }
  }
  // Tag names: regions name the cells (tetrahedra, else triangles), markers the facets.
  const int cell_dim = raw.tetrahedra.v.empty() ? 2 : 3;
  if (!facets_only) read_tag_names(g, cell_dim, raw.tag_names[cell_dim]);
  read_tag_names(g, cell_dim - 1, raw.tag_names[cell_dim - 1]);
}

}  // namespace

RawMesh read_vtu(const std::string& path) {
  RawMesh raw;
  read_vtu_into(path, raw, false);
  const std::string bpath = boundary_vtu_path_for(path);
  std::error_code ec;
  const bool is_companion = lower_extension(strip_extension(path)) == ".boundary";
  if (!is_companion && fs::exists(bpath, ec)) read_vtu_into(bpath, raw, true);
  return raw;
}

template void write_vtu<2>(const SimplexMesh<2>&, const std::string&, const MeshWriteOptions&);
template void write_vtu<3>(const SimplexMesh<3>&, const std::string&, const MeshWriteOptions&);

}  // namespace treemesh::io::detail
