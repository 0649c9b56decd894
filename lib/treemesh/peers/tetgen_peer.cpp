// TetGen as a comparison peer (tetgen_peer.h).
#include "treemesh/peers/tetgen_peer.h"

#include <tetgen.h>

#include <cctype>
#include <chrono>
#include <string>
#include <vector>

#include "treemesh/core/error.h"

namespace treemesh::peers {

mesh::TetMesh tetgen_mesh(const mesh::TriangleSurface& s, const std::string& switches,
                          TetgenStats* stats) {
  TetgenPlc plc;
  plc.points = s.vertices;
  plc.triangles = s.triangles;
  plc.markers = s.triangle_tag;
  return tetgen_mesh(plc, switches, stats);
}

namespace {

void check_switches(const std::string& switches) {
  for (char c : switches)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '/' || c == '-' || c == '+'))
      throw ParameterError("TetGen switches may hold letters, digits and . / - + only (got '" +
                           switches + "')");
}

}  // namespace

mesh::CavityMesher tetgen_cavity_mesher(const std::string& switches) {
  check_switches(switches);
  return [sw = switches + "Y"](const mesh::CavityPlc& cavity) {
    TetgenPlc plc;
    plc.points = cavity.points;
    plc.triangles = cavity.triangles;
    return tetgen_mesh(plc, sw);
  };
}

mesh::TetMesh tetgen_mesh(const TetgenPlc& s, const std::string& switches, TetgenStats* stats) {
  check_switches(switches);
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(s.points.size());
  in.pointlist = new REAL[3 * s.points.size()];
  for (std::size_t i = 0; i < s.points.size(); ++i)
    for (int a = 0; a < 3; ++a) in.pointlist[3 * i + a] = s.points[i][a];
  in.numberoffacets = static_cast<int>(s.triangles.size());
  in.facetlist = new tetgenio::facet[s.triangles.size()];
  in.facetmarkerlist = new int[s.triangles.size()];
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fc.polygonlist[0]);
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) fc.polygonlist[0].vertexlist[k] = static_cast<int>(s.triangles[f][k]);
    in.facetmarkerlist[f] = f < s.markers.size() ? s.markers[f] : 0;
  }
  std::string sw = switches + "Qz";
  std::vector<char> buf(sw.begin(), sw.end());
  buf.push_back('\0');
  const auto t0 = std::chrono::steady_clock::now();
  try {
    tetrahedralize(buf.data(), &in, &out);
  } catch (int code) {
    throw Error("TetGen failed (error " + std::to_string(code) + ") with switches '" + switches + "'");
  }
  if (stats)
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mesh::TetMesh m;
  m.vertices.resize(static_cast<std::size_t>(out.numberofpoints));
  for (int i = 0; i < out.numberofpoints; ++i)
    m.vertices[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  m.cells.resize(static_cast<std::size_t>(out.numberoftetrahedra));
  for (int t = 0; t < out.numberoftetrahedra; ++t) {
    auto& c = m.cells[t];
    for (int k = 0; k < 4; ++k) c[k] = static_cast<std::uint32_t>(out.tetrahedronlist[t * out.numberofcorners + k]);
    if (mesh::volume6(m, c) < 0)
      std::swap(c[2], c[3]);
  }
  m.cell_region.assign(m.cells.size(), 0);
  return m;
}

}  // namespace treemesh::peers
