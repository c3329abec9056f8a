#include "dem/neighbour_grid.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstdint>

#include "core/validate_value.hpp"

namespace flexmem::dem {

bool PairExclusions::excluded(int i, int j) const {
  if (row_start.empty()) return false;
  const auto b = partner.begin() + row_start[i], e = partner.begin() + row_start[i + 1];
  return b != e && std::binary_search(b, e, j);
}

namespace {

struct Grid {
  Eigen::Vector3d lo;
  double inv_cell = 0.0;
  std::array<int, 3> dims{1, 1, 1};
  std::vector<int> cell_start;  // size cells + 1
  std::vector<int> members;     // particle ids, ascending within a cell
  std::vector<int> cell_of;     // per particle
  int index(int x, int y, int z) const { return x + dims[0] * (y + dims[1] * z); }
};

// Members of the grid are x[ids[m]] (all bodies when ids is empty); cell_of and members hold
// positions in ids.
Grid make_grid(std::span<const Eigen::Vector3d> all, double cell, std::span<const int> ids = {}) {
  Grid g;
  const int n = ids.empty() ? static_cast<int>(all.size()) : static_cast<int>(ids.size());
  auto x = [&](int k) -> const Eigen::Vector3d& { return ids.empty() ? all[k] : all[ids[k]]; };
  Eigen::Vector3d lo = x(0), hi = x(0);
  for (int k = 0; k < n; ++k) {
    lo = lo.cwiseMin(x(k));
    hi = hi.cwiseMax(x(k));
  }
  // Cap the cell count near 4 n so sparse clouds do not allocate huge grids.
  const double max_cells = std::max(64.0, 4.0 * n);
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < 3; ++d) total *= std::floor((hi[d] - lo[d]) / cell) + 1.0;
    if (total <= max_cells) break;
    cell *= 1.25;
  }
  g.lo = lo;
  g.inv_cell = 1.0 / cell;
  for (int d = 0; d < 3; ++d) g.dims[d] = static_cast<int>(std::floor((hi[d] - lo[d]) / cell)) + 1;
  const int cells = g.dims[0] * g.dims[1] * g.dims[2];
  g.cell_of.resize(n);
  g.cell_start.assign(cells + 1, 0);
  for (int i = 0; i < n; ++i) {
    std::array<int, 3> c;
    for (int d = 0; d < 3; ++d)
      c[d] = std::min(g.dims[d] - 1, static_cast<int>((x(i)[d] - lo[d]) * g.inv_cell));
    g.cell_of[i] = g.index(c[0], c[1], c[2]);
    ++g.cell_start[g.cell_of[i] + 1];
  }
  for (int c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
  g.members.resize(n);
  std::vector<int> fill(g.cell_start.begin(), g.cell_start.end() - 1);
  for (int i = 0; i < n; ++i) g.members[fill[g.cell_of[i]]++] = i;  // ascending ids per cell
  return g;
}

}  // namespace

NeighbourList build_neighbour_list(std::span<const Eigen::Vector3d> x, std::span<const double> r,
                                   double skin, const PairExclusions& ex, int threads) {
  if (!std::isfinite(skin) || skin < 0.0) reject("neighbour list", "skin", skin, "m", "finite and >= 0");
  NeighbourList list;
  const int n = static_cast<int>(x.size());
  list.row_start.assign(n + 1, 0);
  if (n == 0) return list;
  const double rmax = *std::max_element(r.begin(), r.end());
  const double cell = std::max(2.0 * rmax + skin, 1e-300);
  const Grid g = make_grid(x, cell);
  const bool has_ex = !ex.row_start.empty();
  threads = std::max(1, threads);

  constexpr int block = 512;
  const int blocks = (n + block - 1) / block;
  std::vector<std::vector<int>> part(blocks);
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
  for (int b = 0; b < blocks; ++b) {
    std::vector<int>& out = part[b];
    out.reserve(static_cast<std::size_t>(block) * 8);
    const int i_end = std::min(n, (b + 1) * block);
    for (int i = b * block; i < i_end; ++i) {
      const int c = g.cell_of[i];
      const int cx = c % g.dims[0], cy = (c / g.dims[0]) % g.dims[1], cz = c / (g.dims[0] * g.dims[1]);
      const std::size_t row_begin = out.size();
      for (int z = std::max(0, cz - 1); z <= std::min(g.dims[2] - 1, cz + 1); ++z)
        for (int y = std::max(0, cy - 1); y <= std::min(g.dims[1] - 1, cy + 1); ++y)
          for (int xx = std::max(0, cx - 1); xx <= std::min(g.dims[0] - 1, cx + 1); ++xx) {
            const int cc = g.index(xx, y, z);
            for (int m = g.cell_start[cc]; m < g.cell_start[cc + 1]; ++m) {
              const int j = g.members[m];
              if (j <= i) continue;
              const double cut = r[i] + r[j] + skin;
              if ((x[i] - x[j]).squaredNorm() >= cut * cut) continue;
              if (has_ex && ex.excluded(i, j)) continue;
              out.push_back(j);
            }
          }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_begin), out.end());
      list.row_start[i + 1] = static_cast<int>(out.size() - row_begin);
    }
  }
  for (int i = 0; i < n; ++i) list.row_start[i + 1] += list.row_start[i];
  list.partner.resize(list.row_start[n]);
  std::size_t at = 0;
  for (const auto& p : part) {
    std::copy(p.begin(), p.end(), list.partner.begin() + static_cast<std::ptrdiff_t>(at));
    at += p.size();
  }
  return list;
}

