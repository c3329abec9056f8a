#pragma once
// DemSystem: owns particles, materials, contact table, bonds, walls and contact history,
// and advances them with velocity Verlet (translation and rotation).
//
// One step(dt):
//   1. v += dt/2 F/m, w += dt/2 T/I (free dofs), fixed dofs take their prescribed velocity;
//      x += dt v; walls move (prescribed velocity or servo speed of the previous step)
//   2. neighbour list rebuilt if some particle moved more than skin/2 since the last build
//      (less the radius growth since then, radii_changed)
//      (bodies searched by material: neighbour_grid.hpp; bonds are streamed, never searched);
//      the pairs with a body of a bonded lattice (the ball membrane) go to a list of their own
//      (system_lattice.cpp), the bulk list keeps the other bodies' pairs
//   3. F, T = pair contacts (bulk list, then lattice pairs), walls, gravity, external_force/torque,
//      bonds, then the force contributors in their order (see add_force_contributor)
//   3b. with DemConfig::implicit_dashpots, the dashpot forces corrected (system_dashpots.cpp)
//   4. local damping (kept in F, T); v += dt/2 F/m, w += dt/2 T/I; wall loads measured; servo speeds updated
// Forces are reduced in a fixed order: every particle sums its pair and bond forces in
// ascending pair / lattice entry / bond order whatever the split of the work, so the same case gives bitwise
// identical trajectories on any thread count (systems under 2048 particles run on one thread).
// Throws flexmem::Error on a non-finite position (naming the particle and the step; the
// state is left as computed) and on dt above the critical estimate.
// Changing radius, mass, material, a wall normal/axis or adding particles through the
// accessors needs invalidate_neighbours() (the add_* calls do it themselves); radii and masses
// alone, radii_changed().
//
// Sources: system_setup.cpp (constructors, materials, contact table, particles, bonds, walls),
// system_neighbours.cpp (bond exclusions, list build, critical step estimate),
// system_forces.cpp (pair rows, wall contacts, bonds, force contributors, evaluate),
// system_lattice.cpp (the lattice bodies' pair list: split from the search, evaluated by rows),
// system_step.cpp (velocity Verlet first half, step, run), system_dashpots.cpp (implicit
// dashpots), system_measures.cpp (contacts,
// bonds, energies, momenta), system_state.cpp (get_state, put_state); system_kernels.hpp
// holds the inline kick and reduction blocks they share.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "dem/state.hpp"
#include "dem/contact_bond.hpp"
#include "dem/contact_linear.hpp"
#include "dem/energy.hpp"
#include "dem/force_contributors.hpp"
#include "dem/material.hpp"
#include "dem/neighbour_grid.hpp"
#include "dem/particles.hpp"
#include "dem/step_timing.hpp"
#include "dem/time_step.hpp"
#include "dem/walls.hpp"

namespace flexmem::dem {

// A touching particle-particle contact, for measurements (fabric Eq. 32, force PDFs).
struct ContactView {
  int i = 0, j = 0;              // i < j
  Eigen::Vector3d normal;        // unit, from j to i
  Eigen::Vector3d branch;        // m, x_i - x_j
  double overlap = 0.0;          // m
  double normal_force = 0.0;     // N, elastic + viscous, compression > 0 (at the last force evaluation state)
  Eigen::Vector3d shear_force;   // N, on i
};

// A bond's current forces, for measurements.
struct BondView {
  int bond = 0, i = 0, j = 0;
  double length = 0.0;           // m
  double normal_force = 0.0;     // N, tension > 0 (elastic part)
  Eigen::Vector3d shear_force;   // N, on i (elastic part)
  bool broken = false;
};

class DemSystem {
 public:
  explicit DemSystem(const DemConfig& config = {});
  explicit DemSystem(const DemState& state);
  // Movable (force contributors follow the move); not copyable: a copy would share them.
  DemSystem(DemSystem&&) = default;
  DemSystem& operator=(DemSystem&&) = default;
  DemSystem(const DemSystem&) = delete;
  DemSystem& operator=(const DemSystem&) = delete;

