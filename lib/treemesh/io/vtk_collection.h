#pragma once
/// @file vtk_collection.h
/// ParaView-friendly companions of the .vtu outputs: the names of the secondary files, and a
/// ParaView Data collection (.pvd) that groups the files of one result so that one
/// `paraview OUT.pvd` opens them together as a multiblock.
///
/// Names: a secondary file is "DIR/OUT_boundary.vtu" / "DIR/OUT_points.vtu", never
/// "OUT.boundary.vtu": ParaView (5.11) matches readers on everything after the first dot of a
/// file name, so "OUT.boundary.vtu" goes to its Enzo reader (extension "boundary") and shows
/// 0 cells. With a single dot, ".vtu" is the only extension ParaView sees.
///
/// The .pvd (VTK's "Collection" XML file, read by ParaView's PVDReader):
///
///     <?xml version="1.0"?>
///     <VTKFile type="Collection" version="0.1" byte_order="LittleEndian">
///       <Collection>
///         <DataSet timestep="0" part="0" name="volume" file="OUT.vtu"/>
///         <DataSet timestep="0" part="1" name="boundary" file="OUT_boundary.vtu"/>
///       </Collection>
///     </VTKFile>
///
/// one DataSet per part (one block each), `file` relative to the .pvd's directory.

#include <string>
#include <vector>

#include "treemesh/core/export.h"

namespace treemesh::io {

/// "DIR/OUT.vtu" -> "DIR/OUT" + suffix + ".vtu" (any other extension is kept and suffix +
/// ".vtu" appended): the name of a secondary .vtu beside `vtu_path`, e.g. suffix "_boundary".
TREEMESH_API std::string companion_vtu_path(const std::string& vtu_path, const std::string& suffix);

/// "DIR/OUT.vtu" -> "DIR/OUT.pvd" (any other extension is kept and ".pvd" appended).
TREEMESH_API std::string collection_path_for(const std::string& vtu_path);

/// One block of a collection: its name in ParaView's pipeline browser and its file.
struct CollectionPart {
  std::string name;
  std::string path;  ///< as written; the collection stores the path relative to its directory
};

/// The text of a .pvd collection (above) at `pvd_path` naming `parts`, each as one block.
/// Names and paths are XML-escaped. O(#parts).
TREEMESH_API std::string collection_xml(const std::string& pvd_path,
                                        const std::vector<CollectionPart>& parts);

/// Writes collection_xml(pvd_path, parts) to `path` (which may be a temporary name of an
/// OutputTransaction; pvd_path is where the collection will finally live).
/// @throws IoError when the file cannot be written.
TREEMESH_API void write_collection(const std::string& path, const std::string& pvd_path,
                                   const std::vector<CollectionPart>& parts);

}  // namespace treemesh::io
