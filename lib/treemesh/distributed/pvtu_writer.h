#pragma once
/// @file pvtu_writer.h
/// The distributed mesh as ParaView's parallel unstructured grid (docs/distributed.md): rank r
/// writes its piece OUT_rrrr.vtu (VTK XML, ascii, Float64 points written with 17 digits so that
/// they read back bit for bit; CellData Int32 region and rank; PointData Int64 gid, the global
/// vertex id), rank 0 writes OUT.pvtu naming the pieces (relative paths). Each file is written
/// all-or-nothing (io/atomic_file.h); the .pvtu only once every piece is there. Collective.

#include <string>

#include "treemesh/distributed/rank_mesh.h"

namespace treemesh::distributed {

/// The piece name of rank r for OUT.pvtu: OUT_rrrr.vtu (at least 4 digits).
std::string piece_path(const std::string& pvtu_path, int rank);

/// @throws IoError on every rank when any rank could not write (the lowest failing rank's,
/// collective.h).
void write_pvtu(MPI_Comm comm, const std::string& pvtu_path, const RankMesh& rm);

}  // namespace treemesh::distributed
