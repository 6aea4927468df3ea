#include "app/limits.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>

#include <fmt/format.h>

#include "app/scenario/options.hpp"

namespace runout::app {

namespace {

// Length of the profile's ground polyline between stations a and b (a <= b) [m].
double ground_length(const profiles::Profile& p, double a, double b) {
  double len = 0.0;
  for (std::size_t k = 0; k + 1 < p.x.size(); ++k) {
    const double x0 = std::max(a, p.x[k]), x1 = std::min(b, p.x[k + 1]);
    if (!(x1 > x0)) continue;
    const double slope = (p.z[k + 1] - p.z[k]) / (p.x[k + 1] - p.x[k]);
    len += (x1 - x0) * std::hypot(1.0, slope);
  }
  return len;
}

// 12345678 -> "12 345 678" (the counts in the messages are large).
std::string grouped(double v) {
  if (!std::isfinite(v) || std::abs(v) >= 1e18) return fmt::format("{:.3g}", v);
  std::string digits = fmt::format("{}", std::llround(v));
  std::string out;
  const std::size_t lead = digits[0] == '-' ? 1 : 0;
  for (std::size_t i = 0; i < digits.size(); ++i) {
    if (i > lead && (digits.size() - i) % 3 == 0) out += ' ';
    out += digits[i];
  }
  return out;
}

std::string bytes_text(double b) {
  if (b >= 0x1p40) return fmt::format("{:.3g} TiB", b / 0x1p40);
  if (b >= 0x1p30) return fmt::format("{:.3g} GiB", b / 0x1p30);
  if (b >= 0x1p20) return fmt::format("{:.3g} MiB", b / 0x1p20);
  return fmt::format("{} bytes", grouped(b));
}

// "in FILE" when there is a scenario file, else how to get one.
std::string where_to_raise(const std::filesystem::path& scenario, const std::string& key) {
  return scenario.empty()
             ? fmt::format("run with a scenario file and set {} there", key)
             : fmt::format("raise {} in {}", key, scenario.string());
}

}  // namespace

double estimated_disks(double area_m2, double r_min_m, double r_max_m, double porosity) {
  const double mean_r2 = (r_min_m * r_min_m + r_min_m * r_max_m + r_max_m * r_max_m) / 3.0;
  return area_m2 * (1.0 - porosity) / (std::numbers::pi * mean_r2);
}

ParticleEstimate estimate_particles(const profiles::Profile& profile,
                                    const profiles::SlopeOptions& so) {
  ParticleEstimate e;
  const auto& pk = so.packing;
  e.source_area_m2 = so.soil_thickness_m * std::max(0.0, so.x_end_m - so.x_begin_m);
  const double body_end = so.erodible_bed_m > 0.0 ? so.erodible_to_m : so.x_end_m;
  if (so.erodible_bed_m > 0.0)
    e.bed_area_m2 = so.erodible_bed_m * std::max(0.0, so.erodible_to_m - so.x_end_m);
  e.particles = estimated_disks(e.source_area_m2 + e.bed_area_m2, pk.r_min_m, pk.r_max_m,
                                pk.target_porosity);
  if (so.rough_base && pk.r_min_m > 0.0)
    e.base_disks = ground_length(profile, so.x_begin_m, body_end) / (2.0 * pk.r_min_m);
  e.particles += e.base_disks;
  return e;
}

void check_particle_limit(const std::filesystem::path& scenario, const std::string& what,
                          double estimate, std::int64_t limit, const std::string& detail) {
  // NaN (a degenerate size) is left to the geometry checks that follow.
  if (!(estimate > static_cast<double>(limit))) return;
  const std::string file = scenario.empty() ? std::string() : scenario.string() + ": ";
  throw LimitError(fmt::format(
      "{}{}: about {} particles ({}) exceed run.max_particles = {} (memory: about {} bytes "
      "per particle, so about {}); {} if the machine has the memory, or use larger particles "
      "(dmin_m, dmax_m) or a smaller soil body",
      file, what, grouped(estimate), detail, grouped(static_cast<double>(limit)),
      grouped(kRunBytesPerParticle), bytes_text(kRunBytesPerParticle * estimate), where_to_raise(scenario, "run.max_particles")));
}

void check_transect_particles(const std::filesystem::path& scenario, const std::string& id,
                              const profiles::Profile& profile, const profiles::SlopeOptions& so,
                              std::int64_t limit) {
  const ParticleEstimate e = estimate_particles(profile, so);
  std::string detail = fmt::format("soil body {:.4g} m^2", e.source_area_m2);
  if (e.bed_area_m2 > 0.0) detail += fmt::format(" + erodible bed {:.4g} m^2", e.bed_area_m2);
  detail += fmt::format(" at porosity {:.3g} in disks of {:.3g}-{:.3g} m diameter",
                        so.packing.target_porosity, 2.0 * so.packing.r_min_m,
                        2.0 * so.packing.r_max_m);
  if (e.base_disks > 0.0) detail += fmt::format(", {} rough-base disks", grouped(e.base_disks));
  check_particle_limit(scenario, "transect '" + id + "'", e.particles, limit, detail);
}

std::size_t max_snapshots(const scenario::Scenario& sc) {
  return sc.output.snapshot_times_s.size() + 2;
}

double estimated_run_bytes(const scenario::Scenario& sc, const run::TransectInput& in) {
  run::TransectSetup su;
  try {
    su = run::setup_transect(sc, in);
  } catch (const std::exception&) {
    return 0.0;
  }
  const double n = estimate_particles(in.profile, su.slope).particles;
  return n * (kRunBytesPerParticle +
              static_cast<double>(max_snapshots(sc)) * kSnapshotMemoryBytesPerParticle);
}

void check_run_limits(const scenario::Scenario& sc, const std::vector<run::TransectInput>& inputs) {
  std::vector<std::string> problems;
  for (const run::TransectInput& in : inputs) {
    run::TransectSetup su;
    try {
      su = run::setup_transect(sc, in);
    } catch (const std::exception&) {
      continue;  // reported when the transect's turn comes (failure isolation of batches)
    }
    try {
      check_transect_particles(sc.file, in.id, in.profile, su.slope, sc.run.max_particles);
    } catch (const LimitError& e) {
      problems.emplace_back(e.what());
      continue;
    }
    const double n = estimate_particles(in.profile, su.slope).particles;
    const double snaps = static_cast<double>(max_snapshots(sc));
    const double bytes = snaps * n * kSnapshotFileBytesPerParticle;
    if (bytes > static_cast<double>(sc.output.max_snapshot_bytes))
      problems.push_back(fmt::format(
          "{}: transect '{}': its snapshots would take about {} ({} snapshots: t = 0, {} "
          "output.snapshot_times_s and the final state, x about {} particles x {} bytes in "
          "run.h5; in memory {} bytes each until written), more than "
          "output.max_snapshot_bytes = {}; {}, or give fewer output.snapshot_times_s",
          sc.file.string(), in.id, bytes_text(bytes), grouped(snaps),
          sc.output.snapshot_times_s.size(), grouped(n), kSnapshotFileBytesPerParticle,
          kSnapshotMemoryBytesPerParticle,
          grouped(static_cast<double>(sc.output.max_snapshot_bytes)),
          where_to_raise(sc.file, "output.max_snapshot_bytes")));
  }
  if (problems.empty()) return;
  std::string msg;
  for (const auto& p : problems) msg += (msg.empty() ? "" : "\n") + p;
  throw LimitError(msg);
}

void check_raster_cells(const scenario::Scenario& sc, double nx, double ny,
                        const std::string& grid_text) {
  const double cells = nx * ny;
  if (!(cells > static_cast<double>(sc.map.max_raster_cells))) return;
  throw LimitError(fmt::format(
      "{}: {} gives {} x {} = {} raster cells, more than map.max_raster_cells = {} (memory: "
      "about {} bytes per cell, so about {}); {} if the machine has the memory, or use a "
      "larger map.cell_size_m",
      sc.file.string(), grid_text, grouped(nx), grouped(ny), grouped(cells),
      grouped(static_cast<double>(sc.map.max_raster_cells)), kMapBytesPerCell, bytes_text(kMapBytesPerCell * cells),
      where_to_raise(sc.file, "map.max_raster_cells")));
}

std::int64_t default_limit(const std::string& key) {
  for (const auto& section : scenario::scenario_schema())
    for (const auto& o : section.options)
      if (o.key == key) return std::get<std::int64_t>(o.default_value);
  throw std::logic_error("no scenario option " + key);
}

}  // namespace runout::app
