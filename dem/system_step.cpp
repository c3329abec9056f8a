// DemSystem time stepping: time step check, velocity Verlet first half, step and run.
#include "dem/system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "core/validate_value.hpp"
#include "dem/system_kernels.hpp"

namespace flexmem::dem {

void DemSystem::check_time_step(double dt) const {
  if (!std::isfinite(dt) || !(dt > 0.0)) reject("step", "dt", dt, "s", "finite and > 0");
  if (dt > dt_critical_) {
    std::ostringstream s;
    s.precision(6);
    s << "time step dt = " << dt << " s is above the critical estimate " << dt_critical_
      << " s (from masses and contact/bond stiffnesses, time_step.hpp); use dt <= safety * "
         "critical_time_step() with safety < 1";
    throw Error(s.str());
  }
}

// First half kick and drift of one block: scalar code on raw pointers (no Eigen packets
// mixed with scalar stores, which stall store forwarding). Free particles take the fast path.
template <bool Track>
void DemSystem::first_half(int b, double dt, bool zero, double& dmax, int& bad) {
  const int n = p_.size();
  const int i_end = std::min(n, (b + 1) * kBlock);
  const double h = 0.5 * dt;
  double* __restrict x = p_.position.data()->data();
  double* __restrict v = p_.velocity.data()->data();
  double* __restrict w = p_.angular_velocity.data()->data();
  double* __restrict f = p_.force.data()->data();
  double* __restrict t = p_.torque.data()->data();
  const double* __restrict ref = reference_.data()->data();
  const double* __restrict im = inv_mass_.data();
  const double* __restrict ii = inv_inertia_.data();
  const std::uint8_t* __restrict fix = p_.fixity.data();
  double dm = 0.0;
  for (int i = b * kBlock; i < i_end; ++i) {
    const int k = 3 * i;
    if (fix[i] == 0) {
      const double hm = h * im[i], hi = h * ii[i];
      for (int d = 0; d < 3; ++d) {
        v[k + d] += hm * f[k + d];
        w[k + d] += hi * t[k + d];
      }
    } else {
      kick(p_, i, h * im[i], h * ii[i], config_.radial_axis_point, config_.radial_axis);
    }
    double d2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double dx = dt * v[k + d];
      if constexpr (Track) {
        sums_[b].gravity += gravity_mass_[i] * config_.gravity[d] * dx;
        sums_[b].external += p_.external_force[i][d] * dx + p_.external_torque[i][d] * dt * w[k + d];
      }
      x[k + d] += dx;
      const double e = x[k + d] - ref[k + d];
      d2 += e * e;
    }
    dm = d2 > dm ? d2 : dm;
    if (!(d2 < std::numeric_limits<double>::infinity())) bad = std::min(bad, i);  // NaN or inf
    if (zero)
      for (int d = 0; d < 3; ++d) f[k + d] = t[k + d] = 0.0;
  }
  dmax = dm;
}

