#include "triaxial/specimen_generation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <unordered_map>

#include "core/error.hpp"

namespace flexmem::triaxial {

std::uint64_t SeededRandom::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SeededRandom::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

std::vector<double> sample_radii(int n, double radius_min, double radius_max, SeededRandom& rng) {
  if (n < 0) throw Error("sample_radii: count " + std::to_string(n) + " must be >= 0");
  if (!(radius_min > 0.0) || !(radius_max >= radius_min)) {
    throw Error("sample_radii: need 0 < radius_min <= radius_max, got " + std::to_string(radius_min) + ", " +
                std::to_string(radius_max) + " m");
  }
  std::vector<double> r(n);
  for (double& x : r) x = radius_min + (radius_max - radius_min) * rng.uniform();
  return r;
}

std::vector<Eigen::Vector3d> place_in_cylinder(const std::vector<double>& radii, double cylinder_radius, double bottom_z,
                                               double top_z, SeededRandom& rng, int attempts) {
  const int n = static_cast<int>(radii.size());
  std::vector<Eigen::Vector3d> x(n, Eigen::Vector3d::Zero());
  if (n == 0) return x;
  const double r_max = *std::max_element(radii.begin(), radii.end());
  if (2.0 * r_max > std::min(2.0 * cylinder_radius, top_z - bottom_z)) {
    throw Error("place_in_cylinder: a sphere of radius " + std::to_string(r_max) + " m does not fit the cylinder");
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return radii[a] > radii[b]; });

  // Hash grid of cell 2 r_max: a sphere's possible overlaps lie in the 27 cells around it.
  const double cell = 2.0 * r_max;
  auto key = [&](int a, int b, int c) { return (static_cast<long long>(a) * 73856093LL) ^ (static_cast<long long>(b) * 19349663LL) ^ (static_cast<long long>(c) * 83492791LL); };
  auto index = [&](double v) { return static_cast<int>(std::floor(v / cell)); };
  std::unordered_map<long long, std::vector<int>> grid;
  for (int placed = 0; placed < n; ++placed) {
    const int i = order[placed];
    const double r = radii[i];
    const double reach = cylinder_radius - r;
    bool ok = false;
    for (int t = 0; t < attempts && !ok; ++t) {
      const double rho = reach * std::sqrt(rng.uniform()), phi = 2.0 * M_PI * rng.uniform();
      const Eigen::Vector3d p(rho * std::cos(phi), rho * std::sin(phi), bottom_z + r + (top_z - bottom_z - 2.0 * r) * rng.uniform());
      ok = true;
      const int cx = index(p.x()), cy = index(p.y()), cz = index(p.z());
      for (int a = cx - 1; a <= cx + 1 && ok; ++a)
        for (int b = cy - 1; b <= cy + 1 && ok; ++b)
          for (int c = cz - 1; c <= cz + 1 && ok; ++c) {
            const auto it = grid.find(key(a, b, c));
            if (it == grid.end()) continue;
            for (int j : it->second) {
              const double d = r + radii[j];
              if ((x[j] - p).squaredNorm() < d * d) {
                ok = false;
                break;
              }
            }
          }
      if (ok) x[i] = p;
    }
    if (!ok) {
      throw Error("specimen generation: no room for particle " + std::to_string(placed + 1) + " of " + std::to_string(n) +
                  " after " + std::to_string(attempts) + " random tries; the placement packing is too dense");
    }
    grid[key(index(x[i].x()), index(x[i].y()), index(x[i].z()))].push_back(i);
  }
  return x;
}

}  // namespace flexmem::triaxial
