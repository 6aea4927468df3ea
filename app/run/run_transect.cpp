#include "app/run/run_transect.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "app/run/checkpoint.hpp"
#include "app/run/static_watch.hpp"
#include "app/run/trigger.hpp"

namespace runout::run {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

#ifndef RUNOUT_SOURCE_ID
#define RUNOUT_SOURCE_ID "unknown"
#endif
constexpr const char* kSourceId = RUNOUT_SOURCE_ID;  // the code's revision (app/CMakeLists.txt)

// FNV-1a, 64 bit: stable across builds and platforms (std::hash is not specified).
std::string fnv1a_hex(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}

// Disks that leave the domain (over an end wall, or through the terrain: a numerical
// failure) are frozen where they are (an absorbing boundary) and counted, so that they neither
// fall for ever nor stretch the neighbour grid. Returns the kinetic energy removed [J].
double freeze_escaped(core::Simulation& sim, double x_begin, double x_end, double y_floor,
                      std::size_t& count) {
  core::Particles& p = sim.particles_mutable();
  double removed = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0.0) continue;
    if (p.x[i] >= x_begin && p.x[i] <= x_end && p.y[i] >= y_floor) continue;
    removed += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
               0.5 * p.omega[i] * p.omega[i] / p.inv_inertia[i];
    p.vx[i] = p.vy[i] = p.omega[i] = 0.0;
    p.inv_mass[i] = p.inv_inertia[i] = 0.0;
    ++count;
  }
  return removed;
}

// Stop once the kinetic energy has stayed below this fraction of its peak for this many
// consecutive records (a rearranging deposit dips through low energy at turning points).
constexpr std::uint64_t kQuietRecords = 5;

}  // namespace

bool finished_with(const std::filesystem::path& dir, const std::string& digest,
                   nlohmann::json& transect) {
  std::ifstream in(dir / "transect.json");
  if (!in) return false;
  try {
    in >> transect;
  } catch (const std::exception&) {
    return false;
  }
  return transect.value("digest", "") == digest;
}

bool outputs_incomplete(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::exists(dir / kOutputsIncomplete, ec);
}

std::string run_digest(const scenario::Scenario& sc, const std::string& transect_id) {
  nlohmann::json j = sc.resolved;
  // Options that do not change the numbers: where results go, limits, thread count (results
  // do not depend on it), checkpoint interval, the map (made from the runs afterwards) and
  // the ensemble (each member is a scenario of its own, with its own digest).
  // The other output options (records, stations, snapshots, thresholds) do change them.
  if (j.contains("output")) {
    j["output"].erase("directory");
    j["output"].erase("max_snapshot_bytes");
  }
  if (j.contains("run")) j["run"].erase("threads");
  if (j.contains("run")) j["run"].erase("checkpoint_every_s");
  if (j.contains("run")) j["run"].erase("max_particles");
  j.erase("map");
  j.erase("ensemble");
  return fnv1a_hex(j.dump() + "#" + transect_id + "#runout 0.1.0#" + kSourceId);
}

