// The neighbour search by material groups (membrane balls on their own grid, pairs of
// materials that never interact not searched) finds every pair the single-grid search and a
// brute-force search find, on a bulged and folded bonded-ball membrane around spheres.
#include <catch2/catch.hpp>

#include <set>
#include <utility>

#include "tests/support/membrane_specimen.hpp"

using namespace flexmem::dem;
using namespace flexmem::dem::testing;

namespace {

using PairSet = std::set<std::pair<int, int>>;

PairSet pairs_of(const NeighbourList& list) {
  PairSet out;
  for (int i = 0; i + 1 < static_cast<int>(list.row_start.size()); ++i)
    for (int q = list.row_start[i]; q < list.row_start[i + 1]; ++q) out.insert({i, list.partner[q]});
  return out;
}

PairExclusions bonded_pairs(const DemSystem& d) {
  const int n = d.particles().size();
  std::vector<std::set<int>> rows(n);
  for (const Bond& b : d.bonds()) {
    rows[b.i].insert(b.j);
    rows[b.j].insert(b.i);
  }
  PairExclusions ex;
  ex.row_start.push_back(0);
  for (const auto& r : rows) {
    ex.partner.insert(ex.partner.end(), r.begin(), r.end());
    ex.row_start.push_back(static_cast<int>(ex.partner.size()));
  }
  return ex;
}

// A fold: one row of membrane balls moved down onto the row two below it (not bonded to it).
void fold_one_row(MembraneSpecimen& s) {
  const double dz = 2.0 * s.hex.row_spacing;
  const double z_row = s.hex.mesh.nodes[s.hex.balls_per_ring * (s.hex.rows / 2)].z();
  for (int k = 0; k < s.balls; ++k)
    if (std::abs(s.hex.mesh.nodes[k].z() - z_row) < 1e-9) s.sys.particles().position[s.particles + k].z() -= 0.9 * dz;
  s.sys.invalidate_neighbours();
}

}  // namespace

TEST_CASE("membrane neighbour search: grouped search = single grid = brute force, bulged and folded", "[dem][neighbours]") {
  MembraneSpecimen s = make_membrane_specimen(2, 1.5e-3);
  fold_one_row(s);
  const Particles& p = s.sys.particles();
  const int n = p.size();
  const double skin = 1e-4;
  const PairExclusions ex = bonded_pairs(s.sys);
  // materials: 0 spheres, 1 membrane, 2 platens (no bodies); platen-membrane never interact
  const std::vector<unsigned char> interacts = {1, 1, 1, 1, 1, 0, 1, 0, 0};
  const SearchGroups groups{p.material, 3, interacts};
  const PairSet grouped = pairs_of(build_neighbour_list(p.position, p.radius, skin, ex, 2, groups));
  const PairSet single = pairs_of(build_neighbour_list(p.position, p.radius, skin, ex, 2));
  PairSet brute;
  int sphere_ball = 0, ball_ball = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j] + skin && !ex.excluded(i, j)) {
        brute.insert({i, j});
        sphere_ball += i < s.particles && j >= s.particles;
        ball_ball += i >= s.particles;
      }
  REQUIRE(sphere_ball > 100);  // the outer spheres press into the membrane
  REQUIRE(ball_ball > 50);     // the fold brings non-bonded balls together
  CHECK(grouped == brute);
  CHECK(single == brute);

  // Without membrane self-contact no membrane pair is listed, every other pair is.
  const std::vector<unsigned char> no_self = {1, 1, 1, 1, 0, 0, 1, 0, 0};
  const PairSet apart = pairs_of(build_neighbour_list(p.position, p.radius, skin, ex, 2, {p.material, 3, no_self}));
  PairSet expected;
  for (const auto& [i, j] : brute)
    if (i < s.particles) expected.insert({i, j});
  CHECK(apart == expected);
}

TEST_CASE("membrane neighbour search: the engine's contacts are every touching non-bonded pair", "[dem][neighbours]") {
  MembraneSpecimen s = make_membrane_specimen(1, 1.5e-3);
  fold_one_row(s);
  s.sys.compute_forces();
  const Particles& p = s.sys.particles();
  const PairExclusions ex = bonded_pairs(s.sys);
  PairSet touching, found;
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j)
      if ((p.position[i] - p.position[j]).norm() < p.radius[i] + p.radius[j] && !ex.excluded(i, j)) touching.insert({i, j});
  for (const ContactView& c : s.sys.contacts()) found.insert({c.i, c.j});
  REQUIRE(touching.size() > 200);
  CHECK(found == touching);
}

TEST_CASE("membrane neighbour search: the lattice list holds every pair with a ball within reach, the bulk list the spheres' pairs", "[dem][neighbours]") {
  MembraneSpecimen s = make_membrane_specimen(1, 1.5e-3);
  fold_one_row(s);
  s.sys.compute_forces();
  const Particles& p = s.sys.particles();
  const int n = p.size();
  double mean_radius = 0.0;
  for (double r : p.radius) mean_radius += r;
  const double skin = 0.1 * mean_radius / n;  // DemConfig::skin < 0: 0.1 x the mean radius at the first build
  const PairExclusions ex = bonded_pairs(s.sys);
  // Brute force, O(N^2): every non-bonded pair closer than r_i + r_j + skin (every body material
  // interacts with every other in this specimen; the platen material has no bodies).
  PairSet within, touching;
  int with_ball = 0, sphere_ball = 0, ball_ball = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double d2 = (p.position[i] - p.position[j]).squaredNorm();
      const double cut = p.radius[i] + p.radius[j] + skin, radsum = p.radius[i] + p.radius[j];
      if (d2 >= cut * cut || ex.excluded(i, j)) continue;
      within.insert({i, j});
      with_ball += j >= s.particles;
      if (d2 < radsum * radsum && j >= s.particles) {
        touching.insert({i, j});
        sphere_ball += i < s.particles;
        ball_ball += i >= s.particles;
      }
    }
  REQUIRE(sphere_ball > 100);  // the outer spheres press into the membrane
  REQUIRE(ball_ball > 20);     // the fold: non-bonded balls touch
  PairSet candidates;
  for (const auto& [i, j] : s.sys.candidate_pairs()) candidates.insert({i, j});
  CHECK(candidates == within);  // none missing, none extra
  CHECK(candidates == pairs_of(build_neighbour_list(p.position, p.radius, skin, ex, 1)));  // one grid over all bodies
  CHECK(s.sys.lattice_pairs() == with_ball);  // every pair with a membrane ball is in the lattice list ...
  CHECK(s.sys.neighbour_pairs() - s.sys.lattice_pairs() == static_cast<int>(within.size()) - with_ball);  // ... the rest in the bulk list
  PairSet found;
  for (const ContactView& c : s.sys.contacts())
    if (c.j >= s.particles) found.insert({c.i, c.j});
  CHECK(found == touching);
}
