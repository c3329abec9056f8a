#include "meshes/gmsh_session.hpp"

#include <gmsh.h>

namespace flexmem::meshes {

GmshSession::GmshSession() {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
}

GmshSession::~GmshSession() { gmsh::finalize(); }

std::string gmsh_last_error() {
  std::string error;
  try {
    gmsh::logger::getLastError(error);
  } catch (...) {
    error.clear();
  }
  return error.empty() ? "unknown gmsh error" : error;
}

}  // namespace flexmem::meshes
