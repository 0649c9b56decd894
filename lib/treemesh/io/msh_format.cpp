// Gmsh .msh: MSH 4.1 ASCII written, 4.1 and 2.2 ASCII read (mesh_file.h has the format).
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

template <int Dim>
void write_msh(const SimplexMesh<Dim>& m, const std::string& path) {
  check_msh_tags(m, path);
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
    out.num(Dim).put(' ').num(r + 1).put(" \"").put(safe_name(region_name(m, r))).put("\"\n");
  for (const auto& [k, facets] : markers)
    out.num(Dim - 1).put(' ').num(k + 1).put(" \"").put(safe_name(marker_name(m, k))).put("\"\n");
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

/// One element with `tag` (region / marker) and element tag `etag`; `node_index` maps node
/// tags to point indices. `dim` is the element's dimension when the type is unknown.
void add_msh_element(TokenReader& in, RawMesh& raw,
                     const std::unordered_map<std::uint64_t, std::uint32_t>& node_index, int type,
                     int dim, int tag, std::uint64_t etag) {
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
    case 1:
      raw.lines.add(refs.operator()<2>(), tag, etag);
      break;
    case 2:
      raw.triangles.add(refs.operator()<3>(), tag, etag);
      break;
    case 4:
      raw.tetrahedra.add(refs.operator()<4>(), tag, etag);
      break;
    default:
      if (tdim != 0)
        raw.add_other(tdim >= 0 ? tdim : dim, "Gmsh elements of type " + std::to_string(type));
      if (nodes > 0)
        for (int i = 0; i < nodes; ++i) in.token("a node tag");
      else
        in.skip_line();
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

void read_msh41(TokenReader& in, RawMesh& raw) {
  // (dim, entity tag) -> first physical tag (0: none).
  std::array<std::unordered_map<int, int>, 4> physical;
  std::unordered_map<std::uint64_t, std::uint32_t> node_index;
  bool have_nodes = false;
  while (!in.at_end()) {
    const std::string section(in.token("a section"));
    if (section.empty() || section[0] != '$') in.fail("expected a $Section, got '" + section + "'");
    if (section == "$PhysicalNames") {
      read_physical_names(in, raw);
    } else if (section == "$Entities") {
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
          if (parametric)
            for (int k = 0; k < dim; ++k) in.real("a parametric coordinate");
          if (!node_index.try_emplace(tags[i], static_cast<std::uint32_t>(raw.points.size()))
                   .second)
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
        const std::uint64_t n =
            in.count("a number of elements in the block", std::numeric_limits<std::int64_t>::max());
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
    if (section == "$PhysicalNames") {
      read_physical_names(in, raw);
    } else if (section == "$Nodes") {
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
      const std::uint64_t n =
          in.count("a number of elements", std::numeric_limits<std::int64_t>::max());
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

}  // namespace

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

template void write_msh<2>(const SimplexMesh<2>&, const std::string&);
template void write_msh<3>(const SimplexMesh<3>&, const std::string&);

}  // namespace treemesh::io::detail
