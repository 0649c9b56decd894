// Simplex mesh writers and readers (see mesh_writer.h): .vtu through VTK's XML writer and reader
// (as vtu_tree_writer.cpp, with error observers so that VTK's complaints become exceptions rather
// than console output), and hand-written ASCII Gmsh MSH 4.1 (reading also 2.2), Triangle /
// TetGen .node/.ele/.edge/.face and Medit .mesh. Every writer goes through one OutputTransaction,
// so a format's files appear together or not at all. Every reader fills one format-neutral
// `RawMesh` (points in 3D, lines, triangles and tetrahedra with one tag each), from which
// read_mesh<Dim> picks the cells and facets of its dimension and mesh_file_dimension decides the
// dimension, so the two always agree.
#include "treemesh/io/mesh_writer.h"

#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkGenericCell.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/text_tokens.h"
#include "treemesh/mesh/quality.h"

namespace treemesh::io {

namespace fs = std::filesystem;
using mesh::SimplexMesh;

namespace {

// ---------------------------------------------------------------------------------------------
// Paths and formats

enum class Format { kVtu, kMsh, kNode, kMedit };

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

Format format_of(const std::string& path, const char* action) {
  const std::string e = lower_extension(path);
  if (e == ".vtu") return Format::kVtu;
  if (e == ".msh") return Format::kMsh;
  if (e == ".node" || e == ".ele") return Format::kNode;
  if (e == ".mesh") return Format::kMedit;
  throw ParameterError(std::string("cannot ") + action + " " + path + ": unknown mesh extension '" +
                       e + "' (known: .vtu, .msh, .node, .ele, .mesh)");
}

/// "DIR/BASE.node" or "DIR/BASE.ele" -> "DIR/BASE".
std::string strip_extension(const std::string& path) {
  const std::string e = fs::path(path).extension().string();
  return path.substr(0, path.size() - e.size());
}

// ---------------------------------------------------------------------------------------------
// Text output

/// A buffered text file written to `tmp` and named `target` in messages.
class TextOut {
 public:
  TextOut(const std::string& tmp, std::string target) : target_(std::move(target)) {
    f_ = std::fopen(tmp.c_str(), "wb");
    if (!f_) throw IoError("cannot write " + target_ + ": " + std::strerror(errno));
    buf_.reserve(kFlush + 256);
  }
  TextOut(const TextOut&) = delete;
  TextOut& operator=(const TextOut&) = delete;
  ~TextOut() {
    if (f_) std::fclose(f_);
  }

  TextOut& put(std::string_view s) {
    buf_.append(s);
    if (buf_.size() >= kFlush) flush();
    return *this;
  }
  TextOut& put(char c) {
    buf_.push_back(c);
    return *this;
  }
  /// Shortest decimal that reads back to the same double.
  TextOut& num(double x) {
    char s[32];
    auto r = std::to_chars(s, s + sizeof s, x);
    return put(std::string_view(s, static_cast<std::size_t>(r.ptr - s)));
  }
  TextOut& num(std::int64_t x) {
    char s[24];
    auto r = std::to_chars(s, s + sizeof s, x);
    return put(std::string_view(s, static_cast<std::size_t>(r.ptr - s)));
  }
  TextOut& num(std::uint64_t x) { return num(static_cast<std::int64_t>(x)); }
  TextOut& num(int x) { return num(static_cast<std::int64_t>(x)); }
  TextOut& num(std::uint32_t x) { return num(static_cast<std::int64_t>(x)); }

  /// Writes what is buffered and closes the file. @throws IoError.
  void close() {
    flush();
    const bool bad = std::fflush(f_) != 0 || std::ferror(f_);
    const int err = errno;
    const bool closed = std::fclose(f_) == 0;
    f_ = nullptr;
    if (bad || !closed)
      throw IoError("cannot write " + target_ + ": " + std::strerror(err ? err : EIO));
  }

