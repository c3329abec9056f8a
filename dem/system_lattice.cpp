// DemSystem lattice pairs: the contacts of the bodies of a bonded lattice (the ball membrane)
// kept apart from the bulk pair list. A membrane ball touches only its bonded neighbours (the
// bonds, streamed) and the spheres of the specimen's outer layer, rarely a non-bonded ball;
// its row lists those few partners, so the bulk list and its threads' split hold the specimen
// alone, and the membrane's candidates are walked ball by ball, in memory order.
#include "dem/system.hpp"

#include <omp.h>

#include <algorithm>

#include "dem/system_kernels.hpp"

namespace flexmem::dem {

std::vector<unsigned char> DemSystem::lattice_bodies() const {
  const int n = p_.size();
  std::vector<unsigned char> out(n, 0);
  if (bonds_.empty()) return out;
  std::vector<unsigned char> bonded(n, 0);
  for (const Bond& b : bonds_) bonded[b.i] = bonded[b.j] = 1;
  std::vector<int> bodies(table_size_, 0), with_bond(table_size_, 0);
  for (int i = 0; i < n; ++i) {
    ++bodies[p_.material[i]];
    with_bond[p_.material[i]] += bonded[i];
  }
  for (int i = 0; i < n; ++i) out[i] = with_bond[p_.material[i]] == bodies[p_.material[i]];
  return out;
}

// The list of every candidate pair (rows i, partners j > i) and its carried shear into the bulk
// list (pairs of two non-lattice bodies, same rows) and the lattice rows (row j, partners i).
void DemSystem::split_lattice_pairs(NeighbourList& all, std::vector<Vec3>& shear) {
  const int n = p_.size();
  const std::vector<unsigned char> lattice = lattice_bodies();
  lattice_ = LatticePairs{};
  if (std::find(lattice.begin(), lattice.end(), 1) == lattice.end()) {
    list_ = std::move(all);
    shear_ = std::move(shear);
    return;
  }
  NeighbourList bulk, rows;
  bulk.row_start.assign(n + 1, 0);
  rows.row_start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i)
    for (int q = all.row_start[i]; q < all.row_start[i + 1]; ++q) {
      const int j = all.partner[q];
      if (lattice[i] || lattice[j])
        ++rows.row_start[j + 1];
      else
        ++bulk.row_start[i + 1];
    }
  for (int i = 0; i < n; ++i) {
    bulk.row_start[i + 1] += bulk.row_start[i];
    rows.row_start[i + 1] += rows.row_start[i];
  }
  bulk.partner.resize(bulk.row_start[n]);
  rows.partner.resize(rows.row_start[n]);
  std::vector<Vec3> bulk_shear(bulk.pairs()), lattice_shear(rows.pairs());
  std::vector<int> fill(rows.row_start.begin(), rows.row_start.end() - 1);
  int at = 0;
  for (int i = 0; i < n; ++i)  // ascending i: every lattice row gets its partners ascending
    for (int q = all.row_start[i]; q < all.row_start[i + 1]; ++q) {
      const int j = all.partner[q];
      if (lattice[i] || lattice[j]) {
        rows.partner[fill[j]] = i;
        lattice_shear[fill[j]++] = shear[q];
      } else {
        bulk.partner[at] = j;
        bulk_shear[at++] = shear[q];
      }
    }
  list_ = std::move(bulk);
  shear_ = std::move(bulk_shear);
  // Per body its entries in ascending order (the threads' gather sums them as one thread does).
  lattice_.body_row.assign(n + 1, 0);
  for (int j = 0; j < n; ++j)
    for (int q = rows.row_start[j]; q < rows.row_start[j + 1]; ++q) {
      ++lattice_.body_row[rows.partner[q] + 1];
      ++lattice_.body_row[j + 1];
    }
  for (int i = 0; i < n; ++i) lattice_.body_row[i + 1] += lattice_.body_row[i];
  lattice_.body_entry.resize(lattice_.body_row[n]);
  std::vector<int> put(lattice_.body_row.begin(), lattice_.body_row.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int q = rows.row_start[j]; q < rows.row_start[j + 1]; ++q) {
      lattice_.body_entry[put[rows.partner[q]]++] = q;
      lattice_.body_entry[put[j]++] = ~q;
    }
  for (int i = 0; i < n; ++i)
    if (lattice_.body_row[i + 1] > lattice_.body_row[i]) lattice_.touched.push_back(i);
  lattice_.rows = std::move(rows);
  lattice_.shear = std::move(lattice_shear);
}

