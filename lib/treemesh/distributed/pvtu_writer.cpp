// Pieces through the serial .vtu writer, and the .pvtu indexes (pvtu_writer.h).
#include "treemesh/distributed/pvtu_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "treemesh/core/error.h"
#include "treemesh/distributed/collective.h"
#include "treemesh/io/atomic_file.h"
#include "treemesh/io/mesh_file.h"
#include "treemesh/io/vtk_collection.h"

namespace treemesh::distributed {

namespace {

std::string stem(const std::string& pvtu_path) {
  const std::string ext = ".pvtu";
  if (pvtu_path.size() > ext.size() &&
      pvtu_path.compare(pvtu_path.size() - ext.size(), ext.size(), ext) == 0)
    return pvtu_path.substr(0, pvtu_path.size() - ext.size());
  return pvtu_path;
}

void write_piece(const std::string& path, const RankMesh& rm, int rank) {
  const std::vector<std::int32_t> ranks(rm.mesh.cells.size(), rank);
  io::MeshWriteOptions o;
  o.collection_file = false;  // the .pvd names the two .pvtu files
  o.vtu_arrays = {{"rank", false, &ranks, nullptr}, {"gid", true, nullptr, &rm.global_id}};
  io::write_mesh(rm.mesh, path, o);
}

/// A .pvtu naming `pieces`, whose arrays are declared by the P* elements in `arrays`.
void write_index(const std::string& tmp, const std::string& path, const std::string& arrays,
                 const std::vector<std::string>& pieces) {
  std::ofstream f(tmp);
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
       "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <PUnstructuredGrid "
       "GhostLevel=\"0\">\n"
    << arrays << "    <PPoints><PDataArray type=\"Float64\" NumberOfComponents=\"3\"/></PPoints>\n";
  for (const auto& p : pieces)
    f << "    <Piece Source=\"" << std::filesystem::path(p).filename().string() << "\"/>\n";
  f << "  </PUnstructuredGrid>\n</VTKFile>\n";
  f.close();
  if (!f) throw IoError("cannot write " + path);
}

void write_indexes(const std::string& pvtu_path, int size) {
  std::vector<std::string> pieces, boundaries;
  for (int r = 0; r < size; ++r) {
    pieces.push_back(piece_path(pvtu_path, r));
    boundaries.push_back(io::boundary_vtu_path_for(pieces.back()));
  }
  const std::string bpath = boundary_pvtu_path(pvtu_path), pvd = collection_pvd_path(pvtu_path);
  io::OutputTransaction tx;
  write_index(tx.add(pvtu_path), pvtu_path,
              "    <PPointData><PDataArray type=\"Int64\" Name=\"gid\"/></PPointData>\n"
              "    <PCellData>\n"
              "      <PDataArray type=\"Int32\" Name=\"region\"/>\n"
              "      <PDataArray type=\"Float64\" Name=\"min_angle\"/>\n"
              "      <PDataArray type=\"Float64\" Name=\"max_angle\"/>\n"
              "      <PDataArray type=\"Float64\" Name=\"quality\"/>\n"
              "      <PDataArray type=\"Int32\" Name=\"rank\"/>\n"
              "    </PCellData>\n",
              pieces);
  write_index(tx.add(bpath), bpath,
              "    <PCellData><PDataArray type=\"Int32\" Name=\"marker\"/></PCellData>\n",
              boundaries);
  io::write_collection(tx.add(pvd), pvd, {{"volume", pvtu_path}, {"boundary", bpath}});
  tx.commit();
}

}  // namespace

std::string piece_path(const std::string& pvtu_path, int rank) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "_%04d.vtu", rank);
  return stem(pvtu_path) + buf;
}

std::string boundary_pvtu_path(const std::string& pvtu_path) {
  return stem(pvtu_path) + "_boundary.pvtu";
}

std::string collection_pvd_path(const std::string& pvtu_path) { return stem(pvtu_path) + ".pvd"; }

void write_pvtu(MPI_Comm comm, const std::string& pvtu_path, const RankMesh& rm) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  collectively(comm, [&] { write_piece(piece_path(pvtu_path, rank), rm, rank); });
  collectively(comm, [&] {
    if (rank == 0) write_indexes(pvtu_path, size);
  });
}

}  // namespace treemesh::distributed