 private:
  static constexpr std::size_t kFlush = 1 << 20;
  void flush() {
    if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
      throw IoError("cannot write " + target_ + ": " + std::strerror(errno));
    buf_.clear();
  }
  std::FILE* f_ = nullptr;
  std::string target_;
  std::string buf_;
};

// ---------------------------------------------------------------------------------------------
// Checks before writing

template <int Dim>
void check_writable(const SimplexMesh<Dim>& m, const std::string& path) {
  const std::string pre = "cannot write " + path + ": ";
  const std::size_t nv = m.vertices.size();
  if (m.cell_region.size() != m.cells.size())
    throw InputError(pre + "cell_region has " + std::to_string(m.cell_region.size()) +
                     " entries for " + std::to_string(m.cells.size()) + " cells");
  if (m.boundary_marker.size() != m.boundary.size())
    throw InputError(pre + "boundary_marker has " + std::to_string(m.boundary_marker.size()) +
                     " entries for " + std::to_string(m.boundary.size()) + " boundary facets");
  for (std::size_t v = 0; v < nv; ++v)
    if (!is_finite<Dim>(m.vertices[v]))
      throw InputError(pre + "vertex " + std::to_string(v) + " " + to_string<Dim>(m.vertices[v]) +
                       " is not finite");
  // Every vertex that the simplices (cells or boundary facets, called `what`) refer to exists.
  const auto check_refs = [&](const auto& simplices, const char* what) {
    for (std::size_t i = 0; i < simplices.size(); ++i)
      for (auto v : simplices[i])
        if (v >= nv)
          throw InputError(pre + what + " " + std::to_string(i) + " refers to vertex " +
                           std::to_string(v) + ", but the mesh has " + std::to_string(nv) +
                           " vertices");
  };
  check_refs(m.cells, "cell");
  check_refs(m.boundary, "boundary facet");
}

// ---------------------------------------------------------------------------------------------
// VTK

/// Collects the first error (and warning) VTK reports instead of letting it print.
class VtkErrors : public vtkCommand {
 public:
  static VtkErrors* New() { return new VtkErrors; }
  void Execute(vtkObject*, unsigned long event, void* data) override {
    const char* text = static_cast<const char*>(data);
    std::string msg = text ? text : "unknown VTK error";
    while (!msg.empty() && (msg.back() == '\n' || msg.back() == ' ')) msg.pop_back();
    // VTK's texts start with "ERROR: In FILE, line N\nvtkClass (0x...): what"; keep the what.
    if (auto p = msg.rfind("): "); p != std::string::npos) msg = msg.substr(p + 3);
    if (event == vtkCommand::ErrorEvent && error.empty()) error = msg;
    if (event == vtkCommand::WarningEvent && warning.empty()) warning = msg;
  }
  /// Collects the errors and warnings of `a` and of its executive.
  void watch(vtkAlgorithm* a) {
    for (vtkObject* o : {static_cast<vtkObject*>(a), static_cast<vtkObject*>(a->GetExecutive())}) {
      o->AddObserver(vtkCommand::ErrorEvent, this);
      o->AddObserver(vtkCommand::WarningEvent, this);
    }
  }
  std::string error, warning;
};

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

vtkNew<vtkIntArray> vtk_ints(const char* name, const std::vector<int>& values) {
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(values.size()));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  return a;
}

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
    write_grid(bgrid, btmp, bpath);
  }
  tx.commit();
}

// ---------------------------------------------------------------------------------------------
// Gmsh MSH 4.1