  // ---- set-up (any of these invalidates the neighbour list; history is kept)
  int add_material(const Material& m);                  // validated; returns its id
  void set_contact(int material_a, int material_b, const LinearContactParams& p);  // validated, symmetric
  // The two materials never interact: no list entry, no wall contact, nothing in the step estimate.
  void set_no_contact(int material_a, int material_b);
  bool interacts(int material_a, int material_b) const { return table_set_[material_a * table_size_ + material_b] != no_contact; }
  // Solid sphere of the material's density (scaled): m = 4/3 pi r^3 rho s, I = 0.4 m r^2.
  int add_particle(const Vec3& position, double radius, int material,
                   const Vec3& velocity = Vec3::Zero(), const Vec3& angular_velocity = Vec3::Zero());
  int add_bond_params(const BondParams& p);             // validated; returns its id
  // One bond per edge, rest length = current distance; bonded pairs get no contact.
  void add_bonds(std::span<const std::array<int, 2>> edges, int bond_params);
  int add_plane_wall(const PlaneWall& w);               // validated; returns plane id
  int add_cylinder_wall(const CylinderWall& w);         // validated; returns cylinder id
  // Call after moving particles or changing radii/masses/materials through particles().
  void invalidate_neighbours() { list_valid_ = false; }
  // Call after changing radii and masses (not positions) through particles(), as a growing
  // specimen does: the list is kept while the largest radius growth plus the largest
  // displacement since its build stays below skin / 2 (no pair or wall it lacks can touch), and
  // the constants that depend on the masses (dashpots, the step estimate) are refreshed.
  void radii_changed();

  // ---- force contributors (force_contributors.hpp)
  // Called at every force evaluation after pair contacts, walls, gravity, external loads and
  // bonds, before damping and the velocity update; each may add to p.force / p.torque.
  // Order: ascending `order`, then registration order. A name already registered throws
  // flexmem::Error naming it. The contributor stays while the returned registration lives;
  // a change takes effect at the next force evaluation (the half kick that follows uses the
  // last one). Registrations follow a moved DemSystem and turn inert when it is destroyed
  // or assigned over.
  // With none registered and no bonds, damping and the second half kick stay fused into the
  // force sweep. `stiffness` (optional) puts the contributor's stiffness into critical_time_step();
  // it counts from the registration on, a removed one until the next neighbour-list build.
  // `dashpots` (optional) puts the contributor's dashpots into the implicit correction.
  [[nodiscard]] ForceRegistration add_force_contributor(std::string name, ForceContributor contributor, int order = 0,
                                                        ContributorStiffness stiffness = {},
                                                        ContributorDashpots dashpots = {});
  std::vector<std::string> force_contributor_names() const;  // in call order

  // ---- access
  Particles& particles() { return p_; }
  const Particles& particles() const { return p_; }
  PlaneWall& plane_wall(int k) { return planes_.at(k); }
  CylinderWall& cylinder_wall(int k) { return cylinders_.at(k); }
  int plane_wall_count() const { return static_cast<int>(planes_.size()); }
  int cylinder_wall_count() const { return static_cast<int>(cylinders_.size()); }
  const std::vector<Bond>& bonds() const { return bonds_; }
  const Material& material(int k) const { return materials_.at(k); }
  const DemConfig& config() const { return config_; }
  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  int threads() const;
  // OpenMP threads from now on (0 = omp_get_max_threads()); results do not depend on it.
  void set_threads(int threads);
  // Dashpots read at the half-step velocity (false) or corrected towards the end-of-step
  // velocity by one Jacobi sweep (true, system_dashpots.cpp); from the next step on.
  void set_implicit_dashpots(bool on) { config_.implicit_dashpots = on; }

  // ---- time stepping
  // Critical time step estimate (time_step.hpp) over bonds and all pairs and wall
  // contacts within the skin and the force contributors' stiffness; +inf when nothing can
  // touch. Builds the list if needed.
  double critical_time_step();
  void step(double dt);
  void run(std::int64_t steps, double dt);
  // Where the steps' wall time went since the last reset (step_timing.hpp; results do not depend on it).
  StepTiming step_timing() const;
  void reset_step_timing();
  // Evaluate F, T at the current state without advancing or updating shear history.
  void compute_forces();

  // ---- measurements (of the state after the last step)
  WallLoad plane_wall_load(int k) const { return plane_loads_.at(k); }
  WallLoad cylinder_wall_load(int k) const { return cylinder_loads_.at(k); }
  std::vector<ContactView> contacts() const;             // touching particle-particle pairs
  int pair_contact_count() const;                        // touching pairs, walls excluded
  int wall_contact_count() const;
  std::vector<BondView> bond_views() const;
  EnergyBook energy() const;                             // stored parts evaluated now
  double kinetic_energy() const;                         // translation + rotation, J
  Eigen::Vector3d linear_momentum() const;
  Eigen::Vector3d angular_momentum() const;              // about the origin
  int neighbour_builds() const { return builds_; }
  int neighbour_pairs() const { return list_.pairs() + lattice_.rows.pairs(); }
  int lattice_pairs() const { return lattice_.rows.pairs(); }  // of them, pairs with a lattice body
  // Every candidate pair (i < j, within r_i + r_j + skin at the last build) of both lists, sorted.
  std::vector<std::array<int, 2>> candidate_pairs() const;

