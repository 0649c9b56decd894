// .vtu meshes (mesh_file.h has the format): raw appended binary written directly (the default;
// the XML header, then each array after its UInt64 byte count, streamed a chunk at a time), or
// zlib-compressed through VTK's XML writer; read through VTK's XML reader, which reads both.
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDataArraySelection.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "treemesh/check/quality.h"
#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/detail/mesh_formats.h"
#include "treemesh/io/detail/text_out.h"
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

/// The cells' min_angle, max_angle and radius ratio: the caller's, or computed here.
template <int Dim>
std::vector<std::array<double, 3>> own_cell_quality(const SimplexMesh<Dim>& m,
                                                    const MeshWriteOptions& opt) {
  std::vector<std::array<double, 3>> q;
  if (opt.cell_quality) return q;
  q.resize(m.cells.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const mesh::CellQuality cq = mesh::cell_quality(m, c);
    q[c] = {cq.min_angle, cq.max_angle, cq.radius_ratio};
  }
  return q;
}

/// VTK through its XML writer, zlib-compressed (MeshWriteOptions::compress).
template <int Dim>
void write_vtu_vtk(const SimplexMesh<Dim>& m, const std::string& path,
                   const MeshWriteOptions& opt) {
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
    const auto own = own_cell_quality(m, opt);
    const auto& q = opt.cell_quality ? *opt.cell_quality : own;
    const char* names[3] = {"min_angle", "max_angle", "quality"};
    for (int k = 0; k < 3; ++k) {
      vtkNew<vtkDoubleArray> a;
      a->SetName(names[k]);
      a->SetNumberOfValues(static_cast<vtkIdType>(m.cells.size()));
      for (std::size_t c = 0; c < m.cells.size(); ++c)
        a->SetValue(static_cast<vtkIdType>(c), q[c][k]);
      grid->GetCellData()->AddArray(a);
    }
  }
  for (const VtuIntArray& extra : opt.vtu_arrays) {
    vtkSmartPointer<vtkDataArray> a;
    if (extra.int32) {
      auto ints = vtkSmartPointer<vtkIntArray>::New();
      ints->SetNumberOfValues(static_cast<vtkIdType>(extra.int32->size()));
      std::copy(extra.int32->begin(), extra.int32->end(), ints->GetPointer(0));
      a = ints;
    } else {
      auto ints = vtkSmartPointer<vtkTypeInt64Array>::New();
      ints->SetNumberOfValues(static_cast<vtkIdType>(extra.int64->size()));
      std::copy(extra.int64->begin(), extra.int64->end(), ints->GetPointer(0));
      a = ints;
    }
    a->SetName(extra.name.c_str());
    if (extra.per_point)
      grid->GetPointData()->AddArray(a);
    else
      grid->GetCellData()->AddArray(a);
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

// ---- raw appended binary, written directly -------------------------------------------------

static_assert(std::endian::native == std::endian::little, "the raw .vtu writer is little-endian");

/// One array of a raw .vtu: where it goes, its XML attributes, its size and how to write it.
struct RawArray {
  const char* section;  // "FieldData", "Points", "Cells", "PointData", "CellData"
  const char* type;     // VTK's type name: Int32, Int64, UInt8, Float64
  std::string name;
  int components;
  std::uint64_t tuples;
  std::size_t value_size;
  std::function<void(TextOut&)> body;
  std::string ascii;  // when not empty: the values inline, format="ascii", not appended
  std::uint64_t bytes() const {
    return tuples * static_cast<std::uint64_t>(components) * value_size;
  }
};

/// Writes a VTK XML UnstructuredGrid of np points and nc cells with `arrays` (in the order
/// FieldData, Points, Cells, PointData, CellData) as raw appended data: header_type UInt64, each
/// array's bytes after their byte count (the small ascii ones inline).
void write_raw_vtu(const std::string& tmp, const std::string& target, std::uint64_t np,
                   std::uint64_t nc, const std::vector<RawArray>& arrays) {
  std::vector<std::uint64_t> offset(arrays.size());
  std::uint64_t at = 0;
  for (std::size_t i = 0; i < arrays.size(); ++i)
    if (arrays[i].ascii.empty()) offset[i] = at, at += 8 + arrays[i].bytes();
  std::string xml =
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
      "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n";
  auto section = [&](const char* name, const std::string& indent) {
    std::string body;
    for (std::size_t i = 0; i < arrays.size(); ++i) {
      const RawArray& a = arrays[i];
      if (std::strcmp(a.section, name) != 0) continue;
      // NumberOfComponents only when above 1, as VTK writes it (meshio then reads 1D arrays).
      body +=
          indent + "  <DataArray type=\"" + a.type + "\" Name=\"" + a.name + "\"" +
          (a.components > 1 ? " NumberOfComponents=\"" + std::to_string(a.components) + "\""
                            : std::string()) +
          (indent.size() == 4 ? " NumberOfTuples=\"" + std::to_string(a.tuples) + "\"" : "") +
          (a.ascii.empty() ? " format=\"appended\" offset=\"" + std::to_string(offset[i]) + "\"/>\n"
                           : " format=\"ascii\">" + a.ascii + "</DataArray>\n");
    }
    if (!body.empty()) xml += indent + "<" + name + ">\n" + body + indent + "</" + name + ">\n";
  };
  section("FieldData", "    ");
  xml += "    <Piece NumberOfPoints=\"" + std::to_string(np) + "\" NumberOfCells=\"" +
         std::to_string(nc) + "\">\n";
  for (const char* name : {"Points", "Cells", "PointData", "CellData"}) section(name, "      ");
  xml += "    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  TextOut out(tmp, target);
  out.put(xml);
  for (const RawArray& a : arrays) {
    if (!a.ascii.empty()) continue;
    const std::uint64_t n = a.bytes();
    out.bytes(&n, sizeof n);
    a.body(out);
  }
  out.put("\n  </AppendedData>\n</VTKFile>\n");
  out.close();
}

/// The named tags as FieldData arrays (add_tag_names' scheme), appended to `arrays`.
void raw_tag_names(std::vector<RawArray>& arrays, std::set<std::string>& used,
                   const std::map<int, std::string>& names, int dim, const char* kind) {
  for (const auto& [tag, name] : names) {
    if (name.empty()) continue;
    std::string key = safe_name(name);
    if (!used.insert(key).second) key += std::string(" (") + kind + ")";
    used.insert(key);
    // Inline: meshio's reader of raw appended data mixes up small arrays' offsets.
    arrays.push_back(
        {"FieldData", "Int32", key, 1, 2, 4, {}, std::to_string(tag) + " " + std::to_string(dim)});
  }
}

/// Points, cells (connectivity, offsets, types) of simplices with N corners of VTK type `vtk`.
template <int Dim, std::size_t N>
void raw_geometry(std::vector<RawArray>& arrays, const SimplexMesh<Dim>& m,
                  const std::vector<std::array<std::uint32_t, N>>& cells, std::uint8_t vtk) {
  const std::size_t np = m.vertices.size(), nc = cells.size();
  arrays.push_back({"Points", "Float64", "Points", 3, np, 8, [&m, np](TextOut& out) {
                      out.values<double>(3 * np, [&](std::size_t i) {
                        return i % 3 < Dim ? m.vertices[i / 3][i % 3] : 0.0;
                      });
                    }});
  const bool wide = np > INT32_MAX || N * nc > INT32_MAX;
  auto ints = [&](std::string name, std::uint64_t count, auto value) {
    if (wide)
      arrays.push_back({"Cells", "Int64", std::move(name), 1, count, 8,
                        [=](TextOut& out) { out.values<std::int64_t>(count, value); }});
    else
      arrays.push_back({"Cells", "Int32", std::move(name), 1, count, 4,
                        [=](TextOut& out) { out.values<std::int32_t>(count, value); }});
  };
  const auto* c = cells.data();
  ints("connectivity", N * nc, [c](std::size_t i) { return c[i / N][i % N]; });
  ints("offsets", nc, [](std::size_t i) { return N * (i + 1); });
  arrays.push_back({"Cells", "UInt8", "types", 1, nc, 1, [nc, vtk](TextOut& out) {
                      out.values<std::uint8_t>(nc, [vtk](std::size_t) { return vtk; });
                    }});
}

RawArray raw_ints(const char* name, const std::vector<int>& v) {
  return {"CellData", "Int32", name, 1, v.size(), 4, [&v](TextOut& out) {
            out.bytes(v.data(), v.size() * sizeof(int));
          }};
}

template <int Dim>
void write_vtu_raw(const SimplexMesh<Dim>& m, const std::string& path,
                   const MeshWriteOptions& opt) {
  OutputTransaction tx;
  const std::string tmp = tx.add(path);
  const std::string bpath = boundary_vtu_path_for(path);
  const std::string btmp = opt.boundary_file ? tx.add(bpath) : std::string();
  {
    std::vector<RawArray> arrays;
    std::set<std::string> used;
    raw_tag_names(arrays, used, m.region_names, Dim, "region");
    raw_tag_names(arrays, used, m.marker_names, Dim - 1, "marker");
    raw_geometry(arrays, m, m.cells, Dim == 2 ? VTK_TRIANGLE : VTK_TETRA);
    arrays.push_back(raw_ints("region", m.cell_region));
    const auto own =
        opt.quality_data ? own_cell_quality(m, opt) : std::vector<std::array<double, 3>>();
    const auto& q = opt.cell_quality ? *opt.cell_quality : own;
    const char* names[3] = {"min_angle", "max_angle", "quality"};
    if (opt.quality_data)
      for (int k = 0; k < 3; ++k)
        arrays.push_back(
            {"CellData", "Float64", names[k], 1, m.cells.size(), 8, [&q, k](TextOut& out) {
               out.values<double>(q.size(), [&](std::size_t c) { return q[c][k]; });
             }});
    for (const VtuIntArray& extra : opt.vtu_arrays) {
      const char* where = extra.per_point ? "PointData" : "CellData";
      if (extra.int32)
        arrays.push_back({where, "Int32", extra.name, 1, extra.int32->size(), 4,
                          [v = extra.int32](TextOut& out) {
                            out.bytes(v->data(), v->size() * sizeof(std::int32_t));
                          }});
      else
        arrays.push_back({where, "Int64", extra.name, 1, extra.int64->size(), 8,
                          [v = extra.int64](TextOut& out) {
                            out.bytes(v->data(), v->size() * sizeof(std::int64_t));
                          }});
    }
    write_raw_vtu(tmp, path, m.vertices.size(), m.cells.size(), arrays);
  }
  if (opt.boundary_file) {
    std::vector<RawArray> arrays;
    std::set<std::string> used;
    raw_tag_names(arrays, used, m.marker_names, Dim - 1, "marker");
    raw_geometry(arrays, m, m.boundary, Dim == 2 ? VTK_LINE : VTK_TRIANGLE);
    arrays.push_back(raw_ints("marker", m.boundary_marker));
    write_raw_vtu(btmp, bpath, m.vertices.size(), m.boundary.size(), arrays);
  }
  tx.commit();
}

}  // namespace

