// Triangle / TetGen .node, .ele, .edge, .face (mesh_file.h has the format).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "treemesh/core/error.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/detail/mesh_formats.h"
#include "treemesh/io/detail/text_out.h"
#include "treemesh/io/detail/token_reader.h"

namespace treemesh::io::detail {

namespace fs = std::filesystem;
using mesh::SimplexMesh;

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
    put_name_table(out, m, true, false);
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
    put_name_table(out, m, false, true);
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
    raw.points.reserve(in.reservable(n, 6));  // "i x y\n": >= 6 bytes a node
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

template void write_node<2>(const SimplexMesh<2>&, const std::string&, const MeshWriteOptions&);
template void write_node<3>(const SimplexMesh<3>&, const std::string&, const MeshWriteOptions&);

}  // namespace treemesh::io::detail
