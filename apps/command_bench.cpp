// `flexmem bench lattice|settle`: run a peer benchmark workload (bench/PEERS.md)
// and print particle-steps per second and the end-of-run check (pair contacts, kinetic energy).
#include <sys/resource.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>

#include "apps/commands.hpp"
#include "bench/workloads.hpp"

namespace flexmem::apps {
namespace {

struct BenchOptions {
  std::string workload;
  int threads = 1;
  int steps = 0;  // 0: the workload's default
  std::string data;
};

void run_bench(const BenchOptions& o) {
  const bench::BenchWorkload w = bench::parse_bench_workload(o.workload);
  const std::string path =
      o.data.empty() ? std::string(w == bench::BenchWorkload::lattice ? "data/w1.data" : "data/w2.data") : o.data;
  const int steps = o.steps > 0 ? o.steps : bench::default_bench_steps(w);
  const io::ParticleData data = io::read_particle_data(path);
  dem::DemSystem sys = bench::make_bench_system(w, data, o.threads);
  const int n = sys.particles().size();
  sys.compute_forces();
  std::printf("step 0: particles %d pair_contacts %d wall_contacts %d kinetic_energy %.6e J\n", n,
              sys.pair_contact_count(), sys.wall_contact_count(), sys.kinetic_energy());
  auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  const double c0 = cpu_now();
  const auto t0 = std::chrono::steady_clock::now();
  sys.run(steps, bench::bench_time_step);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_now() - c0;
  const dem::EnergyBook e = sys.energy();
  double zmin = 1e300;
  for (const auto& x : sys.particles().position) zmin = std::min(zmin, x.z());
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("step %d: particles %d pair_contacts %d wall_contacts %d kinetic_energy %.6e J "
              "(translation %.6e, rotation %.6e) zmin %.6e m\n",
              steps, n, sys.pair_contact_count(), sys.wall_contact_count(), e.kinetic(),
              e.kinetic_translation, e.kinetic_rotation, zmin);
  std::printf("threads %d loop_time %.3f s cpu_time %.3f s particle_steps_per_s %.4g neighbour_builds %d "
              "peak_rss %.1f MiB (%.0f B/particle)\n",
              sys.threads(), wall, cpu, double(n) * steps / wall, sys.neighbour_builds(),
              ru.ru_maxrss / 1024.0, ru.ru_maxrss * 1024.0 / n);
}

}  // namespace

void add_bench_options(CLI::App* c) {
  auto o = std::make_shared<BenchOptions>();
  c->add_option("workload", o->workload, "lattice (W1) or settle (W2)")
      ->required()
      ->check(CLI::IsMember({"lattice", "settle"}));
  c->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, 1024));
  c->add_option("--steps", o->steps, "time steps (default 5000 lattice, 20000 settle)")->check(CLI::Range(1, 100000000));
  c->add_option("--data", o->data, "particle data file (default data/w1.data or data/w2.data)");
  c->callback([o] { run_bench(*o); });
}

void add_bench_command(CLI::App& app) {
  add_bench_options(app.add_subcommand("bench", "Run a DEM peer benchmark workload (W1 lattice, W2 settle)"));
}

}  // namespace flexmem::apps
