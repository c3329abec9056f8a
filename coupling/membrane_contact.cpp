#include "coupling/membrane_contact.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <omp.h>

#include "core/error.hpp"

namespace flexmem::coupling {

MembraneContacts::MembraneContacts(const meshes::SurfaceMesh& mesh, const MembraneContactParams& params,
                                   double max_particle_radius)
    : params_(params), topology_(make_surface_topology(mesh)), triangles_(mesh.triangles) {
  dem::validate(params.law, "particle-membrane contact");
  if (!(params.skin > 0.0) || !std::isfinite(params.skin)) {
    std::ostringstream msg;
    msg << "membrane contact skin = " << params.skin << " m is invalid: it must be > 0";
    throw Error(msg.str());
  }
  if (!(params.surface_offset >= 0.0)) throw Error("membrane surface offset must be >= 0");
  if (params.threads < 0)
    throw Error("membrane contact threads = " + std::to_string(params.threads) + " is invalid: it must be >= 0 (0: OpenMP default)");
  // The bins serve the per-particle lists, which are built with one more skin of reach.
  reach_ = max_particle_radius + params.surface_offset + 2.0 * params.skin;
  rebuild_bins(mesh.nodes);
}

void MembraneContacts::rebuild_bins(const std::vector<Eigen::Vector3d>& nodes) {
  bins_.emplace(nodes, triangles_, std::max(reach_, 1e-12), reach_);
  built_at_ = nodes;
  ++stats_.bin_builds;
}

// Per particle, the triangles it could touch while it and the nodes together move less than the
// skin (Verlet idea): a triangle with a point within touch of the particle now had one within
// touch + (particle + node displacement) when the list was built, so a triangle farther than
// touch + skin then is left out (its true distance: a bounding sphere keeps ~2.5x more). Lists keep
// ascending triangle order, so the contacts are summed in the same order whenever they were built.
void MembraneContacts::update_near_lists(const dem::Particles& p, const std::vector<Eigen::Vector3d>& nodes) {
  bool rebuild = near_.size() != static_cast<std::size_t>(p.size());
  if (!rebuild) {
    double dp = 0.0, dn = 0.0;
    for (int i = 0; i < p.size(); ++i) dp = std::max(dp, (p.position[i] - near_particles_[i]).squaredNorm());
    for (std::size_t k = 0; k < nodes.size(); ++k) dn = std::max(dn, (nodes[k] - near_nodes_[k]).squaredNorm());
    node_drift_ = std::sqrt(dn);
    rebuild = std::sqrt(dp) + node_drift_ > params_.skin;
  }
  if (!rebuild) return;
  node_drift_ = 0.0;
  double moved = 0.0;
  for (std::size_t k = 0; k < nodes.size(); ++k) moved = std::max(moved, (nodes[k] - built_at_[k]).squaredNorm());
  if (std::sqrt(moved) > params_.skin) rebuild_bins(nodes);
  std::vector<Eigen::Vector3d>& centroid = centroid_;
  std::vector<double>& bound = bound_;
  centroid.resize(triangles_.size());
  bound.resize(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    const auto& tri = triangles_[t];
    centroid[t] = (nodes[tri[0]] + nodes[tri[1]] + nodes[tri[2]]) / 3.0;
    bound[t] = std::sqrt(std::max({(nodes[tri[0]] - centroid[t]).squaredNorm(), (nodes[tri[1]] - centroid[t]).squaredNorm(),
                                   (nodes[tri[2]] - centroid[t]).squaredNorm()}));
  }
  near_.resize(p.size());
  near_distance_.resize(p.size());
  for (int i = 0; i < p.size(); ++i) {
    bins_->candidates(p.position[i], scratch_);
    const double reach = p.radius[i] + params_.surface_offset + params_.skin;
    near_[i].clear();
    near_distance_[i].clear();
    const double kept = reach * (1.0 + 1e-9);  // rounding of the distance never drops a triangle within reach
    for (int t : scratch_) {
      const double r = reach + bound[t];
      if ((p.position[i] - centroid[t]).squaredNorm() >= r * r) continue;
      const auto& tri = triangles_[t];
      const ClosestPoint q = closest_point_on_triangle(p.position[i], nodes[tri[0]], nodes[tri[1]], nodes[tri[2]]);
      const double d2 = (p.position[i] - q.point).squaredNorm();
      if (d2 >= kept * kept) continue;
      near_[i].push_back(t);
      near_distance_[i].push_back(std::sqrt(d2));
    }
  }
  near_particles_ = p.position;
  near_nodes_ = nodes;
  ++stats_.list_builds;
}

MembraneContactState MembraneContacts::state() const {
  MembraneContactState s;
  s.bins_built_at = built_at_;
  for (std::size_t i = 0; i < history_.size(); ++i)
    for (const History& h : history_[i]) {
      s.history_particle.push_back(static_cast<int>(i));
      s.history_point.push_back(h.point);
      s.history_shear.push_back(h.shear);
    }
  return s;
}

void MembraneContacts::set_state(const MembraneContactState& s) {
  if (s.bins_built_at.size() != built_at_.size() || s.history_point.size() != s.history_particle.size() ||
      s.history_shear.size() != s.history_particle.size()) {
    throw Error("membrane contact state does not match the membrane mesh (" + std::to_string(s.bins_built_at.size()) +
                " nodes vs " + std::to_string(built_at_.size()) + ")");
  }
  rebuild_bins(s.bins_built_at);
  history_.clear();
  for (std::size_t k = 0; k < s.history_particle.size(); ++k) {
    const int i = s.history_particle[k];
    if (i < 0) throw Error("membrane contact state: negative particle id");
    if (history_.size() <= static_cast<std::size_t>(i)) history_.resize(i + 1);
    history_[i].push_back({s.history_point[k], s.history_shear[k]});
  }
}

int MembraneContacts::apply(dem::Particles& p, fem::ExplicitMembrane& membrane, double dt) {
  const auto& nodes = membrane.positions();
  if (history_.size() < static_cast<std::size_t>(p.size())) history_.resize(p.size());
  update_near_lists(p, nodes);

  // A listed triangle whose bounding sphere (from the list build, grown by the nodes' drift since:
  // the centroid moves <= drift, the radius grows <= 2 drift) the particle cannot reach is skipped.
  // Safe for the edge/vertex counting: a triangle sharing a reachable node always passes.
  const double grow = 3.0 * node_drift_;
  const auto& node_velocity = membrane.velocities();
  const auto& node_mass = membrane.masses();
  auto& reactions = membrane.external_force();
  particle_contacts_.assign(p.size(), 0);
  node_weight_.assign(nodes.size(), 0.0);
  const int n = p.size();
  // Particles in parallel (each owns its force, torque and springs); the node reactions are
  // kept per thread and added after, in particle order: the same bits on any thread count.
  const int nt = n >= 256 ? (params_.threads > 0 ? params_.threads : std::max(1, omp_get_max_threads())) : 1;
  if (static_cast<int>(work_.size()) < nt) work_.resize(nt);
#pragma omp parallel num_threads(nt) if (nt > 1)
  {
    Work& w = work_[nt > 1 ? omp_get_thread_num() : 0];
    w.reactions.clear();
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      if (near_[i].empty() && history_[i].empty()) continue;
      std::vector<int>& candidates = w.candidates;
      candidates.clear();
      const double touch = p.radius[i] + params_.surface_offset;
      // A triangle is now at least its distance at the list build less the particle's and the nodes'
      // displacements since: one farther than touch then cannot be touched now.
      const double moved = (p.position[i] - near_particles_[i]).norm() + node_drift_;
      const double out_of_reach = touch * (1.0 + 1e-9) + moved;  // the margin covers the distances' rounding
      const std::vector<int>& listed = near_[i];
      const std::vector<double>& listed_distance = near_distance_[i];
      for (std::size_t k = 0; k < listed.size(); ++k) {
        if (listed_distance[k] >= out_of_reach) continue;
        const int t = listed[k];
        const double r = touch + bound_[t] + grow;
        if ((p.position[i] - centroid_[t]).squaredNorm() < r * r) candidates.push_back(t);
      }
      if (candidates.empty() && history_[i].empty()) continue;
      std::vector<SphereTriangleContact>& contacts = w.contacts;
      sphere_triangle_contacts(p.position[i], p.radius[i], params_.surface_offset, nodes, triangles_, topology_, candidates,
                               contacts, w.contact_scratch);
      std::vector<History>& next = w.next_history;  // reused: no allocation per particle and step
      next.clear();
      // The particle's contacts in batches: inputs gathered per contact, the law on all lanes at
      // once, then each contact's force added in contact order, as one call per contact would.
      MembraneContactBatch& B = w.batch;
      for (std::size_t start = 0; start < contacts.size(); start += MembraneContactBatch::capacity) {
        const std::size_t end = std::min(contacts.size(), start + MembraneContactBatch::capacity);
        B.size = static_cast<int>(end - start);
        for (std::size_t q = start; q < end; ++q) {
          const SphereTriangleContact& c = contacts[q];
          const int k = static_cast<int>(q - start);
          const auto& tri = triangles_[c.triangle];
          Eigen::Vector3d surface_velocity = Eigen::Vector3d::Zero();
          double surface_mass = 0.0;
          for (int a = 0; a < 3; ++a) {
            surface_velocity += c.barycentric[a] * node_velocity[tri[a]];
            surface_mass += c.barycentric[a] * node_mass[tri[a]];
          }
          // Inherit the nearest old spring within one radius, turned into the new tangent plane.
          Eigen::Vector3d shear = Eigen::Vector3d::Zero();
          double nearest = p.radius[i] * p.radius[i];
          const History* inherited = nullptr;
          for (const History& h : history_[i]) {
            const double d2 = (h.point - c.point).squaredNorm();
            if (d2 < nearest) {
              nearest = d2;
              inherited = &h;
            }
          }
          if (inherited) {
            const Eigen::Vector3d tangential = inherited->shear - inherited->shear.dot(c.normal) * c.normal;
            const double norm = tangential.norm();
            if (norm > 0.0) shear = tangential * (inherited->shear.norm() / norm);
          }
          const Eigen::Vector3d dv = p.velocity[i] - surface_velocity;
          const Eigen::Vector3d spin = p.radius[i] * p.angular_velocity[i];
          B.particle_mass[k] = p.mass[i];
          B.surface_mass[k] = surface_mass;
          B.nx[k] = c.normal[0], B.ny[k] = c.normal[1], B.nz[k] = c.normal[2];
          B.overlap[k] = c.overlap;
          B.dvx[k] = dv[0], B.dvy[k] = dv[1], B.dvz[k] = dv[2];
          B.spx[k] = spin[0], B.spy[k] = spin[1], B.spz[k] = spin[2];
          B.sx[k] = shear[0], B.sy[k] = shear[1], B.sz[k] = shear[2];
        }
        membrane_contact_batch(B, params_.law, dt);
        for (std::size_t q = start; q < end; ++q) {
          const SphereTriangleContact& c = contacts[q];
          const int k = static_cast<int>(q - start);
          double* fi = p.force[i].data();
          double* ti = p.torque[i].data();
          const double ri = p.radius[i];
          const double f[3] = {B.fx[k], B.fy[k], B.fz[k]}, arm[3] = {B.ax[k], B.ay[k], B.az[k]};
          for (int a = 0; a < 3; ++a) {
            fi[a] += f[a];
            ti[a] -= ri * arm[a];
          }
          dem::ParticleDashpot dashpot;
          if (record_dashpots_) {  // a sliding or frictionless contact keeps its tangential force
            dashpot = {i, {c.normal[0], c.normal[1], c.normal[2]}, B.cn[k], B.slid[k] != 0.0 ? 0.0 : B.ct[k]};
          }
          w.reactions.push_back({c.triangle, {f[0], f[1], f[2]}, c.barycentric, B.fn[k], dashpot});
          ++particle_contacts_[i];
          next.push_back({c.point, Eigen::Vector3d(B.sx[k], B.sy[k], B.sz[k])});
        }
      }
      history_[i].swap(next);
    }
  }
  stats_.contacts = 0;
  stats_.normal_force_sum = 0.0;
  dashpots_.clear();
  dashpot_nodes_.clear();
  for (int t = 0; t < nt; ++t)  // threads hold consecutive particle ranges: particle order
    for (const Reaction& r : work_[t].reactions) {
      if (record_dashpots_ && (r.dashpot.cn != 0.0 || r.dashpot.ct != 0.0)) {
        dashpots_.push_back(r.dashpot);
        dashpot_nodes_.push_back({r.triangle, r.barycentric});
      }
      const auto& tri = triangles_[r.triangle];
      for (int k = 0; k < 3; ++k) {
        double* node = reactions[tri[k]].data();
        for (int a = 0; a < 3; ++a) node[a] += -r.barycentric[k] * r.force[a];  // node_reactions: -w_k F
        node_weight_[tri[k]] += r.barycentric[k] * r.barycentric[k];  // the spring seen by the node: w^2 k
      }
      ++stats_.contacts;
      stats_.normal_force_sum += r.normal_force;
    }
  return stats_.contacts;
}

}  // namespace flexmem::coupling