TransectRun run_transect(const scenario::Scenario& sc, const TransectInput& input,
                         const std::filesystem::path& dir, const RunControl& control) {
  const auto t0 = Clock::now();
  TransectRun r;
  r.id = input.id;
  r.input = input;
  r.setup = setup_transect(sc, input);
  const TransectSetup& su = r.setup;
  auto report = [&](const std::string& stage, double t, double rate, double eta) {
    if (control.progress) control.progress({r.id, stage, t, sc.run.duration_s, rate, eta});
  };

  report("packing", 0.0, 0.0, -1.0);
  r.slope = profiles::build_slope(input.profile, su.slope);

  const std::string digest = run_digest(sc, r.id);
  const std::filesystem::path ckpt = dir / "checkpoint.h5";
  std::optional<CheckpointHeader> header;
  if (control.resume && std::filesystem::exists(ckpt)) {
    CheckpointHeader h = read_checkpoint_header(ckpt);
    if (h.digest == digest) header = std::move(h);
  }
  r.resumed = header.has_value();

  core::MaterialTable run_table;
  run_table.add(su.material);
  core::Settings st;
  st.law = su.law;
  st.dt = sc.run.dt_s;
  st.dt_safety = sc.run.dt_safety;
  st.gravity_y = -sc.run.gravity_m_s2;
  st.local_damping = sc.run.local_damping;
  // The list must hold every pair within the bond gap (core::Simulation::install_bonds).
  st.skin = std::max(sc.run.skin_m > 0.0 ? sc.run.skin_m : 0.2 * su.slope.packing.r_max_m,
                     su.bond_gap_m);

  double rmax = 0.0;
  for (double rad : r.slope.particles.radius) rmax = std::max(rmax, rad);
  // Settling (profiles::settle): the packing takes up its weight as a holding material
  // (friction run.settle_fric, rolling friction run.settle_rr_fric), as a slope that has
  // stood for years carries its weight; then the true material takes over, its bonds
  // installed stress-free on the settled packing (paper Table 3 gap; PFC practice: bring
  // the packing to equilibrium, then bond it), and a quasi-static dry hold shows whether the
  // slope stands with its own strength before any trigger.
  profiles::SettleOptions so = su.settle;
  so.settings = st;
  so.bond_gap_m = su.bond_gap_m;
  so.hold_time_s = sc.run.dry_hold_s;
  so.holding_fric = sc.run.settle_fric;
  so.holding_rr_fric = sc.run.settle_rr_fric;
  const std::vector<double> packed_x = r.slope.particles.x;  // by id
  if (!r.resumed) report("settling", 0.0, 0.0, -1.0);
  profiles::SettledSlope settled =
      r.resumed ? profiles::SettledSlope{core::Simulation(r.slope.particles, r.slope.walls, run_table,
                                                          profiles::settle_settings(so, rmax)),
                                         {}}
                : profiles::settle(r.slope, run_table, so);
  core::Simulation& sim = settled.sim;
  // Sleeping is a runout-stage option (settling runs without it); a resumed run restores
  // the sleep state with the checkpoint below.
  {
    core::SleepOptions sl;
    sl.enabled = sc.run.sleep;
    sl.speed_m_s = sc.run.sleep_speed_m_s;
    sl.steps = sc.run.sleep_steps;
    sl.force_ratio = sc.run.sleep_force_ratio;
    sim.set_sleep(sl);
  }
  if (!r.resumed) {
    r.settle = settled.report;
    r.settle_worst_from_m = packed_x.at(r.settle.max_displacement_id);
    // The pre-trigger state, by id, for the figures.
    const core::Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      r.slope.particles.x[p.id[i]] = p.x[i];
      r.slope.particles.y[p.id[i]] = p.y[i];
    }
  }

  RecorderOptions ro;
  ro.x_begin_m = input.profile.x.front();
  ro.x_end_m = input.profile.x.back();
  ro.spacing_m = sc.output.station_spacing_m > 0.0 ? sc.output.station_spacing_m
                                                   : 2.0 * su.slope.packing.r_max_m;
  ro.porosity = su.porosity;
  ro.density_kg_m3 = su.material.density;
  ro.arrival_threshold_m = sc.output.arrival_threshold_m;
  ro.moving_speed_m_s = sc.output.moving_speed_m_s;
  ro.source_toe_m = su.slope.erodible_bed_m > 0.0 ? su.slope.erodible_to_m : su.slope.x_end_m;

  CheckpointHeader h;
  StaticWatch still(sc.run.stop_static_s);  // restored with the checkpoint when resumed
  if (!r.resumed) {
    r.recorder.emplace(ro, r.slope.ground, sim.particles());
    h.digest = digest;
    h.numbers = {{"bonds_installed", static_cast<double>(r.settle.bonds_installed)},
                 {"dry_hold_displacement_m", r.settle.hold_displacement_m},
                 {"stands_dry", r.settle.stands ? 1.0 : 0.0},
                 {"settle_converged", r.settle.converged ? 1.0 : 0.0},
                 {"settle_steps", static_cast<double>(r.settle.steps)},
                 {"settle_max_displacement_m", r.settle.max_displacement_m},
                 {"dry_hold_limit_m", r.settle.hold_limit_m},
                 {"settle_true_displacement_m", r.settle.true_displacement_m},
                 {"settle_true_limit_m", r.settle.true_limit_m},
                 {"settle_worst_from_m", r.settle_worst_from_m},
                 {"t_trigger_s", sim.time()},
                 {"list_builds_at_trigger", static_cast<double>(sim.stats().rebuilds)}};
  } else {
    h = *header;
    r.recorder.emplace(ro, r.slope.ground, sim.particles());
    read_checkpoint(ckpt, [&](core::StateVisitor& v) {
      sim.visit_state(v);
      r.recorder->visit_state(v);
      still.visit_state(v);
    });
    r.slope.particles.x = r.recorder->x0();  // the pre-trigger state, by id
    r.slope.particles.y = r.recorder->y0();
    r.settle.bonds_installed = static_cast<std::size_t>(h.numbers["bonds_installed"]);
    r.settle.hold_displacement_m = h.numbers["dry_hold_displacement_m"];
    r.settle.stands = h.numbers["stands_dry"] != 0.0;
    r.settle.converged = h.numbers["settle_converged"] != 0.0;
    r.settle.steps = static_cast<std::uint64_t>(h.numbers["settle_steps"]);
    r.settle.max_displacement_m = h.numbers["settle_max_displacement_m"];
    r.settle.hold_limit_m = h.numbers["dry_hold_limit_m"];
    r.settle.true_displacement_m = h.numbers["settle_true_displacement_m"];
    r.settle.true_limit_m = h.numbers["settle_true_limit_m"];
    r.settle_worst_from_m = h.numbers["settle_worst_from_m"];
  }
  const double prior_wall_s = r.resumed ? header->settle_wall_s : 0.0;
  Recorder& rec = *r.recorder;

  TriggerDriver trigger(sc.trigger, r.slope, std::max(su.slope.soil_thickness_m, su.slope.erodible_bed_m), su.porosity);
  r.trigger = trigger.description();

  // Step counts of the records and snapshots (integers, so a resumed run meets the same ones).
  const double dt = sim.dt();  // restored with the checkpoint when resumed
  r.dt_s = dt;
  const auto every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(sc.output.record_every_s / dt)));
  const auto total = static_cast<std::uint64_t>(std::ceil(sc.run.duration_s / dt - 1e-9));
  std::vector<std::uint64_t> snap_steps{0};
  for (double ts : sc.output.snapshot_times_s)
    snap_steps.push_back(std::min(total, static_cast<std::uint64_t>(std::llround(ts / dt))));

  // Lowest place a disk can be: under the lowest ground by the soil and bed depth and the
  // rough base, with a margin of 5 largest diameters.
  double z_min = 1e300;
  for (double z : r.slope.ground.z) z_min = std::min(z_min, z);
  const double y_floor = z_min - std::max(su.slope.soil_thickness_m, su.slope.erodible_bed_m) - 10.0 * rmax;
  r.escaped = static_cast<std::size_t>(h.numbers["escaped"]);
  r.escaped_kinetic_J = h.numbers["escaped_kinetic_J"];
  std::uint64_t step = h.step, next_snap = h.next_snapshot, quiet = h.quiet;
  const double ckpt_every = control.checkpoint_every_s >= 0.0 ? control.checkpoint_every_s
                                                              : sc.run.checkpoint_every_s;
  auto last_ckpt = Clock::now();
  const auto loop_start = Clock::now();
  // The list builds since the trigger (the count is part of the kernel's state).
  const auto builds_before = static_cast<std::uint64_t>(h.numbers["list_builds_at_trigger"]);
  const std::uint64_t step_start = step;
  auto t_after = [&] { return static_cast<double>(step) * dt; };
  auto write_ckpt = [&] {
    h.step = step;
    h.next_snapshot = next_snap;
    h.quiet = quiet;
    h.settle_wall_s = prior_wall_s + seconds_since(t0);
    write_checkpoint(ckpt, h, [&](core::StateVisitor& v) {
      sim.visit_state(v);
      rec.visit_state(v);
      still.visit_state(v);
    });
    last_ckpt = Clock::now();
  };
  if (!r.resumed) {
    trigger.apply(sim, 0.0);
    rec.record(sim, 0.0);
  }
  r.stop_reason = "duration";
  while (true) {
    while (next_snap < snap_steps.size() && snap_steps[next_snap] == step) {
      rec.snapshot(sim, t_after());
      ++next_snap;
    }
    if (step >= total) break;
    if (control.stop_after_steps > 0 && step >= step_start + control.stop_after_steps) {
      r.stop_reason = "step limit";
      break;
    }
    // Up to the next record, snapshot, step limit or the end in one call: run() keeps a
    // team of threads in one parallel region from one list build to the next, where the
    // scene allows it, and gives the same numbers as that many step()s. One step at a time
    // while the trigger ramps (it acts between steps).
    std::uint64_t k = 1;
    if (trigger.ramping(t_after())) {
      trigger.apply(sim, t_after());
    } else {
      k = std::min(every - step % every, total - step);
      if (next_snap < snap_steps.size()) k = std::min(k, snap_steps[next_snap] - step);
      if (control.stop_after_steps > 0) k = std::min(k, step_start + control.stop_after_steps - step);
    }
    sim.run(k);
    step += k;
    if (step % every == 0) {
      const std::size_t before = r.escaped;
      r.escaped_kinetic_J += freeze_escaped(sim, ro.x_begin_m, ro.x_end_m, y_floor, r.escaped);
      if (r.escaped > before) {
        h.numbers["escaped"] = static_cast<double>(r.escaped);
        h.numbers["escaped_kinetic_J"] = r.escaped_kinetic_J;
      }
      rec.record(sim, t_after());
      const double ke = rec.series().ke_translational_J.back() + rec.series().ke_rotational_J.back();
      if (sc.run.stop_ke_fraction > 0.0 && t_after() >= 1.0 && !trigger.ramping(t_after()) &&
          ke < sc.run.stop_ke_fraction * rec.peak_kinetic_J())
        ++quiet;
      else
        quiet = 0;
      if (quiet >= kQuietRecords) {
        r.stop_reason = "at rest";
        rec.snapshot(sim, t_after());  // the deposit
        break;
      }
      if (still.is_static(step, dt, t_after() >= 1.0 && !trigger.ramping(t_after()),
                          rec.series().flowing.back(), rec.series().bonds.back(), sim.particles())) {
        r.stop_reason = "static";
        rec.snapshot(sim, t_after());
        break;
      }
      if ((step / every) % 10 == 0) {
        const double wall = seconds_since(loop_start);
        const double rate = wall > 0.0 ? static_cast<double>(step - step_start) / wall : 0.0;
        report("running", t_after(), rate, rate > 0.0 ? static_cast<double>(total - step) / rate : -1.0);
      }
      if (ckpt_every > 0.0 && seconds_since(last_ckpt) >= ckpt_every) write_ckpt();
    }
  }
  r.runout_wall_s = seconds_since(loop_start);
  r.fell_asleep = sim.stats().fell_asleep;
  r.woke = sim.stats().woke;
  r.skin_m = sim.settings().skin;
  r.list_builds = sim.stats().rebuilds - builds_before;
  r.cell_size_m = sim.stats().cell_size_m;
  r.steps = step;
  r.simulated_s = t_after();
  r.complete = r.stop_reason != "step limit";
  if (!r.complete) write_ckpt();
  else rec.finish(sim);  // the caller removes the checkpoint once the outputs are written
  r.final_energy = sim.energy();
  for (const core::BondBreak& b : sim.bond_breaks()) (b.mode == 1 ? r.bond_breaks_tension : r.bond_breaks_shear) += 1;
  // Settled (pre-trigger) particle positions stay in r.slope.particles for the figures; the
  // final state is the last snapshot.
  if (rec.snapshots().empty() || rec.snapshots().back().time_s != r.simulated_s) rec.snapshot(sim, r.simulated_s);
  r.wall_s = prior_wall_s + seconds_since(t0);
  return r;
}

}  // namespace runout::run
