// Step cost of the kernel on a synthetic dam break: a slab of disks (d uniform in
// 0.6-1.0 m, rho = 1570) on a lattice, resting on a 30 degree incline against a back wall,
// with the Hooke law of bench/lammps/in.bench. No LAMMPS data needed: for quick checks of
// kernel changes (the dated comparison with LAMMPS is bench/kernel_vs_lammps.py).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <numbers>

#include "core/simulation.hpp"

namespace {

using namespace runout::core;

Simulation make_slab(int nx, int ny, bool rolling) {
  Particles p;
  std::uint64_t s = 12345;
  auto uniform = [&s]() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.add(0.5 + i + 0.5 * (j % 2), 0.5 + 0.87 * j, 0.3 + 0.2 * uniform(), 1570.0);
  Walls w;
  w.add_polyline({0.0, 0.0, 10.0 * nx}, {5.0 * ny, 0.0, 0.0});
  Material m;
  m.density = 1570.0;
  m.kn = 2e7;
  m.kt = 1e7;
  m.gamma_n = 100.0;
  m.gamma_t = 50.0;
  m.fric = 0.3;
  if (rolling) {
    m.kroll = 1e7;
    m.rr_fric = 0.1;
  }
  MaterialTable t;
  t.add(m);
  Settings st;
  st.law = ContactLaw::Hooke;
  st.dt = 2e-4;
  st.track_energy = false;
  const double th = 30.0 * std::numbers::pi / 180.0;
  st.gravity_x = 9.81 * std::sin(th);
  st.gravity_y = -9.81 * std::cos(th);
  Simulation sim(std::move(p), std::move(w), std::move(t), st);
  sim.run(500);  // let contacts form
  return sim;
}

void BM_Step(benchmark::State& state) {
  Simulation sim = make_slab(static_cast<int>(state.range(0)), 25, state.range(1) != 0);
  for (auto _ : state) sim.step();
  state.counters["particle_steps_per_s"] = benchmark::Counter(
      static_cast<double>(sim.particles().size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Step)->Args({200, 0})->Args({800, 0})->Args({800, 1})->Unit(benchmark::kMillisecond);

// Sleeping (core/sleep.cpp). (a) The dam break above with sleeping on: nothing is at rest, so
// this is the bookkeeping's cost. (b) A bed of nx x 10 disks (hexagonal rows) (PFC linear law, the Malin field
// material of paper Table 3) at rest on a floor, settled with local damping; with sleeping on,
// every disk sleeps before the timing starts (the counter 'asleep' says how many did): the
// most sleeping can save.
void BM_StepSleepOnDamBreak(benchmark::State& state) {
  Simulation sim = make_slab(static_cast<int>(state.range(0)), 25, false);
  SleepOptions o;
  o.enabled = true;
  sim.set_sleep(o);
  for (auto _ : state) sim.step();
  state.counters["asleep"] = static_cast<double>(sim.sleeping_count());
}
BENCHMARK(BM_StepSleepOnDamBreak)->Args({800})->Unit(benchmark::kMillisecond);

void BM_StepBedAtRest(benchmark::State& state) {
  const int nx = static_cast<int>(state.range(0));
  Particles p;
  std::uint64_t s = 777;
  auto uniform = [&s]() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < nx; ++i) p.add(0.5 + i + 0.5 * (j % 2), 0.5 + 0.87 * j, 0.45 + 0.05 * uniform(), 1570.0);
  Walls w;
  w.add_polyline({0.0, 0.0, nx + 0.6, nx + 0.6}, {12.0, 0.0, 0.0, 12.0});
  Material m;
  m.density = 1570.0;
  m.emod = 20e6;
  m.kratio = 2.0;
  m.fric = 0.3;
  m.dp_nratio = 0.2;
  MaterialTable t;
  t.add(m);
  Settings st;
  st.local_damping = 0.7;
  Simulation sim(std::move(p), std::move(w), std::move(t), st);
  sim.run(10000);
  sim.set_local_damping(0.0);
  if (state.range(1) != 0) {
    SleepOptions o;
    o.enabled = true;
    sim.set_sleep(o);
  }
  sim.run(3000);
  for (auto _ : state) sim.step();
  state.counters["asleep"] = static_cast<double>(sim.sleeping_count());
}
BENCHMARK(BM_StepBedAtRest)->Args({400, 0})->Args({400, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
