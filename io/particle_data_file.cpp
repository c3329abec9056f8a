#include "io/particle_data_file.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace flexmem::io {
namespace {

[[noreturn]] void fail(const std::string& path, int line, const std::string& why) {
  throw Error(path + ":" + std::to_string(line) + ": " + why);
}

}  // namespace

ParticleData read_particle_data(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open particle data file '" + path + "'");
  ParticleData d;
  std::string line;
  int lineno = 0;
  long n = -1;
  enum class Section { header, atoms, velocities, other } section = Section::header;
  std::vector<char> seen_atom, seen_vel;
  std::getline(in, line);  // title line
  ++lineno;
  while (std::getline(in, line)) {
    ++lineno;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    std::string first;
    if (!(s >> first)) continue;
    if (first == "Atoms" || first == "Velocities" || (std::isalpha(static_cast<unsigned char>(first[0])) && section != Section::header)) {
      if (n < 0) fail(path, lineno, "section '" + first + "' before the 'N atoms' header line");
      section = first == "Atoms" ? Section::atoms : first == "Velocities" ? Section::velocities : Section::other;
      continue;
    }
    if (section == Section::header) {
      std::istringstream h(line);
      double a = 0.0, b = 0.0;
      std::string w1, w2;
      if (line.find("atoms") != std::string::npos) {
        h >> n;
        if (n <= 0) fail(path, lineno, "atom count must be > 0");
        d.position.assign(n, Eigen::Vector3d::Zero());
        d.velocity.assign(n, Eigen::Vector3d::Zero());
        d.angular_velocity.assign(n, Eigen::Vector3d::Zero());
        d.radius.assign(n, 0.0);
        d.density.assign(n, 0.0);
        seen_atom.assign(n, 0);
        seen_vel.assign(n, 0);
      } else if (h >> a >> b >> w1 >> w2 && w1.size() == 3 && w1.substr(1) == "lo") {
        const int axis = w1[0] - 'x';
        if (axis >= 0 && axis < 3) {
          d.box_lo[axis] = a;
          d.box_hi[axis] = b;
        }
      }
      continue;
    }
    if (section == Section::other) continue;
    std::istringstream r(line);
    long id = 0;
    r >> id;
    if (id < 1 || id > n) fail(path, lineno, "atom id " + std::to_string(id) + " outside 1.." + std::to_string(n));
    const long k = id - 1;
    if (section == Section::atoms) {
      int type = 0;
      double diameter = 0.0, density = 0.0;
      Eigen::Vector3d x;
      if (!(r >> type >> diameter >> density >> x[0] >> x[1] >> x[2]))
        fail(path, lineno, "expected 'id type diameter density x y z'");
      if (!(diameter > 0.0) || !std::isfinite(diameter)) fail(path, lineno, "diameter must be finite and > 0");
      if (!(density > 0.0) || !std::isfinite(density)) fail(path, lineno, "density must be finite and > 0");
      if (seen_atom[k]++) fail(path, lineno, "duplicate atom id " + std::to_string(id));
      d.position[k] = x;
      d.radius[k] = 0.5 * diameter;
      d.density[k] = density;
    } else {
      Eigen::Vector3d v, w;
      if (!(r >> v[0] >> v[1] >> v[2] >> w[0] >> w[1] >> w[2]))
        fail(path, lineno, "expected 'id vx vy vz wx wy wz'");
      if (seen_vel[k]++) fail(path, lineno, "duplicate velocity id " + std::to_string(id));
      d.velocity[k] = v;
      d.angular_velocity[k] = w;
    }
  }
  if (n < 0) throw Error(path + ": no 'N atoms' header line");
  for (long k = 0; k < n; ++k)
    if (!seen_atom[k]) throw Error(path + ": atom id " + std::to_string(k + 1) + " missing from 'Atoms'");
  return d;
}

}  // namespace flexmem::io
