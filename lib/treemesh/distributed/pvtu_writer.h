#pragma once
/// @file pvtu_writer.h
/// The distributed mesh as ParaView's parallel unstructured grid (docs/distributed.md). Rank r
/// writes its piece with the serial .vtu writer (io/mesh_file.h: raw appended binary, the same
/// arrays as a serial .vtu): OUT_rrrr.vtu (its tets; CellData region, min_angle, max_angle,
/// quality and Int32 rank; PointData Int64 gid, the global vertex id; FieldData naming the
/// tags) and OUT_rrrr_boundary.vtu (its boundary facets, CellData marker), the two as one
/// transaction. Once every piece is there, rank 0 writes OUT.pvtu and OUT_boundary.pvtu naming
/// the pieces (relative paths) and OUT.pvd, the collection of the two (blocks "volume" and
/// "boundary", as beside a serial .vtu), the three as one transaction (io/atomic_file.h). A
/// failed piece leaves no index. Collective.

#include <string>

#include "treemesh/distributed/rank_mesh.h"

namespace treemesh::distributed {

/// The piece name of rank r for OUT.pvtu: OUT_rrrr.vtu (at least 4 digits).
std::string piece_path(const std::string& pvtu_path, int rank);

/// "DIR/OUT.pvtu" -> "DIR/OUT_boundary.pvtu", the index of the boundary pieces.
std::string boundary_pvtu_path(const std::string& pvtu_path);

/// "DIR/OUT.pvtu" -> "DIR/OUT.pvd", the collection of the two indexes.
std::string collection_pvd_path(const std::string& pvtu_path);

/// @throws IoError on every rank when any rank could not write (the lowest failing rank's,
/// collective.h); InputError likewise for an unusable mesh (io::write_mesh's).
void write_pvtu(MPI_Comm comm, const std::string& pvtu_path, const RankMesh& rm);

}  // namespace treemesh::distributed
