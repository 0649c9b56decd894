// Gmsh .msh: MSH 4.1 written binary (the default) or ASCII; 4.1 binary (little-endian, data
// size 8) and ASCII, and 2.2 ASCII read (mesh_file.h has the format).
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/detail/mesh_formats.h"
#include "treemesh/io/detail/text_out.h"
#include "treemesh/io/detail/token_reader.h"

namespace treemesh::io::detail {

namespace fs = std::filesystem;
using mesh::SimplexMesh;

namespace {

/// .msh tags are region + 1 and marker + 1: regions and markers must be in [0, INT_MAX).
template <int Dim>
void check_msh_tags(const SimplexMesh<Dim>& m, const std::string& path) {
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
}

}  // namespace

namespace {

/// The MSH 4.1 sections after $MeshFormat, ASCII or binary (`$MeshFormat 4.1 1 8`: the section
/// headers and $PhysicalNames stay text, the rest is raw little-endian: int = int32, size_t =
/// uint64, double; each binary block ends with '\n' before its $End line).
template <int Dim>
class MshWriter {
 public:
  MshWriter(const SimplexMesh<Dim>& m, TextOut& out, bool binary)
      : m_(m), out_(out), binary_(binary) {
    std::vector<std::size_t>* last = nullptr;  // the map looked up only when the region changes
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
      if (c == 0 || m.cell_region[c] != m.cell_region[c - 1]) last = &regions_[m.cell_region[c]];
      last->push_back(c);
    }
    for (std::size_t b = 0; b < m.boundary.size(); ++b) markers_[m.boundary_marker[b]].push_back(b);
    if (regions_.empty()) regions_[0];  // the nodes need an entity to live on
  }

  void write() {
    out_.put("$MeshFormat\n4.1 ").put(binary_ ? "1" : "0").put(" 8\n");
    if (binary_) {
      const std::int32_t one = 1;
      out_.bytes(&one, sizeof one).put('\n');
    }
    out_.put("$EndMeshFormat\n");
    physical_names();
    entities();
    nodes();
    elements();
  }

 private:
  // One value: text with a separator after it, or raw bytes.
  void sz(std::uint64_t x, char sep = ' ') {
    if (binary_)
      out_.bytes(&x, sizeof x);
    else
      out_.num(x).put(sep);
  }
  void i32(std::int32_t x, char sep = ' ') {
    if (binary_)
      out_.bytes(&x, sizeof x);
    else
      out_.num(x).put(sep);
  }
  void dbl(double x, char sep = ' ') {
    if (binary_)
      out_.bytes(&x, sizeof x);
    else
      out_.num(x).put(sep);
  }
  void end(const char* section) {
    if (binary_) out_.put('\n');
    out_.put("$End").put(section).put('\n');
  }

  void physical_names() {
    out_.put("$PhysicalNames\n").num(regions_.size() + markers_.size()).put('\n');
    for (const auto& [r, cells] : regions_)
      out_.num(Dim).put(' ').num(r + 1).put(" \"").put(safe_name(region_name(m_, r))).put("\"\n");
    for (const auto& [k, facets] : markers_)
      out_.num(Dim - 1)
          .put(' ')
          .num(k + 1)
          .put(" \"")
          .put(safe_name(marker_name(m_, k)))
          .put("\"\n");
    out_.put("$EndPhysicalNames\n");
  }

  // $Entities: numPoints numCurves numSurfaces numVolumes, then each entity by dimension:
  // tag minX minY minZ maxX maxY maxZ numPhysicalTags physicalTag numBounding(0).
  template <class Simplices>
  void entity(int tag, const Simplices& simplices, const std::vector<std::size_t>& ids) {
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    bool first = true;
    for (std::size_t i : ids)
      for (auto v : simplices[i]) {
        for (int a = 0; a < Dim; ++a) {
          const double x = m_.vertices[v][a];
          lo[a] = first ? x : std::min(lo[a], x);
          hi[a] = first ? x : std::max(hi[a], x);
        }
        first = false;
      }
    i32(tag);
    for (double x : lo) dbl(x);
    for (double x : hi) dbl(x);
    sz(1);
    i32(tag);
    sz(0, '\n');
  }
  void entities() {
    out_.put("$Entities\n");
    std::array<std::size_t, 4> counts{0, 0, 0, 0};
    counts[Dim] = regions_.size();
    counts[Dim - 1] = markers_.size();
    for (int d = 0; d < 4; ++d) sz(counts[d], d < 3 ? ' ' : '\n');
    for (const auto& [k, facets] : markers_) entity(k + 1, m_.boundary, facets);
    for (const auto& [r, cells] : regions_) entity(r + 1, m_.cells, cells);
    end("Entities");
  }

