// `runout bench --data FILE --law hooke|rolling --steps N --threads T`
// Runs the scene of ../shared/bench/lammps/in.bench: a settled slab on a plane inclined at
// 30 degrees (tilted gravity), walls y = 0 and x = 0, dt = 2e-4 s, kn = 2e7 N/m,
// kt = 1e7 N/m, gamma_n = 100 1/s, gamma_t = 50 1/s, mu = 0.3; 'rolling' adds rolling
// resistance kr = 1e7 N/m, mu_r = 0.1 (LAMMPS 'rolling sds'). Prints one JSON object.
#include "app/cmd_bench.hpp"

#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/lammps_data.hpp"
#include "app/output_files.hpp"
#include "core/simulation.hpp"

namespace runout::app {

namespace {

struct BenchOptions {
  std::string data;
  std::string law = "hooke";
  std::uint64_t steps = 5000;
  int threads = 1;
  double skin = 0.0;
  double theta_deg = 30.0;
  double density = 1570.0;
  double pause_s = 0.5;
  std::string step_times;  // --step-times: file for the step clock (empty: none)
};

// Resident set now [bytes], from /proc/self/statm.
std::size_t current_rss_bytes() {
  std::ifstream statm("/proc/self/statm");
  std::size_t pages_total = 0, pages_resident = 0;
  statm >> pages_total >> pages_resident;
  return pages_resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
}

// Anonymous resident memory now [bytes] (heap and stacks; RssAnon of /proc/self/status):
// the resident set without the pages of mapped files (code of the executable and the
// libraries), which vary by ~1 MB from run to run with what the page cache holds.
std::size_t anon_rss_bytes() {
  std::ifstream status("/proc/self/status");
  std::string key;
  std::size_t kib = 0;
  while (status >> key) {
    if (key == "RssAnon:") {
      status >> kib;
      return kib * 1024;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;
}

double max_x(const core::Particles& p) {
  return p.size() ? *std::max_element(p.x.begin(), p.x.end()) : 0.0;
}

// The step clock (core::StepClock) as JSON, in seconds from the first step's start.
nlohmann::json step_times_json(const core::StepClock& c, const BenchOptions& o, std::size_t n) {
  const double t0 = c.step_start_s.empty() ? 0.0 : c.step_start_s.front();
  auto rel = [t0](const std::vector<double>& v) {
    std::vector<double> r(v.size());
    std::transform(v.begin(), v.end(), r.begin(), [t0](double t) { return t - t0; });
    return r;
  };
  return {{"particles", n},        {"law", o.law},
          {"threads", o.threads},  {"steps", c.step_start_s.size()},
          {"step_start_s", rel(c.step_start_s)},
          {"end_s", c.end_s - t0}, {"build_start_s", rel(c.build_start_s)},
          {"build_end_s", rel(c.build_end_s)}};
}

int run_bench(const BenchOptions& o) {
  if (!o.step_times.empty()) {  // before the run, not after it
    const auto dir = std::filesystem::absolute(o.step_times).parent_path();
    if (!std::filesystem::is_directory(dir))
      throw std::runtime_error("--step-times " + o.step_times + ": no folder " + dir.string() +
                               "; give a file in an existing folder");
  }
  const std::size_t rss_start = current_rss_bytes();
  const std::size_t anon_start = anon_rss_bytes();
  omp_set_num_threads(o.threads);
  core::Particles p;
  {
    const LammpsData d = read_lammps_data(o.data);
    p.reserve(d.atoms.size());
    for (const auto& a : d.atoms) {
      // The deck re-asserts 'set density/disc 1570': unit-thickness discs, m = rho pi r^2.
      const auto k = p.add(a.x, a.y, 0.5 * a.diameter, o.density);
      p.vx[k] = a.vx;
      p.vy[k] = a.vy;
      p.omega[k] = a.omega_z;
    }
  }
  const double y_top = p.size() ? *std::max_element(p.y.begin(), p.y.end()) : 0.0;
  const double x_end = max_x(p);
  core::Walls w;
  // The planes x = 0 and y = 0 of the deck as one polyline, long enough for the flow.
  w.add_polyline({0.0, 0.0, 4.0 * x_end + 100.0}, {4.0 * y_top + 100.0, 0.0, 0.0});

  core::Material m;
  m.name = o.law;
  m.density = o.density;
  m.kn = 2.0e7;
  m.kt = 1.0e7;
  m.gamma_n = 100.0;
  m.gamma_t = 50.0;  // 'granular ... linear_history kt 0.5': eta_t = 0.5 eta_n = 50 m_eff
  m.fric = 0.3;
  if (o.law == "rolling") {
    m.kroll = 1.0e7;
    m.rr_fric = 0.1;
  }
  core::MaterialTable mats;
  mats.add(m);

  core::Settings s;
  s.law = core::ContactLaw::Hooke;
  s.dt = 2.0e-4;
  s.skin = o.skin;
  s.track_energy = false;
  s.time_phases = true;
  s.time_steps = !o.step_times.empty();
  s.max_initial_overlap = 0.25;  // a slab settled under gravity by LAMMPS overlaps ~10 %
  const double th = o.theta_deg * std::numbers::pi / 180.0;
  s.gravity_x = 9.81 * std::sin(th);
  s.gravity_y = -9.81 * std::cos(th);

  core::Simulation sim(std::move(p), std::move(w), std::move(mats), s);
  const double x_start = max_x(sim.particles());
  sim.prepare();
  // The scene's memory is new here. On this project's 2-vCPU VMs a team of threads ran 2.3x
  // slower per step, in most list epochs, for the first 0.02-0.4 s after that, then at full
  // speed; a wait of 0.5 s before the timed steps removed it, whether sleeping or spinning
  // (5k disks, 2 threads; LAMMPS on 2 ranks showed no such start: bench/RESULTS.md,
  // 2026-12-23 night). Untimed, and no step is run: the numbers do not change.
  if (o.pause_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(o.pause_s));
  const auto t0 = std::chrono::steady_clock::now();
  sim.run(o.steps);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t n = sim.particles().size();
  // The kernel's arrays keep their capacity from build to build, so the anonymous memory
  // at the end, with the simulation alive, is its peak to within one array of n indices
  // (4 bytes a disk), which a list build frees after re-ordering and allocates at the next.
  const std::size_t anon_end = anon_rss_bytes();
  nlohmann::json out = {
      {"particles", n},
      {"steps", o.steps},
      {"seconds", seconds},
      {"particle_steps_per_second", static_cast<double>(n) * static_cast<double>(o.steps) / seconds},
      {"threads", o.threads},
      {"peak_memory_bytes", peak_rss_bytes()},
      {"baseline_memory_bytes", rss_start},
      {"anon_memory_bytes", anon_end},
      {"baseline_anon_memory_bytes", anon_start},
      {"max_x_start", x_start},
      {"max_x_end", max_x(sim.particles())},
      {"law", o.law},
      {"dt", sim.dt()},
      {"skin", s.skin},
      {"neighbor_rebuilds", sim.stats().rebuilds},
      {"pair_chunk_blocks", sim.stats().pair_chunk_blocks},
      {"seconds_rebuild", sim.stats().seconds_rebuild},
      {"seconds_drift", sim.stats().seconds_drift},
      {"seconds_forces", sim.stats().seconds_forces},
      {"team_steps_undone", sim.stats().team_steps_undone},
      {"pause_seconds", o.pause_s},
      {"pairs_listed", sim.pairs().size()},
      {"contacts_end", sim.contact_count()},
  };
  if (!o.step_times.empty())
    write_atomically(o.step_times,
                     [&](std::ostream& f) { f << step_times_json(sim.step_clock(), o, n).dump() << "\n"; });
  std::cout << out.dump() << "\n";
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto o = std::make_shared<BenchOptions>();
  auto* cmd = app.add_subcommand(
      "bench", "Kernel benchmark on a LAMMPS data file (the scene of bench/lammps/in.bench)");
  cmd->add_option("--data", o->data, "LAMMPS data file, atom_style sphere (from in.prep)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--law", o->law, "contact law: hooke (gran/hooke/history) or rolling "
                                   "(granular hooke + linear_history + rolling sds)")
      ->check(CLI::IsMember({"hooke", "rolling"}))
      ->capture_default_str();
  cmd->add_option("--steps", o->steps, "time steps to run")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, 1024))->capture_default_str();
  cmd->add_option("--pause", o->pause_s,
                  "seconds to wait, untimed, between setting the scene up and the timed steps "
                  "(the host's start transient on new memory: see bench/RESULTS.md); 0 = none")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  cmd->add_option("--skin", o->skin, "Verlet skin [m]; 0 = 0.2 x largest radius")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--step-times", o->step_times,
                  "write when each timed step started and each list build ran (JSON, seconds "
                  "from the first step) to this file: for bench/step_times.py");
  cmd->add_option("--theta", o->theta_deg, "incline angle [deg]")->check(CLI::Range(0.0, 89.0))->capture_default_str();
  cmd->callback([o]() { throw CLI::RuntimeError(run_bench(*o)); });
}

}  // namespace runout::app
