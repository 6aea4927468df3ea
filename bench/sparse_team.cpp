// A sparse scene on 1 thread and on a team: 5000 disks (radii 0.3-0.5 m) in a loose
// lattice, falling on a floor under gravity tilted by 30 degrees (hooke law, the kernel
// benchmark's constants), 3000 steps of 2e-4 s. It lists fewer than Settings::parallel_min
// pairs in most steps, so its pair pass runs on one thread while 5000 disks would split
// the other passes between the threads (docs/kernel.md, Threads). Prints, as JSON, the
// median over 5 alternating repetitions of the microseconds per step on 1 thread and on
// `threads`, and in how many steps the list held fewer than parallel_min pairs.
//   build/bin/runout_sparse_team [threads]   (default 2)
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "core/simulation.hpp"

namespace {

using namespace runout::core;

constexpr int kSteps = 3000;

std::unique_ptr<Simulation> make_scene() {
  Material m;
  m.density = 1570.0;  // kg/m^3
  m.kn = 2e7;          // N/m
  m.kt = 1e7;          // N/m
  m.gamma_n = 100.0;   // 1/s
  m.gamma_t = 50.0;    // 1/s
  m.fric = 0.3;
  MaterialTable table;
  table.add(m);
  Particles p;
  const int nx = 100, ny = 50;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.add(0.5 + 0.99 * i + 0.495 * (j % 2), 0.5 + 0.99 * 0.866 * j,
            0.3 + 0.2 * ((i * 7 + j * 3) % 5) / 4.0, m.density);
  Walls w;
  w.add_polyline({0.0, 0.0, 300.0}, {60.0, 0.0, 0.0});
  Settings s;
  s.dt = 2e-4;  // s
  s.law = ContactLaw::Hooke;
  s.max_initial_overlap = 0.05;
  auto sim = std::make_unique<Simulation>(p, w, table, s);
  sim->set_gravity(9.81 * 0.5, -9.81 * std::sqrt(0.75));  // m/s^2, 30 degrees
  return sim;
}

// Microseconds per step of kSteps steps on nt threads; counts the steps with a short list.
double us_per_step(int nt, int& short_steps) {
  omp_set_num_threads(nt);
  auto sim = make_scene();
  sim->prepare();
  const auto min_pairs = static_cast<std::size_t>(Settings{}.parallel_min);
  short_steps = 0;
  double seconds = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double t0 = omp_get_wtime();
    sim->step();
    seconds += omp_get_wtime() - t0;
    short_steps += sim->pairs().size() < min_pairs ? 1 : 0;
  }
  return seconds / kSteps * 1e6;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int nt = argc > 1 ? std::atoi(argv[1]) : 2;
  if (nt < 1 || nt > 1024) {
    std::fprintf(stderr, "error: threads = %s: expected an integer in [1, 1024]\n", argv[1]);
    return 2;
  }
  std::vector<double> one, team;
  int short_steps = 0;
  for (int rep = 0; rep < 5; ++rep) {
    one.push_back(us_per_step(1, short_steps));
    team.push_back(us_per_step(nt, short_steps));
  }
  std::printf("{\"particles\": 5000, \"steps\": %d, \"threads\": %d, \"us_per_step_1\": %.2f, "
              "\"us_per_step_team\": %.2f, \"steps_below_parallel_min_pairs\": %d}\n",
              kSteps, nt, median(one), median(team), short_steps);
  return 0;
}
