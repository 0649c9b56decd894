// ParaView Data collections (.pvd) and the names of the secondary .vtu files (vtk_collection.h).
// The .pvd is plain XML written by hand: VTK has a reader (vtkPVDReader, in ParaView) but no
// writer for it in the modules we link.
#include "treemesh/io/vtk_collection.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "treemesh/core/error.h"

namespace treemesh::io {

namespace fs = std::filesystem;

namespace {

bool has_vtu_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e == ".vtu";
}

std::string without_vtu(const std::string& path) {
  return has_vtu_extension(path) ? path.substr(0, path.size() - 4) : path;
}

std::string xml_escaped(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += static_cast<unsigned char>(c) < 0x20 ? '_' : c;
    }
  }
  return out;
}

/// `file` relative to the directory of `pvd_path` (both as given: relative or absolute).
std::string relative_to_collection(const std::string& file, const std::string& pvd_path) {
  const fs::path dir = fs::path(pvd_path).parent_path();
  const fs::path f(file);
  if (f.parent_path() == dir) return f.filename().string();
  std::error_code ec;
  const fs::path rel = fs::proximate(f, dir.empty() ? fs::path(".") : dir, ec);
  return ec ? f.string() : rel.generic_string();
}

}  // namespace

std::string companion_vtu_path(const std::string& vtu_path, const std::string& suffix) {
  return without_vtu(vtu_path) + suffix + ".vtu";
}

std::string collection_path_for(const std::string& vtu_path) {
  return without_vtu(vtu_path) + ".pvd";
}

std::string collection_xml(const std::string& pvd_path, const std::vector<CollectionPart>& parts) {
  std::string x =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (std::size_t i = 0; i < parts.size(); ++i)
    x += "    <DataSet timestep=\"0\" part=\"" + std::to_string(i) + "\" name=\"" +
         xml_escaped(parts[i].name) + "\" file=\"" +
         xml_escaped(relative_to_collection(parts[i].path, pvd_path)) + "\"/>\n";
  x += "  </Collection>\n</VTKFile>\n";
  return x;
}

void write_collection(const std::string& path, const std::string& pvd_path,
                      const std::vector<CollectionPart>& parts) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError("cannot write " + pvd_path + ": " + std::strerror(errno));
  out << collection_xml(pvd_path, parts);
  out.close();
  if (!out) throw IoError("cannot write " + pvd_path + ": write failed");
}

}  // namespace treemesh::io
