#pragma once
// The peer benchmark workloads W1 'lattice' and W2 'settle' (bench/PEERS.md)
// set up as DemSystems from the shared particle file, with the same physics as the
// LAMMPS gran/hooke/history decks.
#include <string>

#include "io/particle_data_file.hpp"
#include "dem/system.hpp"

namespace flexmem::bench {

enum class BenchWorkload { lattice, settle };

BenchWorkload parse_bench_workload(const std::string& name);  // "lattice" | "settle"
int default_bench_steps(BenchWorkload w);                     // 5000 | 20000
constexpr double bench_time_step = 1.0e-6;                    // s

dem::DemSystem make_bench_system(BenchWorkload w, const io::ParticleData& data, int threads);

}  // namespace flexmem::bench