template <int Dim>
void write_msh(const SimplexMesh<Dim>& m, const std::string& path) {
  const std::string pre = "cannot write " + path + ": ";
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    if (m.cell_region[c] < 0 || m.cell_region[c] == std::numeric_limits<int>::max())
      throw InputError(pre + "cell " + std::to_string(c) + " has region " +
                       std::to_string(m.cell_region[c]) +
                       ", but .msh tags (region + 1) must be positive ints");
  for (std::size_t b = 0; b < m.boundary.size(); ++b)
    if (m.boundary_marker[b] < 0 || m.boundary_marker[b] == std::numeric_limits<int>::max())
      throw InputError(pre + "boundary facet " + std::to_string(b) + " has marker " +
                       std::to_string(m.boundary_marker[b]) +
                       ", but .msh tags (marker + 1) must be positive ints");
  // Cells and facets by tag, in mesh order within a tag.
  std::map<int, std::vector<std::size_t>> regions, markers;
  for (std::size_t c = 0; c < m.cells.size(); ++c) regions[m.cell_region[c]].push_back(c);
  for (std::size_t b = 0; b < m.boundary.size(); ++b) markers[m.boundary_marker[b]].push_back(b);
  if (regions.empty()) regions[0];  // the nodes need an entity to live on

  OutputTransaction tx;
  TextOut out(tx.add(path), path);
  out.put("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  out.put("$PhysicalNames\n").num(regions.size() + markers.size()).put('\n');
  for (const auto& [r, cells] : regions)
    out.num(Dim).put(' ').num(r + 1).put(" \"region_").num(r).put("\"\n");
  for (const auto& [k, facets] : markers)
    out.num(Dim - 1).put(' ').num(k + 1).put(" \"marker_").num(k).put("\"\n");
  out.put("$EndPhysicalNames\n");

  // $Entities: numPoints numCurves numSurfaces numVolumes, then each entity by dimension:
  // tag minX minY minZ maxX maxY maxZ numPhysicalTags physicalTag numBounding(0).
  auto entity = [&](int tag, const auto& simplices, const std::vector<std::size_t>& ids) {
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    bool first = true;
    for (std::size_t i : ids)
      for (auto v : simplices[i]) {
        for (int a = 0; a < Dim; ++a) {
          const double x = m.vertices[v][a];
          lo[a] = first ? x : std::min(lo[a], x);
          hi[a] = first ? x : std::max(hi[a], x);
        }
        first = false;
      }
    out.num(tag);
    for (double x : lo) out.put(' ').num(x);
    for (double x : hi) out.put(' ').num(x);
    out.put(" 1 ").num(tag).put(" 0\n");
  };
  out.put("$Entities\n");
  std::array<std::size_t, 4> counts{0, 0, 0, 0};
  counts[Dim] = regions.size();
  counts[Dim - 1] = markers.size();
  for (int d = 0; d < 4; ++d) out.num(counts[d]).put(d < 3 ? ' ' : '\n');
  for (const auto& [k, facets] : markers) entity(k + 1, m.boundary, facets);
  for (const auto& [r, cells] : regions) entity(r + 1, m.cells, cells);
  out.put("$EndEntities\n");

  const std::size_t nv = m.vertices.size();
  out.put("$Nodes\n");
  if (nv == 0) {
    out.put("0 0 0 0\n");
  } else {
    out.put("1 ").num(nv).put(" 1 ").num(nv).put('\n');
    out.num(Dim).put(' ').num(regions.begin()->first + 1).put(" 0 ").num(nv).put('\n');
    for (std::size_t v = 0; v < nv; ++v) out.num(v + 1).put('\n');
    for (const auto& p : m.vertices) {
      for (int a = 0; a < 3; ++a) out.num(a < Dim ? p[a] : 0.0).put(a < 2 ? ' ' : '\n');
    }
  }
  out.put("$EndNodes\n");

  const std::size_t nc = m.cells.size(), ne = nc + m.boundary.size();
  std::size_t blocks = markers.size();
  for (const auto& [r, cells] : regions) blocks += !cells.empty();
  out.put("$Elements\n").num(blocks).put(' ').num(ne).put(' ');
  if (ne == 0)
    out.put("0 0\n");
  else
    out.put("1 ").num(ne).put('\n');
  for (const auto& [r, cells] : regions) {
    if (cells.empty()) continue;
    out.num(Dim).put(' ').num(r + 1).put(' ').num(Dim == 2 ? 2 : 4).put(' ').num(cells.size());
    out.put('\n');
    for (std::size_t c : cells) {
      out.num(c + 1);
      for (auto v : m.cells[c]) out.put(' ').num(v + 1);
      out.put('\n');
    }
  }
  for (const auto& [k, facets] : markers) {
    out.num(Dim - 1).put(' ').num(k + 1).put(' ').num(Dim == 2 ? 1 : 2).put(' ');
    out.num(facets.size()).put('\n');
    for (std::size_t b : facets) {
      out.num(nc + b + 1);
      for (auto v : m.boundary[b]) out.put(' ').num(v + 1);
      out.put('\n');
    }
  }
  out.put("$EndElements\n");
  out.close();
  tx.commit();
}

// ---------------------------------------------------------------------------------------------
// Triangle / TetGen

template <int Dim>
void write_node(const SimplexMesh<Dim>& m, const std::string& path, const MeshWriteOptions& opt) {
  const std::string base = strip_extension(path);
  const std::string node = base + ".node", ele = base + ".ele";
  const std::string facet = base + (Dim == 2 ? ".edge" : ".face");
  OutputTransaction tx;
  const std::string node_tmp = tx.add(node), ele_tmp = tx.add(ele);
  const std::string facet_tmp = opt.boundary_file ? tx.add(facet) : std::string();
  {
    TextOut out(node_tmp, node);
    out.put("# treemesh mesh vertices: <#vertices> <dim> <#attributes> <#markers>, then "
            "<vertex> <x> <y>");
    out.put(Dim == 3 ? " <z>\n" : "\n");
    out.num(m.vertices.size()).put(' ').num(Dim).put(" 0 0\n");
    for (std::size_t v = 0; v < m.vertices.size(); ++v) {
      out.num(v + 1);
      for (int a = 0; a < Dim; ++a) out.put(' ').num(m.vertices[v][a]);
      out.put('\n');
    }
    out.close();
  }
  {
    TextOut out(ele_tmp, ele);
    out.put(Dim == 2 ? "# treemesh triangles" : "# treemesh tetrahedra");
    out.put(", numbered from 1; the attribute is the region\n");
    out.num(m.cells.size()).put(' ').num(Dim + 1).put(" 1\n");
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      out.num(c + 1);
      for (auto v : m.cells[c]) out.put(' ').num(v + 1);
      out.put(' ').num(m.cell_region[c]).put('\n');
    }
    out.close();
  }
  if (opt.boundary_file) {
    TextOut out(facet_tmp, facet);
    out.put(Dim == 2 ? "# treemesh boundary edges" : "# treemesh boundary faces");
    out.put(", numbered from 1, with their markers\n");
    out.num(m.boundary.size()).put(" 1\n");
    for (std::size_t b = 0; b < m.boundary.size(); ++b) {
      out.num(b + 1);
      for (auto v : m.boundary[b]) out.put(' ').num(v + 1);
      out.put(' ').num(m.boundary_marker[b]).put('\n');
    }
    out.close();
  }
  tx.commit();
}

// ---------------------------------------------------------------------------------------------
// Medit

template <int Dim>
void write_medit(const SimplexMesh<Dim>& m, const std::string& path) {
  OutputTransaction tx;
  TextOut out(tx.add(path), path);
  out.put("MeshVersionFormatted 2\n\nDimension ").num(Dim).put("\n\nVertices\n");
  out.num(m.vertices.size()).put('\n');
  for (const auto& p : m.vertices) {
    for (int a = 0; a < Dim; ++a) out.num(p[a]).put(' ');
    out.put("0\n");
  }
  auto section = [&](const char* name, const auto& simplices, const std::vector<int>& refs) {
    if (simplices.empty()) return;
    out.put('\n').put(name).put('\n').num(simplices.size()).put('\n');
    for (std::size_t i = 0; i < simplices.size(); ++i) {
      for (auto v : simplices[i]) out.num(v + 1).put(' ');
      out.num(refs[i]).put('\n');
    }
  };
  section(Dim == 2 ? "Triangles" : "Tetrahedra", m.cells, m.cell_region);
  section(Dim == 2 ? "Edges" : "Triangles", m.boundary, m.boundary_marker);
  out.put("\nEnd\n");
  out.close();
  tx.commit();
}

// ---------------------------------------------------------------------------------------------
// Reading: the format-neutral raw mesh