template <int Dim>
void write_vtu(const SimplexMesh<Dim>& m, const std::string& path, const MeshWriteOptions& opt) {
  if (opt.compress)
    write_vtu_vtk(m, path, opt);
  else
    write_vtu_raw(m, path, opt);
}

// ---- .vtu --------------------------------------------------------------------------------------

namespace {

/// VTK's XML reader guarded against the files that crash VTK 9.1's vtkXMLDataReader::
/// ReadPieceData (found by tests/fuzz/fuzz_mesh_vtu): its message for a CellData array too short
/// for NumberOfCells names the piece's PointData element, a null pointer when the piece has none;
/// two CellData arrays of one name leave it reading into a missing array; a short String array of
/// PointData crashes it too. So each piece without PointData gets an empty one (named CellData,
/// which the message then names rightly), only the cell arrays read_vtu_into uses (region,
/// marker) and no point arrays are read, and a piece is refused (`defect` says why) when its
/// CellData repeats a name, when an array has a type VTK does not know (VTK would print) or a
/// NumberOfComponents that is not 3 for the points and in [1, 1024] for the others (VTK would
/// loop over a huge one).
class GuardedVtuReader : public vtkXMLUnstructuredGridReader {
 public:
  static GuardedVtuReader* New();
  vtkTypeMacro(GuardedVtuReader, vtkXMLUnstructuredGridReader) std::string defect;
  unsigned long long max_count = 0;  // the largest NumberOfPoints / NumberOfCells accepted
  unsigned long long counted[2] = {0, 0};  // the points and cells of the pieces read so far

