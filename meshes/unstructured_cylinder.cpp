#include "meshes/unstructured_cylinder.hpp"

#include <gmsh.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "meshes/cylinder_geo.hpp"
#include "core/error.hpp"
#include "meshes/gmsh_model.hpp"
#include "meshes/gmsh_session.hpp"

namespace flexmem::meshes {

UnstructuredCylinder make_unstructured_cylinder(const CylinderSpec& spec) {
  validate(spec);
  UnstructuredCylinder out;
  out.radius = spec.radius;
  out.height = spec.height;
  out.extension = spec.extension;
  out.element_size = spec.element_size ? *spec.element_size : 2.0 * requested_ball_radius(spec);
  if (out.element_size > spec.height) {
    std::ostringstream msg;
    msg << "element-size = " << out.element_size << " m exceeds height = " << spec.height << " m";
    throw Error(msg.str());
  }

  // gmsh 4.8 reads parameters from the .geo text itself: prepend them to a temporary copy.
  std::ostringstream geo;
  geo.precision(17);
  geo << "R = " << out.radius << ";\nH = " << out.height << ";\nE = " << out.extension
      << ";\nh = " << out.element_size << ";\n"
      << cylinder_geo_source();
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() /
                        ("flexmem-cylinder-" + std::to_string(std::random_device{}()) + ".geo");
  {
    std::ofstream stream(file);
    if (!stream) throw Error("cannot write the temporary gmsh file " + file.string());
    stream << geo.str();
  }
  try {
    GmshSession session;
    gmsh::open(file.string());
    gmsh::model::mesh::generate(2);
    out.mesh = surface_mesh_from_gmsh_model("unstructured cylinder");
  } catch (const Error&) {
    fs::remove(file);
    throw;
  } catch (...) {
    fs::remove(file);
    throw Error("gmsh failed to mesh the cylinder: " + gmsh_last_error());
  }
  fs::remove(file);
  return out;
}

}  // namespace flexmem::meshes