template <std::size_t N>
struct Elements {
  std::vector<std::array<std::uint32_t, N>> v;
  std::vector<int> tag;
  std::vector<std::uint64_t> order;  // sort key (element tag for .msh), else position
  void add(const std::array<std::uint32_t, N>& e, int t, std::uint64_t key) {
    v.push_back(e);
    tag.push_back(t);
    order.push_back(key);
  }
  /// Stable sort by `order`.
  void sort() {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return order[a] < order[b]; });
    Elements s;
    for (std::size_t i : idx) s.add(v[i], tag[i], order[i]);
    *this = std::move(s);
  }
};

struct RawMesh {
  std::vector<Vec<3>> points;
  int declared_dim = 0;  // 0 = the format does not say
  Elements<2> lines;
  Elements<3> triangles;
  Elements<4> tetrahedra;
  std::array<std::size_t, 4> other{0, 0, 0, 0};  // non-simplex elements by dimension
  std::array<std::string, 4> other_kind;         // the first such kind per dimension
  void add_other(int dim, std::string kind) {
    if (dim < 0 || dim > 3) return;
    if (other[dim]++ == 0) other_kind[dim] = std::move(kind);
  }
};

/// Whitespace-separated tokens of a text file, `comment` to end of line ignored ('\0' = none),
/// with line numbers for ParseError.
class TokenReader {
 public:
  TokenReader(std::string path, char comment)
      : path_(std::move(path)), comment_(comment), data_(detail::read_text_file(path_)) {}

  const std::string& path() const { return path_; }
  std::size_t line() const { return tok_line_; }
  [[noreturn]] void fail(const std::string& what) const { throw ParseError(path_, tok_line_, what); }

  /// True when only whitespace and comments remain.
  bool at_end() {
    skip_space();
    return pos_ >= data_.size();
  }
  /// The next token; `what` names it in the end-of-file message.
  std::string_view token(const char* what) {
    skip_space();
    // At the end, the message names the line of the last token.
    if (pos_ >= data_.size()) fail(std::string("unexpected end of file, expected ") + what);
    tok_line_ = line_;
    const std::size_t b = pos_;
    while (pos_ < data_.size() && !is_space(data_[pos_]) && data_[pos_] != comment_) ++pos_;
    return std::string_view(data_).substr(b, pos_ - b);
  }
  std::int64_t integer(const char* what) {
    const auto t = token(what);
    const auto x = detail::parse_int(t, detail::PlusSign::Rejected);
    if (!x) fail(std::string("expected ") + what + " (an integer), got " + detail::in_quotes(t));
    return *x;
  }
  /// A non-negative integer no larger than `max`.
  std::uint64_t count(const char* what, std::uint64_t max = std::uint64_t(1) << 32) {
    const std::int64_t x = integer(what);
    if (x < 0 || static_cast<std::uint64_t>(x) > max)
      fail(std::string(what) + " " + std::to_string(x) + " is out of range");
    return static_cast<std::uint64_t>(x);
  }
  int int_value(const char* what) {
    const std::int64_t x = integer(what);
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      fail(std::string(what) + " " + std::to_string(x) + " does not fit an int");
    return static_cast<int>(x);
  }
  double real(const char* what) {
    const auto t = token(what);
    const auto x = detail::parse_double(t, detail::OutOfRange::Reject);
    if (!x) fail(std::string("expected ") + what + " (a number), got " + detail::in_quotes(t));
    if (!std::isfinite(*x)) fail(std::string(what) + " is not finite: " + detail::in_quotes(t));
    return *x;
  }
  /// Skips the rest of the current line (the line of the last token).
  void skip_line() {
    if (line_ > tok_line_) return;  // already past it
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }
  /// Skips tokens up to and including `end`. @throws ParseError at end of file.
  void skip_to(std::string_view end) {
    while (token(std::string(end).c_str()) != end) {
    }
  }
  /// True when the next token starts with a letter (a keyword), without consuming it.
  bool next_is_word() {
    skip_space();
    return pos_ < data_.size() && std::isalpha(static_cast<unsigned char>(data_[pos_]));
  }