  void nodes() {
    const std::size_t nv = m_.vertices.size();
    out_.put("$Nodes\n");
    if (nv == 0) {
      for (int k = 0; k < 4; ++k) sz(0, k < 3 ? ' ' : '\n');
    } else {
      sz(1);
      sz(nv);
      sz(1);
      sz(nv, '\n');
      i32(Dim);
      i32(regions_.begin()->first + 1);
      i32(0);
      sz(nv, '\n');
      if (binary_) {
        out_.values<std::uint64_t>(nv, [](std::size_t v) { return v + 1; });
        const auto& p = m_.vertices;
        out_.values<double>(3 * nv,
                            [&](std::size_t i) { return i % 3 < Dim ? p[i / 3][i % 3] : 0.0; });
      } else {
        for (std::size_t v = 0; v < nv; ++v) out_.num(v + 1).put('\n');
        for (const auto& p : m_.vertices)
          for (int a = 0; a < 3; ++a) out_.num(a < Dim ? p[a] : 0.0).put(a < 2 ? ' ' : '\n');
      }
    }
    end("Nodes");
  }

  /// One block of elements: tag `first + id + 1` and the simplices' vertices + 1 each.
  template <class Simplices>
  void block(int dim, int tag, int type, const Simplices& simplices,
             const std::vector<std::size_t>& ids, std::size_t first) {
    i32(dim);
    i32(tag);
    i32(type);
    sz(ids.size(), '\n');
    constexpr std::size_t n = std::tuple_size_v<typename Simplices::value_type>;
    if (binary_) {
      // A chunk of whole elements at a time: tag, then the n node tags (vertex + 1).
      constexpr std::size_t kChunk = 1024;
      std::uint64_t chunk[kChunk * (n + 1)];
      for (std::size_t b = 0; b < ids.size(); b += kChunk) {
        const std::size_t count = std::min(kChunk, ids.size() - b);
        std::uint64_t* w = chunk;
        for (std::size_t i = b; i < b + count; ++i) {
          const std::size_t e = ids[i];
          *w++ = first + e + 1;
          for (std::size_t k = 0; k < n; ++k) *w++ = std::uint64_t(simplices[e][k]) + 1;
        }
        out_.bytes(chunk, count * (n + 1) * sizeof(std::uint64_t));
      }
      return;
    }
    for (std::size_t e : ids) {
      out_.num(first + e + 1);
      for (auto v : simplices[e]) out_.put(' ').num(v + 1);
      out_.put('\n');
    }
  }
  void elements() {
    const std::size_t nc = m_.cells.size(), ne = nc + m_.boundary.size();
    std::size_t blocks = markers_.size();
    for (const auto& [r, cells] : regions_) blocks += !cells.empty();
    out_.put("$Elements\n");
    sz(blocks);
    sz(ne);
    sz(ne == 0 ? 0 : 1);
    sz(ne, '\n');
    for (const auto& [r, cells] : regions_)
      if (!cells.empty()) block(Dim, r + 1, Dim == 2 ? 2 : 4, m_.cells, cells, 0);
    for (const auto& [k, facets] : markers_)
      block(Dim - 1, k + 1, Dim == 2 ? 1 : 2, m_.boundary, facets, nc);
    end("Elements");
  }

  const SimplexMesh<Dim>& m_;
  TextOut& out_;
  bool binary_;
  std::map<int, std::vector<std::size_t>> regions_, markers_;  // by tag, in mesh order
};

}  // namespace

