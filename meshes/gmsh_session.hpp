#pragma once
// RAII scope for the gmsh API (which keeps process-wide state): initialise quietly on
// construction, finalise on destruction. One session at a time, not thread-safe.
#include <string>

namespace flexmem::meshes {

class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

// gmsh's last error message, for wrapping into flexmem::Error.
std::string gmsh_last_error();

}  // namespace flexmem::meshes