 private:
  static bool is_space(char c) { return c == '\n' || detail::is_blank(c); }
  void skip_space() {
    while (pos_ < data_.size()) {
      const char c = data_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else if (comment_ && c == comment_) {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string path_;
  char comment_;
  std::string data_;
  std::size_t pos_ = 0, line_ = 1, tok_line_ = 1;
};

/// Reads `n` vertex references numbered from `base` into e; `what` names the element.
template <std::size_t N>
std::array<std::uint32_t, N> read_refs(TokenReader& in, std::size_t n_points, std::int64_t base,
                                       const char* what) {
  std::array<std::uint32_t, N> e;
  for (std::size_t i = 0; i < N; ++i) {
    const std::int64_t x = in.integer("a vertex number");
    if (x < base || x - base >= static_cast<std::int64_t>(n_points))
      in.fail(std::string(what) + " refers to vertex " + std::to_string(x) + ", but the vertices " +
              "are numbered " + std::to_string(base) + " to " +
              std::to_string(base + static_cast<std::int64_t>(n_points) - 1));
    e[i] = static_cast<std::uint32_t>(x - base);
  }
  return e;
}

// ---- .msh --------------------------------------------------------------------------------------

/// Gmsh element type -> (dimension, number of nodes); {-1, 0} when unknown.
std::pair<int, int> gmsh_type(int type) {
  switch (type) {
    case 1: return {1, 2};    // line
    case 2: return {2, 3};    // triangle
    case 3: return {2, 4};    // quadrangle
    case 4: return {3, 4};    // tetrahedron
    case 5: return {3, 8};    // hexahedron
    case 6: return {3, 6};    // prism
    case 7: return {3, 5};    // pyramid
    case 8: return {1, 3};    // 3-node line
    case 9: return {2, 6};    // 6-node triangle
    case 10: return {2, 9};   // 9-node quadrangle
    case 11: return {3, 10};  // 10-node tetrahedron
    case 12: return {3, 27};  // 27-node hexahedron
    case 13: return {3, 18};  // 18-node prism
    case 14: return {3, 14};  // 14-node pyramid
    case 15: return {0, 1};   // point
    case 16: return {2, 8};   // 8-node quadrangle
    case 17: return {3, 20};  // 20-node hexahedron
    case 18: return {3, 15};  // 15-node prism
    case 19: return {3, 13};  // 13-node pyramid
    default: return {-1, 0};
  }
}

/// One element with `tag` (region / marker) and element tag `etag`; `node_index` maps node
/// tags to point indices. `dim` is the element's dimension when the type is unknown.
void add_msh_element(TokenReader& in, RawMesh& raw,
                     const std::unordered_map<std::uint64_t, std::uint32_t>& node_index,
                     int type, int dim, int tag, std::uint64_t etag) {
  const auto [tdim, nodes] = gmsh_type(type);
  auto refs = [&]<std::size_t N>() {
    std::array<std::uint32_t, N> e;
    for (std::size_t i = 0; i < N; ++i) {
      const std::uint64_t t = in.count("a node tag", std::numeric_limits<std::int64_t>::max());
      auto it = node_index.find(t);
      if (it == node_index.end())
        in.fail("element " + std::to_string(etag) + " refers to node " + std::to_string(t) +
                ", which is not in $Nodes");
      e[i] = it->second;
    }
    return e;
  };
  switch (type) {
    case 1: raw.lines.add(refs.operator()<2>(), tag, etag); break;
    case 2: raw.triangles.add(refs.operator()<3>(), tag, etag); break;
    case 4: raw.tetrahedra.add(refs.operator()<4>(), tag, etag); break;
    default:
      if (tdim != 0) raw.add_other(tdim >= 0 ? tdim : dim, "Gmsh elements of type " + std::to_string(type));
      if (nodes > 0)
        for (int i = 0; i < nodes; ++i) in.token("a node tag");
      else
        in.skip_line();
  }
}

void read_msh41(TokenReader& in, RawMesh& raw) {
  // (dim, entity tag) -> first physical tag (0: none).
  std::array<std::unordered_map<int, int>, 4> physical;
  std::unordered_map<std::uint64_t, std::uint32_t> node_index;
  bool have_nodes = false;
  while (!in.at_end()) {
    const std::string section(in.token("a section"));
    if (section.empty() || section[0] != '$') in.fail("expected a $Section, got '" + section + "'");
    if (section == "$Entities") {
      std::array<std::uint64_t, 4> n;
      for (auto& x : n) x = in.count("an entity count");
      for (int d = 0; d < 4; ++d)
        for (std::uint64_t i = 0; i < n[d]; ++i) {
          const int tag = in.int_value("an entity tag");
          for (int k = 0; k < (d == 0 ? 3 : 6); ++k) in.real("an entity bounding box");
          const std::uint64_t np = in.count("a number of physical tags");
          int first = 0;
          for (std::uint64_t k = 0; k < np; ++k) {
            const int p = in.int_value("a physical tag");
            if (k == 0) first = std::abs(p);
          }
          physical[d][tag] = first;
          if (d > 0) {
            const std::uint64_t nb = in.count("a number of bounding entities");
            for (std::uint64_t k = 0; k < nb; ++k) in.int_value("a bounding entity tag");
          }
        }
      in.skip_to("$EndEntities");
    } else if (section == "$Nodes") {
      const std::uint64_t blocks = in.count("a number of node blocks");
      const std::uint64_t total = in.count("a number of nodes");
      in.count("the minimum node tag", std::numeric_limits<std::int64_t>::max());
      in.count("the maximum node tag", std::numeric_limits<std::int64_t>::max());
      raw.points.reserve(total);
      for (std::uint64_t b = 0; b < blocks; ++b) {
        const int dim = in.int_value("an entity dimension");
        in.int_value("an entity tag");
        const int parametric = in.int_value("the parametric flag");
        const std::uint64_t n = in.count("a number of nodes in the block");
        std::vector<std::uint64_t> tags(n);
        for (auto& t : tags) t = in.count("a node tag", std::numeric_limits<std::int64_t>::max());
        for (std::uint64_t i = 0; i < n; ++i) {
          Vec<3> p;
          for (auto& x : p) x = in.real("a node coordinate");
          if (parametric) for (int k = 0; k < dim; ++k) in.real("a parametric coordinate");
          if (!node_index.try_emplace(tags[i], static_cast<std::uint32_t>(raw.points.size())).second)
            in.fail("node tag " + std::to_string(tags[i]) + " appears twice");
          raw.points.push_back(p);
        }
      }
      if (raw.points.size() != total)
        in.fail("$Nodes announced " + std::to_string(total) + " nodes but has " +
                std::to_string(raw.points.size()));
      have_nodes = true;
      in.skip_to("$EndNodes");
    } else if (section == "$Elements") {
      if (!have_nodes) in.fail("$Elements before $Nodes");
      const std::uint64_t blocks = in.count("a number of element blocks");
      in.count("a number of elements", std::numeric_limits<std::int64_t>::max());
      in.count("the minimum element tag", std::numeric_limits<std::int64_t>::max());
      in.count("the maximum element tag", std::numeric_limits<std::int64_t>::max());
      for (std::uint64_t b = 0; b < blocks; ++b) {
        const int dim = in.int_value("an entity dimension");
        const int entity = in.int_value("an entity tag");
        const int type = in.int_value("an element type");
        const std::uint64_t n = in.count("a number of elements in the block",
                                         std::numeric_limits<std::int64_t>::max());
        if (dim < 0 || dim > 3) in.fail("entity dimension " + std::to_string(dim) + " is not 0-3");
        auto it = physical[dim].find(entity);
        const int phys = it == physical[dim].end() ? 0 : it->second;
        const int tag = phys > 0 ? phys - 1 : std::max(0, std::abs(entity) - 1);
        for (std::uint64_t i = 0; i < n; ++i) {
          const std::uint64_t etag =
              in.count("an element tag", std::numeric_limits<std::int64_t>::max());
          add_msh_element(in, raw, node_index, type, dim, tag, etag);
        }
      }
      in.skip_to("$EndElements");
    } else {
      in.skip_to("$End" + section.substr(1));
    }
  }
}

void read_msh22(TokenReader& in, RawMesh& raw) {
  std::unordered_map<std::uint64_t, std::uint32_t> node_index;
  bool have_nodes = false;
  while (!in.at_end()) {
    const std::string section(in.token("a section"));
    if (section.empty() || section[0] != '$') in.fail("expected a $Section, got '" + section + "'");
    if (section == "$Nodes") {
      const std::uint64_t n = in.count("a number of nodes");
      raw.points.reserve(n);
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t t = in.count("a node number", std::numeric_limits<std::int64_t>::max());
        Vec<3> p;
        for (auto& x : p) x = in.real("a node coordinate");
        if (!node_index.try_emplace(t, static_cast<std::uint32_t>(raw.points.size())).second)
          in.fail("node number " + std::to_string(t) + " appears twice");
        raw.points.push_back(p);
      }
      have_nodes = true;
      in.skip_to("$EndNodes");
    } else if (section == "$Elements") {
      if (!have_nodes) in.fail("$Elements before $Nodes");
      const std::uint64_t n = in.count("a number of elements", std::numeric_limits<std::int64_t>::max());
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t etag =
            in.count("an element number", std::numeric_limits<std::int64_t>::max());
        const int type = in.int_value("an element type");
        if (gmsh_type(type).first < 0) in.fail("unknown element type " + std::to_string(type));
        const std::uint64_t ntags = in.count("a number of tags", 1000);
        int phys = 0, elementary = 0;
        for (std::uint64_t k = 0; k < ntags; ++k) {
          const int t = in.int_value("an element tag");
          if (k == 0) phys = t;
          if (k == 1) elementary = t;
        }
        const int tag = phys > 0 ? phys - 1 : elementary > 0 ? elementary - 1 : 0;
        add_msh_element(in, raw, node_index, type, -1, tag, etag);
      }
      in.skip_to("$EndElements");
    } else {
      in.skip_to("$End" + section.substr(1));
    }
  }
}

RawMesh read_msh(const std::string& path) {
  TokenReader in(path, '\0');
  RawMesh raw;
  if (in.at_end()) in.fail("the file is empty");
  if (in.token("$MeshFormat") != "$MeshFormat") in.fail("expected $MeshFormat");
  const std::string version(in.token("the format version"));
  const std::int64_t file_type = in.integer("the file type");
  in.integer("the data size");
  if (file_type != 0)
    in.fail("binary .msh files are not supported (file type " + std::to_string(file_type) +
            "): write ASCII, e.g. gmsh -save -format msh41 or -bin 0");
  const bool v41 = version == "4.1";
  if (!v41 && version.rfind("2.", 0) != 0 && version != "2")
    in.fail("MSH version " + version + " is not supported (only 4.1 and 2.2)");
  in.skip_to("$EndMeshFormat");
  if (v41)
    read_msh41(in, raw);
  else
    read_msh22(in, raw);
  raw.lines.sort();
  raw.triangles.sort();
  raw.tetrahedra.sort();
  return raw;
}

// ---- .node / .ele / .edge / .face --------------------------------------------------------------

RawMesh read_node(const std::string& path) {
  const std::string base = strip_extension(path);
  RawMesh raw;
  std::int64_t first = 0;
  {
    TokenReader in(base + ".node", '#');
    const std::uint64_t n = in.count("the number of vertices");
    const std::int64_t dim = in.integer("the dimension");
    if (dim != 2 && dim != 3) in.fail("the dimension must be 2 or 3, got " + std::to_string(dim));
    const std::uint64_t nattr = in.count("the number of attributes", 1000);
    const std::uint64_t nmark = in.count("the number of boundary markers", 1);
    in.skip_line();
    raw.declared_dim = static_cast<int>(dim);
    raw.points.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::int64_t id = in.integer("a vertex number");
      if (i == 0) {
        first = id;
        if (first != 0 && first != 1) in.fail("vertices must be numbered from 0 or 1, not " + std::to_string(id));
      } else if (id != first + static_cast<std::int64_t>(i)) {
        in.fail("vertex number " + std::to_string(id) + " out of sequence (expected " +
                std::to_string(first + static_cast<std::int64_t>(i)) + ")");
      }
      Vec<3> p{0, 0, 0};
      for (int a = 0; a < dim; ++a) p[a] = in.real("a vertex coordinate");
      for (std::uint64_t k = 0; k < nattr + nmark; ++k) in.real("a vertex attribute or marker");
      in.skip_line();
      raw.points.push_back(p);
    }
  }
  {
    TokenReader in(base + ".ele", '#');
    const std::uint64_t n = in.count("the number of elements");
    const std::uint64_t per = in.count("the number of nodes per element", 100);
    const std::uint64_t nattr = in.count("the number of attributes", 1000);
    in.skip_line();
    const std::uint64_t corners = static_cast<std::uint64_t>(raw.declared_dim) + 1;
    if (per != corners)
      in.fail("elements with " + std::to_string(per) + " nodes are not supported: " +
              std::to_string(raw.declared_dim) + "D .ele files need " + std::to_string(corners) +
              " (linear elements)");
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::int64_t id = in.integer("an element number");
      const std::string what = "element " + std::to_string(id);
      std::array<std::uint32_t, 4> e{};
      if (corners == 3) {
        const auto t = read_refs<3>(in, raw.points.size(), first, what.c_str());
        std::copy(t.begin(), t.end(), e.begin());
      } else {
        e = read_refs<4>(in, raw.points.size(), first, what.c_str());
      }
      int region = 0;
      for (std::uint64_t k = 0; k < nattr; ++k) {
        const double a = in.real("an element attribute");
        if (k == 0) {
          if (std::abs(a) > 2e9) in.fail("region attribute " + std::to_string(a) + " does not fit an int");
          region = static_cast<int>(std::lround(a));
        }
      }
      in.skip_line();
      if (corners == 3)
        raw.triangles.add({e[0], e[1], e[2]}, region, i);
      else
        raw.tetrahedra.add(e, region, i);
    }
  }
  const std::string facet_path = base + (raw.declared_dim == 2 ? ".edge" : ".face");
  std::error_code ec;
  if (fs::exists(facet_path, ec)) {
    TokenReader in(facet_path, '#');
    const std::uint64_t n = in.count("the number of facets");
    const std::uint64_t nmark = in.count("the number of boundary markers", 1);
    in.skip_line();
    for (std::uint64_t i = 0; i < n; ++i) {
      const std::int64_t id = in.integer("a facet number");
      const std::string what = (raw.declared_dim == 2 ? "edge " : "face ") + std::to_string(id);
      std::array<std::uint32_t, 3> f{};
      if (raw.declared_dim == 2) {
        const auto e = read_refs<2>(in, raw.points.size(), first, what.c_str());
        f = {e[0], e[1], 0};
      } else {
        f = read_refs<3>(in, raw.points.size(), first, what.c_str());
      }
      const int marker = nmark ? in.int_value("a boundary marker") : 0;
      in.skip_line();
      if (raw.declared_dim == 2)
        raw.lines.add({f[0], f[1]}, marker, i);
      else
        raw.triangles.add(f, marker, i);
    }
  }
  return raw;
}