  // ---- checkpoint
  DemState get_state() const;
  void put_state(const DemState& s);

 private:
  struct Sums {  // per reduction block, summed in block order
    double viscous = 0.0, friction = 0.0, local = 0.0, gravity = 0.0, external = 0.0, walls = 0.0;
    int bad = 2147483647;  // first particle with a non-finite state
  };
  int working_threads() const;
  void build_list_from(const std::vector<Vec3>& reference);
  void refresh_mass_constants();  // per body and per entry: what the masses set, with the list as it is
  void rebuild_exclusions();
  std::vector<int> used_materials() const;
  double estimate_critical_time_step() const;
  void check_time_step(double dt) const;
  const LinearContactParams& contact_params(int a, int b) const;
  // `clock` (inside step) times the phases into timing_.
  template <bool Track> void evaluate(double dt, bool update, bool zeroed, bool fuse_kick, PhaseClock* clock = nullptr);
  // A damped link of this evaluation, for the implicit dashpots (system_dashpots.cpp).
  struct DashpotLink {
    int i, j, wall;  // j = -1 for a wall contact (wall: plane ids, then cylinders), else wall = -1
    double n[3];     // unit, from j (or the wall) to i
    double cn, ct;   // N s/m; ct = 0 for a sliding or frictionless contact
  };
  struct Ghost {  // a pair force on a particle owned by another thread
    int j;
    double f[3], a[3];
  };
  template <bool Track>
  void pair_rows(int block, double dt, bool update, int owned_end, std::vector<Ghost>& ghosts,
                 std::vector<Ghost>& own_late, Sums& s, LinearContactBatch& batch, std::vector<DashpotLink>* links);
  void mark_deferred(int threads);
  template <bool Track>
  void wall_contact(int i, int wall, int mat, const Vec3& nrm, double dist, const Vec3& vw, double dt, bool update,
                    Vec3& shear, double* f, double* t, WallLoad& load, Sums& s, std::vector<DashpotLink>* links);
  template <bool Track>
  void particle_loads(int i, double dt, bool update, WallLoad* loads, Sums& s, std::vector<DashpotLink>* links);
  void refresh_wall_stresses();  // stress = normal force / area of every wall load
  template <bool Track> void finish_particle(int i, double dt, Sums& s);
  void bond_forces(double dt, bool update);
  void correct_dashpots(double dt);  // config_.implicit_dashpots (system_dashpots.cpp)
  // Bodies of a bonded lattice: every body of their material has a bond (the ball membrane).
  std::vector<unsigned char> lattice_bodies() const;
  void split_lattice_pairs(NeighbourList& all, std::vector<Vec3>& shear);
  Vec3* pair_shear(int i, int j);  // the history of pair (i < j) in either list, or null
  template <bool Track> void lattice_contacts(double dt, bool update);
  // Every candidate pair (i < j) with its coefficients and shear: the bulk list, then the lattice's.
  template <class F> void for_each_pair(F&& f) const {
    for (int i = 0; i + 1 < static_cast<int>(list_.row_start.size()); ++i)
      for (int q = list_.row_start[i]; q < list_.row_start[i + 1]; ++q) f(i, list_.partner[q], coeffs_[q], shear_[q]);
    for (int j = 0; j + 1 < static_cast<int>(lattice_.rows.row_start.size()); ++j)
      for (int q = lattice_.rows.row_start[j]; q < lattice_.rows.row_start[j + 1]; ++q)
        f(lattice_.rows.partner[q], j, lattice_.coeffs[q], lattice_.shear[q]);
  }
  void build_bond_stream();
  template <bool Track> void first_half(int block, double dt, bool zero, double& dmax, int& bad);
  void accumulate(const std::vector<Sums>& sums);

  DemConfig config_;
  Particles p_;
  std::vector<Material> materials_;
  int table_size_ = 0;
  std::vector<LinearContactParams> table_;
  std::vector<unsigned char> table_set_;  // 0 unset, 1 set, no_contact
  static constexpr unsigned char no_contact = 2;
  std::vector<BondParams> bond_params_;
  std::vector<Bond> bonds_;
  PairExclusions exclusions_;
  std::vector<PlaneWall> planes_;
  std::vector<CylinderWall> cylinders_;
  std::vector<WallLoad> plane_loads_, cylinder_loads_;
  std::shared_ptr<ForceContributors> contributors_;  // created by the first registration
  bool has_contributors() const { return contributors_ && !contributors_->empty(); }

