#include "meshes/msh_io.hpp"

#include <gmsh.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "meshes/gmsh_model.hpp"
#include "meshes/gmsh_session.hpp"

namespace flexmem::meshes {

void write_msh(const SurfaceMesh& mesh, const std::string& path) {
  check_mesh(mesh, "write_msh");
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) throw Error("cannot write '" + path + "': folder '" + dir.string() + "' does not exist");
  const fs::path temporary = dir / ("." + target.filename().string() + ".tmp.msh");
  {
    std::ofstream probe(temporary);
    if (!probe) throw Error("cannot write '" + path + "': folder '" + dir.string() + "' is not writable");
  }
  try {
    GmshSession session;
    surface_mesh_to_gmsh_model(mesh);
    gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
    gmsh::option::setNumber("Mesh.Binary", 0);
    gmsh::write(temporary.string());
  } catch (const Error&) {
    fs::remove(temporary);
    throw;
  } catch (...) {
    fs::remove(temporary);
    throw Error("cannot write '" + path + "': gmsh failed (" + gmsh_last_error() + ")");
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary);
    throw Error("cannot write '" + path + "': " + ec.message());
  }
}

SurfaceMesh read_msh(const std::string& path) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path)) throw Error("cannot read mesh '" + path + "': no such file");
  if (!std::ifstream(path)) throw Error("cannot read mesh '" + path + "': permission denied");
  GmshSession session;
  try {
    gmsh::open(path);
  } catch (...) {
    throw Error("cannot read mesh '" + path + "': " + gmsh_last_error());
  }
  return surface_mesh_from_gmsh_model("mesh '" + path + "'");
}

}  // namespace flexmem::meshes