// ---- .mesh -------------------------------------------------------------------------------------

RawMesh read_medit(const std::string& path) {
  TokenReader in(path, '#');
  RawMesh raw;
  int dim = 0;
  auto section = [&]<std::size_t N>(Elements<N>& out, const char* name) {
    const std::uint64_t n = in.count("a number of elements");
    for (std::uint64_t i = 0; i < n; ++i) {
      const auto e = read_refs<N>(in, raw.points.size(), 1, name);
      out.add(e, in.int_value("a reference"), i);
    }
  };
  bool ended = false;
  while (!ended && !in.at_end()) {
    const std::string key(in.token("a keyword"));
    if (key == "MeshVersionFormatted") {
      in.integer("the version");
    } else if (key == "Dimension") {
      const std::int64_t d = in.integer("the dimension");
      if (d != 2 && d != 3) in.fail("the dimension must be 2 or 3, got " + std::to_string(d));
      dim = static_cast<int>(d);
      raw.declared_dim = dim;
    } else if (key == "Vertices") {
      if (dim == 0) in.fail("Vertices before Dimension");
      const std::uint64_t n = in.count("the number of vertices");
      raw.points.reserve(n);
      for (std::uint64_t i = 0; i < n; ++i) {
        Vec<3> p{0, 0, 0};
        for (int a = 0; a < dim; ++a) p[a] = in.real("a vertex coordinate");
        in.integer("a vertex reference");
        raw.points.push_back(p);
      }
    } else if (key == "Edges") {
      section.operator()<2>(raw.lines, "edge");
    } else if (key == "Triangles") {
      section.operator()<3>(raw.triangles, "triangle");
    } else if (key == "Tetrahedra") {
      section.operator()<4>(raw.tetrahedra, "tetrahedron");
    } else if (key == "Quadrilaterals" || key == "Hexahedra" || key == "Prisms" ||
               key == "Pyramids") {
      const int nodes = key == "Quadrilaterals" ? 4 : key == "Hexahedra" ? 8 : key == "Prisms" ? 6 : 5;
      const std::uint64_t n = in.count("a number of elements");
      for (std::uint64_t i = 0; i < n; ++i) {
        for (int k = 0; k <= nodes; ++k) in.integer("a vertex number or reference");
        raw.add_other(key == "Quadrilaterals" ? 2 : 3, "Medit " + key);
      }
    } else if (key == "End") {
      ended = true;
    } else if (key == "Identifier" || key == "Geometry") {
      in.skip_line();
      in.token("a name");  // the next line
      in.skip_line();
    } else if (std::isalpha(static_cast<unsigned char>(key[0]))) {
      while (!in.at_end() && !in.next_is_word()) in.token("data");  // numeric payload
    } else {
      in.fail("expected a keyword, got '" + key + "'");
    }
  }
  return raw;
}