  // neighbour list and per-entry data
  NeighbourList list_;
  std::vector<LinearContactCoeffs> coeffs_;
  std::vector<Vec3> shear_;                  // per list entry
  std::vector<Vec3> reference_;              // positions at the last build
  std::vector<double> inv_mass_, inv_inertia_, gravity_mass_;  // refreshed at each build
  std::vector<double> radius_built_;          // radii at the last build
  double growth_ = 0.0;                       // m, the largest radius growth since the last build
  bool any_local_damping_ = false;
  double skin_ = 0.0;
  bool list_valid_ = false;
  int builds_ = 0;
  double dt_critical_ = 0.0;
  StepTiming timing_;  // contributors' share kept by contributors_

  // Pairs with a lattice body (system_lattice.cpp). Row j holds the pair's higher id, its
  // partners the lower ids ascending: a membrane ball's row lists the spheres it may touch.
  struct LatticePairs {
    NeighbourList rows;
    std::vector<LinearContactCoeffs> coeffs;
    std::vector<Vec3> shear;
    std::vector<int> body_row, body_entry;  // threads: per body its entries ascending, ~q where it is the row body
    std::vector<int> touched;               // bodies with entries
    std::vector<Vec3> force, arm;           // threads: per entry
    std::vector<double> viscous, friction;
    std::vector<unsigned char> active;      // threads: per entry, 1 = in contact this evaluation
    std::vector<DashpotLink> link;          // threads, recording dashpots: per entry (cn = ct = 0: none)
  };
  LatticePairs lattice_;

  // wall contact history: per wall, dense per particle; touch bits per particle
  std::vector<std::vector<Vec3>> wall_shear_;
  std::vector<std::uint32_t> wall_touch_;
  std::vector<std::uint32_t> wall_candidates_;  // walls within r + skin at the last build
  std::vector<double> plane_built_, cylinder_built_;  // plane offsets n.p and cylinder radii then

  // bonds streamed (system_forces.cpp): dashpots per bond, bonds per particle, scratch (threads)
  struct BondDashpots {
    double cn, cs;
  };
  std::vector<BondDashpots> bond_dashpots_;
  bool damped_bonds_ = false;  // some bond has a dashpot
  std::vector<int> bond_row_, bond_entry_;  // per particle: its bonds ascending, ~k where it is j
  std::vector<int> bonded_;                 // particles with bonds
  std::vector<Vec3> bond_force_, bond_arm_;
  std::vector<double> bond_diss_;
  std::vector<unsigned char> bond_state_;

  struct PlaneGeom {
    double n[3];
    double offset;  // n . point; -inf for a disabled wall
  };
  std::vector<PlaneGeom> plane_geom_;
  std::vector<Sums> sums_;
  std::vector<LinearContactBatch> batch_;  // per thread scratch
  std::vector<std::vector<Ghost>> ghosts_;  // per thread
  std::vector<std::vector<Ghost>> late_;    // per thread: contributions to deferred_ particles
  std::vector<unsigned char> deferred_;     // per particle: receives ghosts (empty on one thread)
  int deferred_threads_ = 0, deferred_builds_ = -1;
  std::vector<WallLoad> wall_partial_;

  // Implicit dashpots (system_dashpots.cpp): every damped link of this evaluation, and per body
  // the diagonal of the damping matrix and the velocity change (translation, rotation). While
  // record_dashpots_, the force passes keep their damped contacts: the bulk rows per thread (thread
  // order is row order), the lattice pairs in entry order, the wall contacts per block.
  bool record_dashpots_ = false;
  std::vector<std::vector<DashpotLink>> bulk_links_, wall_links_;
  std::vector<DashpotLink> lattice_links_;
  std::vector<DashpotLink> dashpot_links_;
  std::vector<double> dashpot_diag_, dashpot_dv_;  // 6 per body, zero outside the linked bodies
  std::vector<const ContributorDashpots*> outside_dashpots_;  // the contributors' (ContributorDashpots), this step
  std::vector<int> dashpot_bodies_;                 // the linked bodies of this correction

  double time_ = 0.0;
  std::int64_t step_ = 0;
  bool forces_current_ = false;
  EnergyBook acc_;
};

}  // namespace flexmem::dem