template <int Dim>
void write_msh(const SimplexMesh<Dim>& m, const std::string& path, bool binary) {
  check_msh_tags(m, path);
  OutputTransaction tx;
  TextOut out(tx.add(path), path);
  MshWriter<Dim>(m, out, binary).write();
  out.close();
  tx.commit();
}

namespace {

/// Gmsh element type -> (dimension, number of nodes); {-1, 0} when unknown.
// clang-format off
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
// clang-format on

using NodeIndex = std::unordered_map<std::uint64_t, std::uint32_t>;
constexpr std::uint64_t kTagMax = std::numeric_limits<std::int64_t>::max();

/// One element of Gmsh `type` with `tag` (region / marker) and element tag `etag`: its node
/// tags come from `node_tag()` and map to point indices through `node_index`. Other types are
/// counted in raw.add_other (as dimension `dim` when the type is unknown) and their nodes
/// passed over by `skip_nodes(n)`, n = 0 when the type and so its node count are unknown.
template <class NodeTag, class SkipNodes>
void add_msh_element(TokenReader& in, RawMesh& raw, const NodeIndex& node_index, int type, int dim,
                     int tag, std::uint64_t etag, NodeTag node_tag, SkipNodes skip_nodes) {
  auto refs = [&]<std::size_t N>() {
    std::array<std::uint32_t, N> e;
    for (std::size_t i = 0; i < N; ++i) {
      const std::uint64_t t = node_tag();
      auto it = node_index.find(t);
      if (it == node_index.end())
        in.fail("element " + std::to_string(etag) + " refers to node " + std::to_string(t) +
                ", which is not in $Nodes");
      e[i] = it->second;
    }
    return e;
  };
  switch (type) {
    case 1:
      raw.lines.add(refs.template operator()<2>(), tag, etag);
      break;
    case 2:
      raw.triangles.add(refs.template operator()<3>(), tag, etag);
      break;
    case 4:
      raw.tetrahedra.add(refs.template operator()<4>(), tag, etag);
      break;
    default: {
      const auto [tdim, nodes] = gmsh_type(type);
      if (tdim != 0)
        raw.add_other(tdim >= 0 ? tdim : dim, "Gmsh elements of type " + std::to_string(type));
      skip_nodes(nodes);
    }
  }
}

/// $PhysicalNames (the same in MSH 2.2 and 4.1): "dim tag \"name\"" lines; the names land on the
/// tags the elements get (physical tag - 1).
void read_physical_names(TokenReader& in, RawMesh& raw) {
  const std::uint64_t n = in.count("a number of physical names");
  for (std::uint64_t i = 0; i < n; ++i) {
    const int dim = in.int_value("a physical dimension");
    if (dim < 0 || dim > 3) in.fail("physical dimension " + std::to_string(dim) + " is not 0..3");
    const int tag = in.int_value("a physical tag");
    if (tag <= 0) in.fail("physical tag " + std::to_string(tag) + " is not positive");
    raw.tag_names[dim][tag - 1] = in.quoted("a physical name");
  }
  in.skip_to("$EndPhysicalNames");
}

/// MSH 4.1, ASCII or binary (`4.1 1 8`, little-endian): the same sections; in the binary file
/// each section's data are raw int32 / uint64 / double values after its header line.
template <bool Binary>
class Msh41Reader {
 public:
  Msh41Reader(TokenReader& in, RawMesh& raw) : in_(in), raw_(raw) {}

  void read() {
    while (!in_.at_end()) {
      const std::string section(in_.token("a section"));
      if (section.empty() || section[0] != '$')
        in_.fail("expected a $Section, got '" + section + "'");
      if (section == "$PhysicalNames") {
        read_physical_names(in_, raw_);  // ASCII in both
        continue;
      }
      if (section == "$Entities") {
        entities();
      } else if (section == "$Nodes") {
        nodes();
      } else if (section == "$Elements") {
        elements();
      }
      in_.skip_to("$End" + section.substr(1));
    }
  }

 private:
  // The fewest bytes a node tag and a node take ("t\n", "t x y z\n"; a uint64, 3 doubles):
  // counts are the file's word, so only what the rest of the file can hold is reserved.
  static constexpr std::size_t kTagBytes = Binary ? 8 : 2, kNodeBytes = Binary ? 24 : 8;