// ---- .vtu --------------------------------------------------------------------------------------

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
}

RawMesh read_vtu(const std::string& path) {
  RawMesh raw;
  read_vtu_into(path, raw, false);
  const std::string bpath = boundary_vtu_path_for(path);
  std::error_code ec;
  const bool is_companion = lower_extension(strip_extension(path)) == ".boundary";
  if (!is_companion && fs::exists(bpath, ec)) read_vtu_into(bpath, raw, true);
  return raw;
}

RawMesh read_raw(const std::string& path) {
  switch (format_of(path, "read")) {
    case Format::kVtu: return read_vtu(path);
    case Format::kMsh: return read_msh(path);
    case Format::kNode: return read_node(path);
    case Format::kMedit: return read_medit(path);
  }
  return {};
}

/// (min z, max z) over the points; (0, 0) when there are none.
std::pair<double, double> z_range(const RawMesh& raw) {
  if (raw.points.empty()) return {0, 0};
  double lo = raw.points[0][2], hi = lo;
  for (const auto& p : raw.points) lo = std::min(lo, p[2]), hi = std::max(hi, p[2]);
  return {lo, hi};
}

std::string fmt(double x) {
  char s[32];
  auto r = std::to_chars(s, s + sizeof s, x);
  return std::string(s, r.ptr);
}

