#pragma once
// Contact between DEM spheres and the FEM membrane: the same linear law with Coulomb
// friction and viscous damping as particle-particle contacts (dem/contact_linear), on
// sphere-triangle contacts (coupling/sphere_triangle_contact), the membrane surface offset
// by t/2 towards the specimen. Forces go to the triangle nodes by barycentric weights,
// equal and opposite to those on the sphere, so momentum is conserved exactly.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "coupling/membrane_contact_batch.hpp"
#include "coupling/sphere_triangle_contact.hpp"
#include "coupling/triangle_bins.hpp"
#include "dem/contact_linear.hpp"
#include "dem/force_contributors.hpp"
#include "dem/particles.hpp"
#include "fem/explicit_membrane.hpp"

namespace flexmem::coupling {

struct MembraneContactParams {
  dem::LinearContactParams law;  // kn, kt, mu, damping (per contact)
  double surface_offset = 0.0;   // m, half the membrane thickness
  double skin = 0.0;             // m, > 0: particles plus nodes may move this far before the candidate lists are rebuilt
  int threads = 0;               // OpenMP threads for the contacts; 0 = omp_get_max_threads()
};

// The evolving part (shear springs and the positions the bins were built at), for checkpoints.
struct MembraneContactState {
  std::vector<Eigen::Vector3d> bins_built_at;
  std::vector<int> history_particle;  // one entry per spring
  std::vector<Eigen::Vector3d> history_point, history_shear;
};

class MembraneContacts {
 public:
  // `max_particle_radius` bounds every sphere that will be tested (m).
  MembraneContacts(const meshes::SurfaceMesh& mesh, const MembraneContactParams& params, double max_particle_radius);

  // Adds contact forces and torques to particles.force / torque and the reactions to
  // membrane.external_force(); updates the shear histories. Call once per step, after the
  // drift of both. Returns the number of contacts.
  int apply(dem::Particles& particles, fem::ExplicitMembrane& membrane, double dt);

  struct Stats {
    int contacts = 0;
    double normal_force_sum = 0.0;  // N
    int bin_builds = 0;
    int list_builds = 0;  // per-particle candidate lists
  };
  const Stats& stats() const { return stats_; }
  const MembraneContactParams& params() const { return params_; }
  // Of the last apply(): contacts per particle, and per node the sum of squared barycentric
  // weights (its share of the contact springs), for the time-step estimate.
  const std::vector<int>& particle_contacts() const { return particle_contacts_; }
  const std::vector<double>& node_contact_weight() const { return node_weight_; }

  // Implicit dashpots (dem/system_dashpots.cpp): with recording on, apply() keeps every damped
  // contact in particle order; correct_dashpots (coupling/membrane_contact_dashpots.cpp) then
  // takes the particles' velocity change of the engine's sweep, solves the nodes' own, and adds
  // -C dv to the particles, to the nodes' forces (membrane.force()) and to `reactions`.
  void set_record_dashpots(bool on) { record_dashpots_ = on; }
  const std::vector<dem::ParticleDashpot>& dashpots() const { return dashpots_; }
  void correct_dashpots(double h, const std::vector<double>& particle_dv, dem::Particles& particles,
                        fem::ExplicitMembrane& membrane, std::vector<Eigen::Vector3d>& reactions);

  MembraneContactState state() const;
  void set_state(const MembraneContactState& state);  // rebuilds the bins where they were built

 private:
  void rebuild_bins(const std::vector<Eigen::Vector3d>& nodes);

  MembraneContactParams params_;
  double reach_ = 0.0;
  SurfaceTopology topology_;
  std::vector<std::array<int, 3>> triangles_;
  std::optional<TriangleBins> bins_;
  std::vector<Eigen::Vector3d> built_at_;
  // Shear history per particle: contact points and springs of the last step, matched to
  // the new contacts by proximity so a sphere rolling over an edge keeps its spring.
  struct History {
    Eigen::Vector3d point, shear;
  };
  std::vector<std::vector<History>> history_;
  struct Reaction {  // one contact's reactions on its triangle's nodes: -w_k force on node k
    int triangle;
    double force[3];  // N, on the sphere
    Eigen::Vector3d barycentric;
    double normal_force;
    dem::ParticleDashpot dashpot;  // filled while recording
  };
  struct Work {  // per thread scratch of apply()
    std::vector<int> candidates;
    std::vector<History> next_history;
    std::vector<Reaction> reactions;
    std::vector<SphereTriangleContact> contacts;
    SphereTriangleScratch contact_scratch;
    MembraneContactBatch batch;
  };
  std::vector<Work> work_;
  Stats stats_;
  void update_near_lists(const dem::Particles& p, const std::vector<Eigen::Vector3d>& nodes);
  std::vector<std::vector<int>> near_;      // per particle: triangles it may touch (ascending)
  std::vector<std::vector<double>> near_distance_;  // m, and each one's distance from it at the list build
  std::vector<Eigen::Vector3d> near_particles_, near_nodes_;  // positions the lists were built at
  std::vector<int> scratch_;
  std::vector<int> particle_contacts_;
  std::vector<double> node_weight_;
  std::vector<Eigen::Vector3d> centroid_;  // per triangle, at the list build
  std::vector<double> bound_;              // m, centroid-to-vertex radius at the list build
  double node_drift_ = 0.0;                // m, largest node displacement since the list build
  bool record_dashpots_ = false;
  std::vector<dem::ParticleDashpot> dashpots_;  // recorded: the particle side, in particle order
  struct DashpotNodes {
    int triangle;
    Eigen::Vector3d barycentric;
  };
  std::vector<DashpotNodes> dashpot_nodes_;  // and each one's triangle
  std::vector<Eigen::Vector3d> node_diag_, node_dv_;  // scratch of correct_dashpots: zero between calls
  std::vector<unsigned char> node_linked_;             // and which nodes this call's dashpots reach
  std::vector<int> linked_nodes_;
};

}  // namespace flexmem::coupling