  void begin_data() {
    if constexpr (Binary) in_.end_line();
  }
  std::uint64_t count(const char* what, std::uint64_t max = std::uint64_t(1) << 32) {
    if constexpr (!Binary) return in_.count(what, max);
    const auto x = in_.binary<std::uint64_t>(what);
    if (x > max) in_.fail(std::string(what) + " " + std::to_string(x) + " is out of range");
    return x;
  }
  int integer(const char* what) {
    if constexpr (Binary)
      return in_.binary<std::int32_t>(what);
    else
      return in_.int_value(what);
  }
  double real(const char* what) {
    if constexpr (!Binary) return in_.real(what);
    const double x = in_.binary<double>(what);
    if (!std::isfinite(x)) in_.fail(std::string(what) + " is not finite");
    return x;
  }
  /// A value read only to get past it (bounding boxes, parametric coordinates).
  void skip_real(const char* what) {
    if constexpr (Binary)
      in_.binary<double>(what);
    else
      in_.real(what);
  }

  void entities() {
    begin_data();
    std::array<std::uint64_t, 4> n;
    for (auto& x : n) x = count("an entity count");
    for (int d = 0; d < 4; ++d)
      for (std::uint64_t i = 0; i < n[d]; ++i) {
        const int tag = integer("an entity tag");
        for (int k = 0; k < (d == 0 ? 3 : 6); ++k) skip_real("an entity bounding box");
        const std::uint64_t np = count("a number of physical tags");
        int first = 0;
        for (std::uint64_t k = 0; k < np; ++k) {
          const int p = integer("a physical tag");
          if (k == 0) first = std::abs(p);
        }
        physical_[d][tag] = first;
        if (d > 0) {
          const std::uint64_t nb = count("a number of bounding entities");
          for (std::uint64_t k = 0; k < nb; ++k) integer("a bounding entity tag");
        }
      }
  }

  void nodes() {
    begin_data();
    const std::uint64_t blocks = count("a number of node blocks");
    const std::uint64_t total = count("a number of nodes");
    count("the minimum node tag", kTagMax);
    count("the maximum node tag", kTagMax);
    raw_.points.reserve(in_.reservable(total, kNodeBytes));
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const int dim = integer("an entity dimension");
      integer("an entity tag");
      const int parametric = integer("the parametric flag");
      const std::uint64_t n = count("a number of nodes in the block");
      std::vector<std::uint64_t> tags;
      tags.reserve(in_.reservable(n, kTagBytes));
      for (std::uint64_t i = 0; i < n; ++i) tags.push_back(count("a node tag", kTagMax));
      for (std::uint64_t i = 0; i < n; ++i) {
        Vec<3> p;
        for (auto& x : p) x = real("a node coordinate");
        if (parametric)
          for (int k = 0; k < dim; ++k) skip_real("a parametric coordinate");
        if (!node_index_.try_emplace(tags[i], static_cast<std::uint32_t>(raw_.points.size()))
                 .second)
          in_.fail("node tag " + std::to_string(tags[i]) + " appears twice");
        raw_.points.push_back(p);
      }
    }
    if (raw_.points.size() != total)
      in_.fail("$Nodes announced " + std::to_string(total) + " nodes but has " +
               std::to_string(raw_.points.size()));
    have_nodes_ = true;
  }

