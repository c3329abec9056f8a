#pragma once
// Named extra forces of a DemSystem (e.g. the sphere-membrane contacts of the FEM coupling),
// called at every force evaluation after pair contacts, walls, gravity, external loads and
// bonds, before damping and the velocity update.
//
// Order: ascending `order`, then registration order (ties keep the order of registration).
// Names are unique while registered: registering a taken name throws flexmem::Error naming
// it. A ForceRegistration keeps its contributor registered; destroying or reset() removes it.
// The registry is shared: the registration stays valid when its DemSystem is moved (it
// follows the registry to the new owner) and becomes inert when the DemSystem is destroyed.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dem/particles.hpp"

namespace flexmem::dem {

// Adds to p.force / p.torque at the current state; time = the DEM time, s.
using ForceContributor = std::function<void(Particles& p, double time)>;
// Optional, for the engine's critical time step (dem/time_step.hpp): adds to stiffness[i] the
// stiffness (N/m) the contributor gives each translational dof of particle i, in the estimate's
// form dt = sqrt(2 m / K) (what a spring of that stiffness to a fixed point would give).
using ContributorStiffness = std::function<void(const Particles& p, std::vector<double>& stiffness)>;

// A dashpot between particle `particle` and a body the engine does not integrate (a FEM membrane
// node set), as the contributor's last evaluation left it: unit normal n towards the particle,
// coefficients cn, ct (N s/m; ct = 0 for a sliding or frictionless contact).
struct ParticleDashpot {
  int particle = 0;
  double n[3] = {0.0, 0.0, 0.0};
  double cn = 0.0, ct = 0.0;
};
// Optional, for DemConfig::implicit_dashpots (dem/system_dashpots.cpp): the contributor's dashpots
// join the engine's Jacobi sweep. `links` gives them (they add to the particles' diagonal);
// `correct` gets h = dt / 2 and every particle's velocity change dv (6 per particle: translation,
// then rotation; 0 off the linked bodies), solves its own bodies' dv and adds -C dv to both sides.
struct ContributorDashpots {
  std::function<const std::vector<ParticleDashpot>&()> links;
  std::function<void(double h, const std::vector<double>& dv, Particles& p)> correct;
  explicit operator bool() const { return links && correct; }
};

class ForceContributors;

// Move-only: exactly one owner removes the contributor.
class ForceRegistration {
 public:
  ForceRegistration() = default;
  ForceRegistration(ForceRegistration&& other) noexcept;
  ForceRegistration& operator=(ForceRegistration&& other) noexcept;
  ForceRegistration(const ForceRegistration&) = delete;
  ForceRegistration& operator=(const ForceRegistration&) = delete;
  ~ForceRegistration() { reset(); }

  void reset() noexcept;  // removes the contributor now; nothing when empty or the system is gone
  bool active() const;    // registered with a living registry

 private:
  friend class ForceContributors;
  ForceRegistration(std::weak_ptr<ForceContributors> registry, std::uint64_t id)
      : registry_(std::move(registry)), id_(id) {}
  std::weak_ptr<ForceContributors> registry_;
  std::uint64_t id_ = 0;
};

class ForceContributors : public std::enable_shared_from_this<ForceContributors> {
 public:
  // Held by a std::shared_ptr (registrations refer to it weakly). Throws flexmem::Error for
  // an empty name, a taken name, an empty function, or a call from inside a contributor.
  // `stiffness` may be empty (the contributor adds nothing to the time-step estimate).
  [[nodiscard]] ForceRegistration add(std::string name, ForceContributor contributor, int order,
                                      ContributorStiffness stiffness = {}, ContributorDashpots dashpots = {});
  // Calls every contributor in order; one removed meanwhile is skipped. With `timed`, each call's
  // wall time is added to that contributor's share (timing()).
  void call(Particles& p, double time, bool timed = false);
  std::vector<std::pair<std::string, double>> timing() const;  // s per contributor since reset_timing(), in call order
  void reset_timing();
  // Adds every registered contributor's stiffness (ContributorStiffness) to `stiffness`.
  void add_stiffness(const Particles& p, std::vector<double>& stiffness) const;
  bool any_stiffness() const;
  // The registered contributors' dashpots (ContributorDashpots), in call order, into `out`
  // (cleared first; the caller keeps it, so a step allocates nothing).
  void dashpots(std::vector<const ContributorDashpots*>& out) const;
  bool empty() const { return entries_.empty(); }
  std::vector<std::string> names() const;  // in call order

 private:
  friend class ForceRegistration;
  struct Entry {
    std::string name;
    int order = 0;
    std::uint64_t id = 0;  // registration sequence: ties in order keep it
    ForceContributor contributor;
    ContributorStiffness stiffness;  // may be empty
    ContributorDashpots dashpots;    // may be empty
    bool removed = false;  // removed during call(): skipped, erased when the call ends
    double seconds = 0.0;  // wall time of the timed calls
  };
  bool contains(std::uint64_t id) const;
  void remove(std::uint64_t id) noexcept;
  std::vector<Entry> entries_;  // sorted by (order, id)
  std::uint64_t next_id_ = 1;
  bool calling_ = false;
  bool removed_while_calling_ = false;
};

}  // namespace flexmem::dem