template <int Dim>
SimplexMesh<Dim> to_mesh(const std::string& path, RawMesh&& raw) {
  SimplexMesh<Dim> m;
  if (raw.other[Dim] > 0)
    throw InputError(path + " has " + std::to_string(raw.other[Dim]) + " " + raw.other_kind[Dim] +
                     " of dimension " + std::to_string(Dim) + ": only " +
                     (Dim == 2 ? "triangles" : "tetrahedra") + " are supported");
  if constexpr (Dim == 2) {
    if (!raw.tetrahedra.v.empty())
      throw InputError(path + " is a 3D mesh (" + std::to_string(raw.tetrahedra.v.size()) +
                       " tetrahedra), not a 2D one");
    if (raw.triangles.v.empty() && raw.other[3] > 0)
      throw InputError(path + " is a 3D mesh (" + std::to_string(raw.other[3]) + " " +
                       raw.other_kind[3] + "), not a 2D one");
    const auto [zlo, zhi] = z_range(raw);
    if (zlo != zhi)
      throw InputError(path + ": the z coordinates vary from " + fmt(zlo) + " to " + fmt(zhi) +
                       ": a triangle surface in 3D is not a 2D mesh");
    m.vertices.reserve(raw.points.size());
    for (const auto& p : raw.points) m.vertices.push_back({p[0], p[1]});
    m.cells = std::move(raw.triangles.v);
    m.cell_region = std::move(raw.triangles.tag);
    m.boundary = std::move(raw.lines.v);
    m.boundary_marker = std::move(raw.lines.tag);
  } else {
    if (raw.tetrahedra.v.empty() && !raw.triangles.v.empty())
      throw InputError(path + " has no tetrahedra, only " +
                       std::to_string(raw.triangles.v.size()) +
                       " triangles: a 2D mesh or a surface, not a 3D mesh");
    m.vertices = std::move(raw.points);
    m.cells = std::move(raw.tetrahedra.v);
    m.cell_region = std::move(raw.tetrahedra.tag);
    m.boundary = std::move(raw.triangles.v);
    m.boundary_marker = std::move(raw.triangles.tag);
  }
  return m;
}

}  // namespace

std::string boundary_vtu_path_for(const std::string& vtu_path) {
  if (lower_extension(vtu_path) == ".vtu") return strip_extension(vtu_path) + ".boundary.vtu";
  return vtu_path + ".boundary.vtu";
}

template <int Dim>
void write_mesh(const SimplexMesh<Dim>& m, const std::string& path,
                const MeshWriteOptions& options) {
  const Format f = format_of(path, "write");
  check_writable(m, path);
  switch (f) {
    case Format::kVtu: write_vtu(m, path, options); break;
    case Format::kMsh: write_msh(m, path); break;
    case Format::kNode: write_node(m, path, options); break;
    case Format::kMedit: write_medit(m, path); break;
  }
}

template <int Dim>
SimplexMesh<Dim> read_mesh(const std::string& path) {
  return to_mesh<Dim>(path, read_raw(path));
}

int mesh_file_dimension(const std::string& path) {
  const RawMesh raw = read_raw(path);
  if (!raw.tetrahedra.v.empty() || (raw.triangles.v.empty() && raw.other[3] > 0)) return 3;
  if (!raw.triangles.v.empty() || raw.other[2] > 0) {
    const auto [zlo, zhi] = z_range(raw);
    if (zlo != zhi)
      throw InputError(path + ": a triangle surface in 3D (z varies from " + fmt(zlo) + " to " +
                       fmt(zhi) + "), neither a 2D nor a 3D mesh");
    return 2;
  }
  return raw.declared_dim ? raw.declared_dim : 2;
}

template void write_mesh<2>(const SimplexMesh<2>&, const std::string&, const MeshWriteOptions&);
template void write_mesh<3>(const SimplexMesh<3>&, const std::string&, const MeshWriteOptions&);
template SimplexMesh<2> read_mesh<2>(const std::string&);
template SimplexMesh<3> read_mesh<3>(const std::string&);

}  // namespace treemesh::io