  void elements() {
    if (!have_nodes_) in_.fail("$Elements before $Nodes");
    begin_data();
    const std::uint64_t blocks = count("a number of element blocks");
    count("a number of elements", kTagMax);
    count("the minimum element tag", kTagMax);
    count("the maximum element tag", kTagMax);
    for (std::uint64_t b = 0; b < blocks; ++b) {
      const int dim = integer("an entity dimension");
      const int entity = integer("an entity tag");
      const int type = integer("an element type");
      const std::uint64_t n = count("a number of elements in the block", kTagMax);
      if (dim < 0 || dim > 3) in_.fail("entity dimension " + std::to_string(dim) + " is not 0-3");
      if (Binary && gmsh_type(type).second == 0)
        in_.fail("unknown element type " + std::to_string(type) +
                 " (a binary file cannot be read past it)");
      auto it = physical_[dim].find(entity);
      const int phys = it == physical_[dim].end() ? 0 : it->second;
      const int tag = phys > 0 ? phys - 1 : std::max(0, std::abs(entity) - 1);
      const auto node_tag = [&] { return count("a node tag", kTagMax); };
      const auto skip_nodes = [&](int nodes) {
        if (!Binary && nodes == 0) in_.skip_line();
        for (int k = 0; k < nodes; ++k) Binary ? void(node_tag()) : void(in_.token("a node tag"));
      };
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t etag = count("an element tag", kTagMax);
        add_msh_element(in_, raw_, node_index_, type, dim, tag, etag, node_tag, skip_nodes);
      }
    }
  }

  TokenReader& in_;
  RawMesh& raw_;
  std::array<std::unordered_map<int, int>, 4> physical_;  // (dim, entity) -> physical tag
  NodeIndex node_index_;
  bool have_nodes_ = false;
};

void read_msh22(TokenReader& in, RawMesh& raw) {
  NodeIndex node_index;
  bool have_nodes = false;
  while (!in.at_end()) {
    const std::string section(in.token("a section"));
    if (section.empty() || section[0] != '$') in.fail("expected a $Section, got '" + section + "'");
    if (section == "$PhysicalNames") {
      read_physical_names(in, raw);
    } else if (section == "$Nodes") {
      const std::uint64_t n = in.count("a number of nodes");
      raw.points.reserve(in.reservable(n, 8));  // "t x y z\n": >= 8 bytes a node
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t t = in.count("a node number", kTagMax);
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
      const std::uint64_t n = in.count("a number of elements", kTagMax);
      for (std::uint64_t i = 0; i < n; ++i) {
        const std::uint64_t etag = in.count("an element number", kTagMax);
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
        add_msh_element(
            in, raw, node_index, type, -1, tag, etag,
            [&] { return in.count("a node tag", kTagMax); },
            [&](int nodes) {
              if (nodes == 0) in.skip_line();
              for (int k = 0; k < nodes; ++k) in.token("a node tag");
            });
      }
      in.skip_to("$EndElements");
    } else {
      in.skip_to("$End" + section.substr(1));
    }
  }
}

}  // namespace

RawMesh read_msh(const std::string& path) {
  TokenReader in(path, '\0');
  RawMesh raw;
  if (in.at_end()) in.fail("the file is empty");
  if (in.token("$MeshFormat") != "$MeshFormat") in.fail("expected $MeshFormat");
  const std::string version(in.token("the format version"));
  const std::int64_t file_type = in.integer("the file type");
  const std::int64_t data_size = in.integer("the data size");
  const bool v41 = version == "4.1";
  if (file_type != 0 && !(v41 && file_type == 1))
    in.fail("binary .msh files are not supported but in MSH 4.1 (file type " +
            std::to_string(file_type) + ", version " + version +
            "): write ASCII or 4.1, e.g. gmsh -save -format msh41");
  if (!v41 && version.rfind("2.", 0) != 0 && version != "2")
    in.fail("MSH version " + version + " is not supported (only 4.1 and 2.2)");
  if (file_type == 1) {
    if (data_size != 8)
      in.fail("binary .msh with data size " + std::to_string(data_size) +
              " is not supported (only 8)");
    in.end_line();
    if (in.binary<std::int32_t>("the byte-order int") != 1)
      in.fail("binary .msh in big-endian byte order is not supported");
  }
  in.skip_to("$EndMeshFormat");
  if (file_type == 1)
    Msh41Reader<true>(in, raw).read();
  else if (v41)
    Msh41Reader<false>(in, raw).read();
  else
    read_msh22(in, raw);
  raw.lines.sort();
  raw.triangles.sort();
  raw.tetrahedra.sort();
  return raw;
}

template void write_msh<2>(const SimplexMesh<2>&, const std::string&, bool);
template void write_msh<3>(const SimplexMesh<3>&, const std::string&, bool);

}  // namespace treemesh::io::detail