std::vector<std::array<int, 2>> DemSystem::candidate_pairs() const {
  std::vector<std::array<int, 2>> out;
  if (!list_valid_) return out;
  for_each_pair([&](int i, int j, const LinearContactCoeffs&, const Vec3&) { out.push_back({i, j}); });
  std::sort(out.begin(), out.end());
  return out;
}

// The lattice pairs' forces, row by row: each pair evaluated as the bulk loop evaluates it (i the
// lower id, the same law and rounding). One thread adds them in entry order; threads store them
// per entry and every body gathers its entries in that order: the same sums either way.
template <bool Track>
void DemSystem::lattice_contacts(double dt, bool update) {
  const int n = p_.size();
  const int nt = working_threads();
  const Vec3* __restrict x = p_.position.data();
  const Vec3* __restrict v = p_.velocity.data();
  const Vec3* __restrict w = p_.angular_velocity.data();
  const double* __restrict r = p_.radius.data();
  const int* __restrict row = lattice_.rows.row_start.data();
  const int* __restrict partner = lattice_.rows.partner.data();
  const LinearContactCoeffs* __restrict coeffs = lattice_.coeffs.data();
  Vec3* __restrict shear = lattice_.shear.data();
  // Row j's touching pairs into the batch; `flush` evaluates a full one.
  auto gather = [&](int j, LinearContactBatch& B, auto&& flush) {
    const double rj = r[j];
    const double* xj = x[j].data();
    const double* vj = v[j].data();
    const double* wj = w[j].data();
    for (int q = row[j]; q < row[j + 1]; ++q) {
      const int i = partner[q];
      const double* xi = x[i].data();
      const double dx = xi[0] - xj[0], dy = xi[1] - xj[1], dz = xi[2] - xj[2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double ri = r[i];
      const double radsum = ri + rj;
      if (rsq >= radsum * radsum) {
        if (update) shear[q].setZero();  // history ends with the contact
        continue;
      }
      const double* vi = v[i].data();
      const double* wi = w[i].data();
      if (B.append(q, i, j, dx, dy, dz, rsq, radsum, vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2], ri * wi[0] + rj * wj[0],
                   ri * wi[1] + rj * wj[1], ri * wi[2] + rj * wj[2], coeffs[q], shear[q]))
        flush(B);
    }
  };
  auto evaluate_batch = [&](LinearContactBatch& B) {
    linear_contact_batch(B, dt, update, Track);
    for (int k = 0; k < B.size; ++k) shear[B.pair[k]] = Vec3(B.sx[k], B.sy[k], B.sz[k]);
  };
  auto link_of = [](const LinearContactBatch& B, int k) {  // the damped link of contact k (implicit dashpots)
    return DashpotLink{B.i[k], B.j[k], -1, {B.nx[k], B.ny[k], B.nz[k]}, B.cn[k], B.slid[k] != 0.0 ? 0.0 : B.ct[k]};
  };
  double viscous = 0.0, friction = 0.0;
  if (nt == 1) {
    Vec3* __restrict f = p_.force.data();
    Vec3* __restrict t = p_.torque.data();
    auto flush = [&](LinearContactBatch& B) {
      evaluate_batch(B);
      if (record_dashpots_)
        for (int k = 0; k < B.size; ++k)
          if (B.cn[k] != 0.0 || B.ct[k] != 0.0) lattice_links_.push_back(link_of(B, k));
      for (int k = 0; k < B.size; ++k) {
        if constexpr (Track) {
          viscous += B.dvisc[k];
          friction += B.dfric[k];
        }
        const int i = B.i[k], j = B.j[k];
        const double ri = r[i], rj = r[j];
        double* fi = f[i].data();
        double* ti = t[i].data();
        double* fj = f[j].data();
        double* tj = t[j].data();
        fi[0] += B.fx[k];
        fi[1] += B.fy[k];
        fi[2] += B.fz[k];
        ti[0] -= ri * B.ax[k];
        ti[1] -= ri * B.ay[k];
        ti[2] -= ri * B.az[k];
        fj[0] -= B.fx[k];
        fj[1] -= B.fy[k];
        fj[2] -= B.fz[k];
        tj[0] -= rj * B.ax[k];
        tj[1] -= rj * B.ay[k];
        tj[2] -= rj * B.az[k];
      }
      B.size = 0;
      B.shear_damping = false;
    };
    LinearContactBatch& B = batch_[0];
    B.size = 0;
    B.shear_damping = false;
    for (int j = 0; j < n; ++j)
      if (row[j + 1] > row[j]) gather(j, B, flush);
    if (B.size > 0) flush(B);
  } else {
    const int entries = lattice_.rows.pairs();
    lattice_.force.resize(entries);
    lattice_.arm.resize(entries);
    lattice_.active.assign(entries, 0);
    if (Track) {
      lattice_.viscous.resize(entries);
      lattice_.friction.resize(entries);
    }
    if (record_dashpots_) lattice_.link.resize(entries);
    auto flush = [&](LinearContactBatch& B) {
      evaluate_batch(B);
      for (int k = 0; k < B.size; ++k) {
        const int q = B.pair[k];
        if (record_dashpots_) lattice_.link[q] = link_of(B, k);
        lattice_.force[q] = Vec3(B.fx[k], B.fy[k], B.fz[k]);
        lattice_.arm[q] = Vec3(B.ax[k], B.ay[k], B.az[k]);
        lattice_.active[q] = 1;
        if constexpr (Track) {
          lattice_.viscous[q] = B.dvisc[k];
          lattice_.friction[q] = B.dfric[k];
        }
      }
      B.size = 0;
      B.shear_damping = false;
    };
    const int nb = block_count(n);
    const int touched = static_cast<int>(lattice_.touched.size());
#pragma omp parallel num_threads(nt)
    {
      LinearContactBatch& B = batch_[omp_get_thread_num()];
      B.size = 0;
      B.shear_damping = false;
#pragma omp for schedule(static)
      for (int b = 0; b < nb; ++b) {
        const int j_end = std::min(n, (b + 1) * kBlock);
        for (int j = b * kBlock; j < j_end; ++j)
          if (row[j + 1] > row[j]) gather(j, B, flush);
        if (B.size > 0) flush(B);
      }
#pragma omp for schedule(static)
      for (int m = 0; m < touched; ++m) {
        const int i = lattice_.touched[m];
        double* fi = p_.force[i].data();
        double* ti = p_.torque[i].data();
        const double ri = r[i];
        for (int e = lattice_.body_row[i]; e < lattice_.body_row[i + 1]; ++e) {
          const int code = lattice_.body_entry[e];
          const int q = code >= 0 ? code : ~code;
          if (!lattice_.active[q]) continue;
          const double* fq = lattice_.force[q].data();
          const double* aq = lattice_.arm[q].data();
          if (code >= 0) {
            for (int d = 0; d < 3; ++d) fi[d] += fq[d];
          } else {
            for (int d = 0; d < 3; ++d) fi[d] -= fq[d];
          }
          for (int d = 0; d < 3; ++d) ti[d] -= ri * aq[d];
        }
      }
    }
    if (record_dashpots_)  // entry order: the order of the one-thread pass
      for (int q = 0; q < entries; ++q)
        if (lattice_.active[q] && (lattice_.link[q].cn != 0.0 || lattice_.link[q].ct != 0.0)) lattice_links_.push_back(lattice_.link[q]);
    if constexpr (Track)
      for (int q = 0; q < entries; ++q)
        if (lattice_.active[q]) {
          viscous += lattice_.viscous[q];
          friction += lattice_.friction[q];
        }
  }
  if constexpr (Track) {
    if (update) {
      acc_.dissipated_viscous += viscous;
      acc_.dissipated_friction += friction;
    }
  }
}

template void DemSystem::lattice_contacts<true>(double, bool);
template void DemSystem::lattice_contacts<false>(double, bool);

}  // namespace flexmem::dem