 protected:
  GuardedVtuReader() { no_point_data->SetName("CellData"); }
  static bool used_cell_array(const char* name) {
    return name && (std::strcmp(name, "region") == 0 || std::strcmp(name, "marker") == 0);
  }
  /// False, with `defect`, when an array of `section` has an unknown type.
  bool known_types(vtkXMLDataElement* section) {
    // vtkXMLDataElement::GetWordTypeAttribute's.
    static const std::set<std::string> types = {"Int8",    "Int16",   "Int32",  "Int64",
                                                "UInt8",   "UInt16",  "UInt32", "UInt64",
                                                "Float32", "Float64", "String", "Bit"};
    for (int i = 0; section && i < section->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement* a = section->GetNestedElement(i);
      // VTK reads NumberOfComponents into an int (an overflow gives INT_MAX) and then looks up
      // a ComponentName attribute per component: 1e90 components ran for minutes (fuzz_mesh_vtu,
      // stop 27). A point has 3 components; any other array here at most 1024.
      if (const char* nc = a->GetAttribute("NumberOfComponents")) {
        char* end = nullptr;
        errno = 0;
        const long long n = std::strtoll(nc, &end, 10);
        const bool points = std::strcmp(section->GetName(), "Points") == 0;
        if (end == nc || *end != '\0' || errno == ERANGE || n < 1 || n > 1024 ||
            (points && n != 3)) {
          defect = std::string(section->GetName()) + " array " +
                   (a->GetAttribute("Name") ? std::string("\"") + a->GetAttribute("Name") + "\" "
                                            : std::string()) +
                   "has NumberOfComponents=\"" + nc + "\"" +
                   (points ? ": a point has 3" : ": not a count in [1, 1024]");
          return false;
        }
      }
      const char* type = a->GetAttribute("type");
      if (type && !types.count(type)) {
        defect = std::string(section->GetName()) + " array " +
                 (a->GetAttribute("Name") ? std::string("\"") + a->GetAttribute("Name") + "\" "
                                          : std::string()) +
                 "has unknown type \"" + type + "\"";
        return false;
      }
    }
    return true;
  }
  using Superclass::ReadPiece;
  int ReadPiece(vtkXMLDataElement* piece) override {
    // VTK trusts the counts: a negative NumberOfCells crashes it, a huge one makes it allocate
    // (fuzz_mesh_vtu). A count is at most what the file's bytes can encode: a cell takes a type
    // byte and its connectivity in ASCII or raw binary, and zlib packs at most 1032 to 1 (LZMA
    // packs a constant types array tighter, but not a mesh's connectivity or coordinates).
    // The pieces' counts add up: their sum is bounded, not each.
    for (int k = 0; k < 2; ++k) {
      const char* count = k == 0 ? "NumberOfPoints" : "NumberOfCells";
      const char* text = piece->GetAttribute(count);
      if (!text) continue;
      char* end = nullptr;
      errno = 0;
      const long long n = std::strtoll(text, &end, 10);
      const bool number = end != text && *end == '\0' && errno != ERANGE;
      if (!number || n < 0 || static_cast<unsigned long long>(n) > max_count - counted[k]) {
        defect = "piece " + std::to_string(Piece) + " has " + count + "=\"" + text + "\"" +
                 (number && n >= 0 ? ", more than this file can hold (" +
                                         std::to_string(max_count) + " in all pieces)"
                                   : ", which is not a count");
        return 0;
      }
      counted[k] += static_cast<unsigned long long>(n);
    }
    if (!Superclass::ReadPiece(piece)) return 0;
    if (!PointDataElements[Piece]) PointDataElements[Piece] = no_point_data;
    if (vtkXMLDataElement* cd = CellDataElements[Piece]) {
      std::set<std::string> names;
      for (int i = 0; i < cd->GetNumberOfNestedElements(); ++i) {
        const char* name = cd->GetNestedElement(i)->GetAttribute("Name");
        if (name && !names.insert(name).second) {
          defect =
              "piece " + std::to_string(Piece) + " has two CellData arrays named \"" + name + "\"";
          return 0;
        }
      }
    }
    for (int i = 0; i < piece->GetNumberOfNestedElements(); ++i) {
      vtkXMLDataElement* e = piece->GetNestedElement(i);
      for (const char* section : {"Points", "Cells", "PointData", "CellData"})
        if (std::strcmp(e->GetName(), section) == 0 && !known_types(e)) return 0;
    }
    return 1;
  }
  // After the superclass has enabled every array it found.
  void SetupOutputInformation(vtkInformation* info) override {
    Superclass::SetupOutputInformation(info);
    GetPointDataArraySelection()->DisableAllArrays();
    vtkDataArraySelection* cells = GetCellDataArraySelection();
    for (int i = 0; i < cells->GetNumberOfArrays(); ++i)
      if (!used_cell_array(cells->GetArrayName(i))) cells->DisableArray(cells->GetArrayName(i));
  }

