#include "verification/output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/xdmf_writer.hpp"

namespace flexmem::verification {
namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

void write_result_h5(const std::filesystem::path& path, const VerificationCase& c, const VerificationResult& r) {
  const auto n = static_cast<std::uint64_t>(r.nodes), m = static_cast<std::uint64_t>(r.mesh.triangles.size());
  std::vector<double> nodes(3 * n), disp(3 * n), deformed(3 * n), ur(n);
  double umax = 0.0;
  for (const auto& u : r.displacements) umax = std::max(umax, u.norm());
  // Displacements are micrometres on a 25 mm cylinder: the second grid is scaled to be visible.
  const double scale = umax > 0.0 ? 0.05 * r.geometry.node_radius / umax : 1.0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& x = r.mesh.nodes[i];
    const Eigen::Vector3d& u = r.displacements[i];
    for (int k = 0; k < 3; ++k) {
      nodes[3 * i + k] = x(k);
      disp[3 * i + k] = u(k);
      deformed[3 * i + k] = x(k) + scale * u(k);
    }
    ur[i] = (x.x() * u.x() + x.y() * u.y()) / std::hypot(x.x(), x.y());
  }
  std::vector<std::int64_t> tris(3 * m);
  for (std::uint64_t t = 0; t < m; ++t)
    for (int k = 0; k < 3; ++k) tris[3 * t + k] = r.mesh.triangles[t][k];
  io::write_h5_atomically(path, [&](io::H5File& f) {
    f.write("mesh/nodes", nodes, {n, 3});
    f.write("mesh/triangles", tris, {m, 3});
    f.write("mesh/deformed_nodes_scaled", deformed, {n, 3});
    f.write_attribute("mesh/deformed_nodes_scaled", "scale", scale);
    f.write("fields/displacement", disp, {n, 3});
    f.write("fields/radial_displacement", ur, {n});
    std::vector<double> prof;
    for (std::size_t k = 0; k < r.profile.z.size(); ++k) {
      prof.push_back(r.profile.z[k]);
      prof.push_back(r.profile.u_r[k]);
      prof.push_back(r.profile.u_z[k]);
    }
    f.write("profile/z_ur_uz", prof, {static_cast<std::uint64_t>(r.profile.z.size()), 3});
    f.write_attribute("/", "load", to_string(c.load));
    f.write_attribute("/", "model", to_string(c.model));
    f.write_attribute("/", "numeric", r.numeric);
    f.write_attribute("/", "analytic", r.analytic);
    f.write_attribute("/", "rel_error", r.rel_error);
    f.write_attribute("/", "youngs", c.youngs);
    f.write_attribute("/", "poisson", c.poisson);
    f.write_attribute("/", "thickness", c.thickness);
  });
}

}  // namespace

std::string summary_json(const VerificationCase& c, const VerificationResult& r) {
  std::ostringstream j;
  j << "{\n  \"load\": \"" << to_string(c.load) << "\",\n  \"model\": \"" << to_string(c.model) << "\",\n"
    << "  \"ratio\": " << number(c.cylinder.radius / meshes::requested_ball_radius(c.cylinder)) << ",\n"
    << "  \"actual_ratio\": " << number(r.actual_ratio) << ",\n  \"nodes\": " << r.nodes << ",\n"
    << "  \"numeric\": " << number(r.numeric) << ",\n  \"analytic\": " << number(r.analytic) << ",\n"
    << "  \"rel_error\": " << number(r.rel_error) << ",\n  \"analytic_nominal\": " << number(r.analytic_nominal)
    << ",\n  \"rel_error_nominal\": " << number(r.rel_error_nominal) << ",\n  \"seconds\": " << number(r.seconds);
  j << ",\n  \"bond_length\": \"" << to_string(c.bond_length) << "\",\n  \"end_bond_factor\": "
    << number(c.end_bond_factor) << ",\n  \"restraint\": \"" << to_string(r.restraint) << "\",\n  \"mesh\": " << json_string(c.mesh_file.empty() ? "hex" : c.mesh_file);
  j << ",\n  \"parameters\": {\"radius\": " << number(c.cylinder.radius) << ", \"height\": " << number(c.cylinder.height)
    << ", \"youngs\": " << number(c.youngs) << ", \"poisson\": " << number(c.poisson) << ", \"thickness\": "
    << number(c.thickness) << ", \"force\": " << number(c.force) << ", \"pressure\": " << number(c.pressure) << "}";
  for (const auto& [key, value] : r.extras) j << ",\n  \"" << key << "\": " << number(value);
  j << "\n}\n";
  return j.str();
}

std::string profile_csv(const VerificationResult& r) {
  std::ostringstream s;
  s << "z_m,u_r_m,u_z_m\n";
  for (std::size_t k = 0; k < r.profile.z.size(); ++k)
    s << number(r.profile.z[k]) << "," << number(r.profile.u_r[k]) << "," << number(r.profile.u_z[k]) << "\n";
  return s.str();
}

void write_verification_outputs(const std::filesystem::path& dir, const VerificationCase& c,
                                const VerificationResult& r) {
  io::ensure_writable_directory(dir);
  write_result_h5(dir / "result.h5", c, r);
  io::XdmfMembraneFields x;
  x.h5_file = "result.h5";
  x.nodes = r.nodes;
  x.triangles = static_cast<long long>(r.mesh.triangles.size());
  x.deformed_dataset = "/mesh/deformed_nodes_scaled";
  x.node_fields = {{"/fields/displacement", 3}, {"/fields/radial_displacement", 1}};
  io::write_file_atomically(dir / "result.xdmf", io::membrane_xdmf(x));
  io::write_file_atomically(dir / "profile.csv", profile_csv(r));
  io::write_file_atomically(dir / "summary.json", summary_json(c, r));  // last: its presence means the run is complete
}

}  // namespace flexmem::verification
