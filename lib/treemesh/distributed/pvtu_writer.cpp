// Pieces and the .pvtu (pvtu_writer.h), VTK XML written by hand (ascii: this version favours
// exactness and simplicity over size).
#include "treemesh/distributed/pvtu_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "treemesh/core/error.h"
#include "treemesh/distributed/collective.h"
#include "treemesh/io/atomic_file.h"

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
  io::OutputTransaction tx;
  std::ofstream f(tx.add(path));
  const auto& m = rm.mesh;
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << m.vertices.size() << "\" NumberOfCells=\"" << m.cells.size() << "\">\n";
  f << "<PointData><DataArray type=\"Int64\" Name=\"gid\" format=\"ascii\">\n";
  for (auto g : rm.global_id) f << g << "\n";
  f << "</DataArray></PointData>\n<CellData>\n<DataArray type=\"Int32\" Name=\"region\" "
       "format=\"ascii\">\n";
  for (auto r : m.cell_region) f << r << "\n";
  f << "</DataArray>\n<DataArray type=\"Int32\" Name=\"rank\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < m.cells.size(); ++c) f << rank << "\n";
  f << "</DataArray>\n</CellData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  char buf[96];
  for (const auto& p : m.vertices) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p[0], p[1], p[2]);
    f << buf;
  }
  f << "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (const auto& c : m.cells) f << c[0] << " " << c[1] << " " << c[2] << " " << c[3] << "\n";
  f << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < m.cells.size(); ++c) f << 4 * (c + 1) << "\n";
  f << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < m.cells.size(); ++c) f << "10\n";
  f << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  f.close();
  if (!f) throw IoError("cannot write " + path);
  tx.commit();
}

void write_index(const std::string& path, int size) {
  io::OutputTransaction tx;
  std::ofstream f(tx.add(path));
  f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<PUnstructuredGrid GhostLevel=\"0\">\n"
       "<PPointData><PDataArray type=\"Int64\" Name=\"gid\"/></PPointData>\n"
       "<PCellData><PDataArray type=\"Int32\" Name=\"region\"/>"
       "<PDataArray type=\"Int32\" Name=\"rank\"/></PCellData>\n"
       "<PPoints><PDataArray type=\"Float64\" NumberOfComponents=\"3\"/></PPoints>\n";
  for (int r = 0; r < size; ++r)
    f << "<Piece Source=\"" << std::filesystem::path(piece_path(path, r)).filename().string()
      << "\"/>\n";
  f << "</PUnstructuredGrid>\n</VTKFile>\n";
  f.close();
  if (!f) throw IoError("cannot write " + path);
  tx.commit();
}

}  // namespace

std::string piece_path(const std::string& pvtu_path, int rank) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "_%04d.vtu", rank);
  return stem(pvtu_path) + buf;
}

void write_pvtu(MPI_Comm comm, const std::string& pvtu_path, const RankMesh& rm) {
  int rank = 0, size = 0;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  collectively(comm, [&] { write_piece(piece_path(pvtu_path, rank), rm, rank); });
  collectively(comm, [&] {
    if (rank == 0) write_index(pvtu_path, size);
  });
}

}  // namespace treemesh::distributed