NeighbourList build_neighbour_list(std::span<const Eigen::Vector3d> x, std::span<const double> r,
                                   double skin, const PairExclusions& ex, int threads, const SearchGroups& groups) {
  if (!std::isfinite(skin) || skin < 0.0) reject("neighbour list", "skin", skin, "m", "finite and >= 0");
  const int n = static_cast<int>(x.size());
  const int G = groups.count;
  std::vector<std::vector<int>> ids(G);
  for (int i = 0; i < n; ++i) ids[groups.group[i]].push_back(i);
  std::vector<int> used;
  for (int g = 0; g < G; ++g)
    if (!ids[g].empty()) used.push_back(g);
  auto interacts = [&](int a, int b) { return groups.interacts[static_cast<std::size_t>(a) * G + b] != 0; };
  if (used.size() == 1 && interacts(used[0], used[0])) return build_neighbour_list(x, r, skin, ex, threads);

  std::vector<double> rmax(G, 0.0);
  for (int i = 0; i < n; ++i) rmax[groups.group[i]] = std::max(rmax[groups.group[i]], r[i]);
  std::vector<Grid> grid(G);
  for (int g : used) grid[g] = make_grid(x, std::max(2.0 * rmax[g] + skin, 1e-300), ids[g]);
  // One search per interacting pair of groups: a group with itself on its own grid; two groups
  // by the bodies of the smaller group on the grid of the larger (the reach spans the cells it
  // needs): the specimen's spheres ask the membrane's grid, and only the outer ones find balls.
  struct Search {
    int walk, grid;
  };
  std::vector<Search> searches;
  for (std::size_t u = 0; u < used.size(); ++u)
    for (std::size_t v = u; v < used.size(); ++v) {
      const int a = used[u], b = used[v];
      if (!interacts(a, b)) continue;
      const bool a_walks = ids[a].size() <= ids[b].size();
      searches.push_back(a == b ? Search{a, a} : a_walks ? Search{a, b} : Search{b, a});
    }
  constexpr int block = 512;
  struct Unit {
    int search, begin, end;  // positions in ids[walk]
  };
  std::vector<Unit> units;
  for (int s = 0; s < static_cast<int>(searches.size()); ++s)
    for (int b = 0; b < static_cast<int>(ids[searches[s].walk].size()); b += block)
      units.push_back({s, b, std::min<int>(b + block, ids[searches[s].walk].size())});
  const bool has_ex = !ex.row_start.empty();
  std::vector<std::vector<std::array<int, 2>>> found(units.size());
#pragma omp parallel for num_threads(std::max(1, threads)) schedule(dynamic, 1)
  for (int u = 0; u < static_cast<int>(units.size()); ++u) {
    const Search s = searches[units[u].search];
    const Grid& g = grid[s.grid];
    const std::vector<int>& gid = ids[s.grid];
    auto& out = found[u];
    for (int m = units[u].begin; m < units[u].end; ++m) {
      const int i = ids[s.walk][m];
      const double reach = r[i] + rmax[s.grid] + skin;
      std::array<int, 3> c0, c1;
      bool outside = false;
      for (int d = 0; d < 3; ++d) {
        c0[d] = std::max(0, static_cast<int>(std::floor((x[i][d] - reach - g.lo[d]) * g.inv_cell)));
        c1[d] = std::min(g.dims[d] - 1, static_cast<int>(std::floor((x[i][d] + reach - g.lo[d]) * g.inv_cell)));
        outside = outside || c0[d] > c1[d];
      }
      if (outside) continue;
      for (int z = c0[2]; z <= c1[2]; ++z)
        for (int y = c0[1]; y <= c1[1]; ++y)
          for (int xx = c0[0]; xx <= c1[0]; ++xx) {
            const int cc = g.index(xx, y, z);
            for (int k = g.cell_start[cc]; k < g.cell_start[cc + 1]; ++k) {
              const int j = gid[g.members[k]];
              if (s.walk == s.grid && j <= i) continue;
              const double cut = r[i] + r[j] + skin;
              if ((x[i] - x[j]).squaredNorm() >= cut * cut) continue;
              const int lo = std::min(i, j), hi = std::max(i, j);
              if (has_ex && ex.excluded(lo, hi)) continue;
              out.push_back({lo, hi});
            }
          }
    }
  }
  // Rows in body order, partners ascending: the same list whatever the search order.
  NeighbourList list;
  list.row_start.assign(n + 1, 0);
  for (const auto& f : found)
    for (const auto& p : f) ++list.row_start[p[0] + 1];
  for (int i = 0; i < n; ++i) list.row_start[i + 1] += list.row_start[i];
  list.partner.resize(list.row_start[n]);
  std::vector<int> fill(list.row_start.begin(), list.row_start.end() - 1);
  for (const auto& f : found)
    for (const auto& p : f) list.partner[fill[p[0]]++] = p[1];
  for (int i = 0; i < n; ++i)
    std::sort(list.partner.begin() + list.row_start[i], list.partner.begin() + list.row_start[i + 1]);
  return list;
}

}  // namespace flexmem::dem