void DemSystem::step(double dt) {
  if (!std::isfinite(dt) || !(dt > 0.0)) reject("step", "dt", dt, "s", "finite and > 0");
  PhaseClock clock;
  if (!forces_current_ || !list_valid_) compute_forces();  // after a change from outside (radii, walls, state)
  clock.lap(timing_.neighbour_lists);
  check_time_step(dt);
  const int n = p_.size();
  const int nb = block_count(n);
  const int nt = working_threads();
  const bool track = config_.track_energy;
  const bool zero = true;
  // Rebuild once a particle may have closed skin / 2 of a gap: its displacement plus the radius growth.
  // ((0.5 skin)^2 rounds as 0.25 skin^2 did: halving is exact.)
  const double reach = 0.5 * skin_ - growth_;
  const double reach2 = reach * reach;
  std::vector<double> disp(nb, 0.0);
  std::vector<int> bad(nb, std::numeric_limits<int>::max());
  if (track) sums_.assign(nb, Sums{});
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
  for (int b = 0; b < nb; ++b) {
    if (track)
      first_half<true>(b, dt, zero, disp[b], bad[b]);
    else
      first_half<false>(b, dt, zero, disp[b], bad[b]);
  }
  if (track) accumulate(sums_);
  // A non-finite position (velocity or force blew up in the previous step) stops the run.
  const int first_bad = *std::min_element(bad.begin(), bad.end());
  if (first_bad != std::numeric_limits<int>::max()) {
    std::ostringstream m;
    m.precision(6);
    m << "DEM blow-up: particle " << first_bad << " has a non-finite position at step " << step_ + 1
      << " (t = " << time_ + dt << " s); position (" << p_.position[first_bad].transpose() << "), velocity ("
      << p_.velocity[first_bad].transpose() << "), force (" << p_.force[first_bad].transpose()
      << "); reduce dt or check stiffness/mass";
    throw Error(m.str());
  }
  clock.lap(timing_.kick_drift);
  for (PlaneWall& w : planes_) w.point += dt * w.velocity;
  for (CylinderWall& w : cylinders_) w.radius += dt * w.radial_velocity;
  time_ += dt;
  ++step_;
  const double dmax = nb > 0 ? *std::max_element(disp.begin(), disp.end()) : 0.0;
  bool zeroed = zero;
  bool walls_moved = false;  // a wall that moved skin / 2 since the build may meet non-candidates
  for (std::size_t k = 0; k < planes_.size() && list_valid_; ++k)
    walls_moved = walls_moved || std::abs(planes_[k].normal.dot(planes_[k].point) - plane_built_[k]) > 0.5 * skin_;
  for (std::size_t k = 0; k < cylinders_.size() && list_valid_; ++k)
    walls_moved = walls_moved || std::abs(cylinders_[k].radius - cylinder_built_[k]) > 0.5 * skin_;
  if (dmax > reach2 || !list_valid_ || walls_moved) {
    build_list_from(p_.position);
    check_time_step(dt);
  }
  clock.lap(timing_.neighbour_lists);
  const bool fuse = bonds_.empty() && !has_contributors() && !config_.implicit_dashpots;
  record_dashpots_ = config_.implicit_dashpots;  // the pair passes keep their damped contacts
  if (track)
    evaluate<true>(dt, true, zeroed, fuse, &clock);
  else
    evaluate<false>(dt, true, zeroed, fuse, &clock);
  if (config_.implicit_dashpots) {
    correct_dashpots(dt);
    record_dashpots_ = false;
    clock.lap(timing_.implicit_dashpots);
  }
  if (!fuse) {
#pragma omp parallel for num_threads(nt) schedule(static) if (nt > 1)
    for (int b = 0; b < nb; ++b) {
      const int i_end = std::min(n, (b + 1) * kBlock);
      for (int i = b * kBlock; i < i_end; ++i) {
        if (track)
          finish_particle<true>(i, dt, sums_[b]);
        else
          finish_particle<false>(i, dt, sums_[b]);
      }
    }
  }
  clock.lap(timing_.second_kick);
  ++timing_.steps;
  // sums_ now holds this evaluation's block sums (pass A's were accumulated above).
  if (track) {
    for (Sums& s : sums_) s.gravity = s.external = 0.0;
    accumulate(sums_);
  }
  forces_current_ = true;
  // Servo speeds for the next step.
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    PlaneWall& w = planes_[k];
    if (!w.servo.enabled) continue;
    const double s = servo_speed(w.servo, plane_loads_[k], w.area, dt);
    w.velocity += (s - w.velocity.dot(w.normal)) * w.normal;
  }
  for (std::size_t k = 0; k < cylinders_.size(); ++k) {
    CylinderWall& w = cylinders_[k];
    if (!w.servo.enabled) continue;
    const double area = 2.0 * std::numbers::pi * w.radius * w.height;
    w.radial_velocity = -servo_speed(w.servo, cylinder_loads_[k], area, dt);
  }
}

StepTiming DemSystem::step_timing() const {
  StepTiming t = timing_;
  if (contributors_) t.contributors = contributors_->timing();
  return t;
}

void DemSystem::reset_step_timing() {
  timing_ = StepTiming{};
  if (contributors_) contributors_->reset_timing();
}

void DemSystem::run(std::int64_t steps, double dt) {
  for (std::int64_t s = 0; s < steps; ++s) step(dt);
}

}  // namespace flexmem::dem
