// Medit .mesh, ASCII (mesh_file.h has the format).
#include <cstdint>
#include <filesystem>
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
void write_medit(const SimplexMesh<Dim>& m, const std::string& path) {
  OutputTransaction tx;
  TextOut out(tx.add(path), path);
  out.put("MeshVersionFormatted 2\n\nDimension ").num(Dim).put("\n\n");
  put_name_table(out, m, true, true);
  out.put("Vertices\n");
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
      raw.points.reserve(in.reservable(n, 6));  // "x y z r\n": >= 6 bytes a vertex in 2D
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

template void write_medit<2>(const SimplexMesh<2>&, const std::string&);
template void write_medit<3>(const SimplexMesh<3>&, const std::string&);

}  // namespace treemesh::io::detail