 private:
  vtkNew<vtkXMLDataElement> no_point_data;
};
vtkStandardNewMacro(GuardedVtuReader);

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
  const QuietVtkOutput quiet;
  vtkNew<GuardedVtuReader> r;
  r->max_count = 1032ull * static_cast<unsigned long long>(fs::file_size(path, ec)) + 1032;
  vtkNew<VtkErrors> errors;
  errors->watch(r);
  r->SetReaderErrorObserver(errors);
  r->SetParserErrorObserver(errors);
  r->SetFileName(path.c_str());
  r->Update();
  if (!r->defect.empty()) throw InputError(path + ": " + r->defect);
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
      raw.triangles.add(refs.operator()<3>(),
                        facets_only ? tag(marker, region, c) : tag(region, marker, c), key);
    } else if (type == VTK_TETRA && !facets_only) {
      raw.tetrahedra.add(refs.operator()<4>(), tag(region, marker, c), key);
    } else if (type != VTK_VERTEX && type != VTK_POLY_VERTEX && type != VTK_EMPTY_CELL) {
      generic->SetCellType(type);
      if (generic->GetCellType() != type)  // VTK fell back to an empty cell
        throw InputError(path + ": cell " + std::to_string(c) + " has cell type " +
                         std::to_string(type) + ", which is no VTK cell type");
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
