// `runout prepare SCENARIO --out DIR` (or `--profile CSV` with flags): a cross-section to
// what the kernel simulates. Reads the profile, simplifies it, builds the soil body over the
// source stretch, packs it with disks, settles it under gravity (dry) and reports whether it
// stands. Writes walls.csv, particles.csv, walls.gpkg, slope.h5, slope.png and prepare.json.
#include "app/cmd_prepare.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <nlohmann/json.hpp>

#include "app/io/geopackage.hpp"   // io outputs (walls.gpkg)
#include "app/io/hdf5_slope.hpp"   // io outputs (slope.h5)
#include "app/io/section_png.hpp"  // io outputs (slope.png)
#include "app/limits.hpp"
#include "app/output_files.hpp"
#include "app/scenario/scenario.hpp"
#include "core/material.hpp"
#include "profiles/profile_csv.hpp"
#include "profiles/slope.hpp"

namespace runout::app {

namespace {

struct PrepareOptions {
  std::string scenario;  ///< scenario file; when given, it supplies everything below
  std::string profile;
  std::string out;
  double from_m = 0.0;
  double to_m = 210.0;
  double soil_thickness_m = 1.6;
  double dmin_m = 0.6;
  double dmax_m = 1.0;
  double porosity = 0.15;
  std::uint64_t seed = 1;
  int threads = 0;
  bool settle = true;
  double settle_local_damping = 0.7;
  profiles::SettleOptions settle_opt;      ///< holding material, hold time and damping
  std::vector<double> zone_breaks_deg{15.0, 25.0, 35.0};
  double grid_column_m = 10.0;
  double grid_row_m = 0.5;
  std::optional<core::Material> material;  ///< from the scenario; else table3_unbonded()
  std::vector<std::string> unsupported;    ///< material parts the kernel cannot model yet
  double bond_gap_m = 0.0;                 ///< > 0: install parallel bonds before settling
  bool rough_base = false;                 ///< fixed disks under the base (SlopeOptions)
  double simplify_tolerance_m = 0.0;       ///< 0 = a tenth of the smallest radius
  double end_wall_height_m = 5.0;          ///< [m]
  double erodible_bed_m = 0.0;             ///< erodible bed depth beyond the source [m]
  double erodible_to_m = 0.0;              ///< [m]
  std::string material_note = "paper Table 3 without the parallel bond (bonds are not modelled yet)";
  std::string transect_id;  ///< the scenario's transect, for messages
  std::filesystem::path scenario_file;  ///< absolute, for messages
  std::int64_t max_particles = default_limit("run.max_particles");  ///< the scenario's run.max_particles
};

// Table 3 of the paper ('linear pbond' field parameters) without the bond, which the
// kernel does not model yet: density 1570 kg/m3, emod 20 MPa, kratio 2, fric 0.3,
// dp_nratio 0.2.
core::Material table3_unbonded() {
  core::Material m;
  m.name = "malin_field_unbonded";
  m.density = 1570.0;
  m.emod = 20e6;
  m.kratio = 2.0;
  m.fric = 0.3;
  m.dp_nratio = 0.2;
  m.dp_sratio = 0.0;
  return m;
}

// Everything `prepare` needs from a scenario file: its first transect (a CSV profile),
// [slope], the slope's material and [run].
PrepareOptions from_scenario(const PrepareOptions& cli) {
  const scenario::Scenario sc = scenario::load_scenario(cli.scenario);
  if (!sc.slope) throw std::runtime_error(cli.scenario + ": has no [slope] section to prepare");
  if (sc.transects.empty()) throw std::runtime_error(cli.scenario + ": has no [[transects]]");
  const scenario::Transect& t = sc.transects.front();
  if (!t.csv)
    throw std::runtime_error(cli.scenario + ": transect '" + t.id +
                             "' is a DEM line; sample it first with `runout transect` and name "
                             "the CSV it writes");
  PrepareOptions o = cli;
  o.profile = t.csv->string();
  const scenario::Slope& sl = *sc.slope;
  o.from_m = sl.source_from_m;
  o.to_m = sl.source_to_m;
  o.soil_thickness_m = sl.soil_thickness_m;
  o.zone_breaks_deg = sl.zone_breaks_deg;
  o.grid_column_m = sl.grid_column_m;
  o.grid_row_m = sl.grid_row_m;
  o.rough_base = sl.rough_base;
  o.simplify_tolerance_m = sl.simplify_tolerance_m;
  o.end_wall_height_m = sl.end_wall_height_m;
  if (sl.erodible_bed_m > 0.0) {
    if (sl.erodible_from_m != sl.source_to_m)
      throw std::runtime_error(cli.scenario + ": slope.erodible_from_m = " +
                               std::to_string(sl.erodible_from_m) +
                               " m: the bed must start where the source ends (source_to_m = " +
                               std::to_string(sl.source_to_m) + " m); a detached bed is not supported yet");
    if (!sl.erodible_to_m)
      throw std::runtime_error(cli.scenario + ": slope.erodible_to_m is needed for the bed");
    o.erodible_bed_m = sl.erodible_bed_m;
    o.erodible_to_m = *sl.erodible_to_m;
  }
  const scenario::MaterialSpec& ms = sc.material(sl.material);
  o.dmin_m = ms.dmin_m;
  o.dmax_m = ms.dmax_m;
  o.porosity = ms.porosity;
  o.seed = sc.run.seed;
  o.transect_id = t.id;
  o.scenario_file = sc.file;
  o.max_particles = sc.run.max_particles;
  o.settle_local_damping = sc.run.settle_local_damping;
  o.settle_opt.holding_fric = sc.run.settle_fric;
  o.settle_opt.holding_rr_fric = sc.run.settle_rr_fric;
  o.settle_opt.hold_time_s = sc.run.dry_hold_s;
  o.settle_opt.settings.local_damping = sc.run.local_damping;
  o.settle_opt.settings.gravity_y = -sc.run.gravity_m_s2;
  if (cli.threads == 0) o.threads = sc.run.threads;
  const scenario::KernelMaterial km = scenario::to_kernel(ms);
  if (km.law != core::ContactLaw::Linear)
    throw std::runtime_error(cli.scenario + ": material '" + ms.name +
                             "': prepare settles with the linear law; got another law");
  o.material = km.material;
  o.unsupported = km.unsupported;
  if (ms.bonded()) o.bond_gap_m = ms.gap_m;
  o.material_note = "material '" + ms.name + "' of " + cli.scenario;
  return o;
}

int run_prepare(const PrepareOptions& cli) {
  const PrepareOptions o = cli.scenario.empty() ? cli : from_scenario(cli);
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const auto t0 = std::chrono::steady_clock::now();
  const profiles::Profile profile = profiles::read_profile_csv(o.profile);
  profiles::SlopeOptions so;
  so.x_begin_m = o.from_m;
  so.x_end_m = o.to_m;
  so.use_profile_bedrock = false;
  so.soil_thickness_m = o.soil_thickness_m;
  so.packing.r_min_m = 0.5 * o.dmin_m;
  so.packing.r_max_m = 0.5 * o.dmax_m;
  so.packing.target_porosity = o.porosity;
  so.packing.seed = o.seed;
  so.zone_breaks_deg = o.zone_breaks_deg;
  so.grid_column_m = o.grid_column_m;
  so.grid_row_m = o.grid_row_m;
  so.rough_base = o.rough_base;
  so.simplify_tolerance_m = o.simplify_tolerance_m;
  so.end_wall_height_m = o.end_wall_height_m;
  so.erodible_bed_m = o.erodible_bed_m;
  so.erodible_to_m = o.erodible_to_m;
  const core::Material material = o.material ? *o.material : table3_unbonded();
  so.density = material.density;
  // Refused before packing if the particle count would exhaust memory (app/limits.hpp).
  check_transect_particles(o.scenario_file, o.scenario.empty() ? o.profile : o.transect_id, profile,
                           so, o.max_particles);
  profiles::PackedSlope slope = profiles::build_slope(profile, so);
  const double t_pack = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  core::MaterialTable mats;
  mats.add(material);
  nlohmann::json report = {
      {"profile", o.profile},
      {"profile_provenance", profile.comments},
      {"erodible_bed", {{"from_m", o.to_m}, {"to_m", o.erodible_to_m}, {"depth_vertical_m", o.erodible_bed_m},
                        {"particles", std::count(slope.layer.begin(), slope.layer.end(), 1)}}},
      {"soil_body", {{"from_m", o.from_m}, {"to_m", o.to_m}, {"area_m2", slope.body.area_m2},
                     {"soil_thickness_vertical_m", o.soil_thickness_m},
                     {"min_thickness_m", slope.body.min_thickness_m}}},
      {"ground_simplification", {{"max_perpendicular_deviation_m", slope.ground_deviation.perpendicular_m},
                                 {"max_vertical_deviation_m", slope.ground_deviation.vertical_m}}},
      {"packing", {{"particles", slope.particles.size()}, {"porosity", slope.packing.porosity},
                   {"target_porosity", slope.packing.target_porosity},
                   {"within_tolerance", slope.packing.within_tolerance},
                   {"max_overlap_ratio", slope.packing.max_overlap_ratio},
                   {"note", slope.packing.note}, {"seconds", t_pack}}},
      {"material", o.material_note},
      {"material_parts_not_modelled", o.unsupported},
  };
  if (o.settle) {
    profiles::SettleOptions st = o.settle_opt;
    st.local_damping = o.settle_local_damping;
    st.bond_gap_m = o.bond_gap_m;
    const auto t1 = std::chrono::steady_clock::now();
    const profiles::SettleReport r = profiles::settle(slope, mats, st).report;
    report["settle"] = {{"converged", r.converged}, {"stands_dry", r.stands}, {"steps", r.steps},
                        {"simulated_s", r.time_s}, {"kinetic_J", r.kinetic_J},
                        {"threshold_J", r.threshold_J},
                        {"max_displacement_m", r.max_displacement_m},
                        {"true_material_max_displacement_m", r.true_displacement_m},
                        {"displacement_limit_m", r.true_limit_m},
                        {"hold_displacement_m", r.hold_displacement_m},
                        {"hold_limit_m", r.hold_limit_m},
                        {"holding_material", {{"fric_at_least", st.holding_fric},
                                              {"rr_fric_at_least", st.holding_rr_fric}}},
                        {"bonds_installed", r.bonds_installed},
                        {"bonds_intact", r.bonds_intact},
                        {"bond_breaks_after_bonding", {{"tension", r.breaks_tension}, {"shear", r.breaks_shear}}},
                        {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count()}};
  }

  const std::filesystem::path dir(o.out);
  make_output_dir(dir);
  write_atomically(dir / "walls.csv", [&](std::ostream& f) {
    f << "# wall polylines of " << o.profile << " (x, y in m)\nwall,vertex,x_m,y_m\n";
    f << std::setprecision(10);
    for (int k = 0; k < slope.walls.polyline_count(); ++k)
      for (int v = slope.walls.first_vertex[k]; v < slope.walls.first_vertex[k + 1]; ++v)
        f << k << ',' << v - slope.walls.first_vertex[k] << ',' << slope.walls.vx[v] << ','
          << slope.walls.vy[v] << '\n';
  });
  write_atomically(dir / "particles.csv", [&](std::ostream& f) {
    f << "# packed" << (o.settle ? " and settled" : "") << " slope of " << o.profile
      << "\nid,x_m,y_m,radius_m,zone,grid_column,grid_row\n";
    f << std::setprecision(10);
    const auto& p = slope.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      f << p.id[i] << ',' << p.x[i] << ',' << p.y[i] << ',' << p.radius[i] << ','
        << slope.zone[i] << ',' << slope.grid_column[i] << ',' << slope.grid_row[i] << '\n';
  });
  // --- io outputs: walls.gpkg, slope.h5, slope.png (app/io/, docs/outputs.md) ---
  io::SlopeProvenance prov;
  prov.profile = o.profile;
  prov.profile_notes = profile.comments;
  prov.soil_thickness_m = o.soil_thickness_m;
  prov.r_min_m = so.packing.r_min_m;
  prov.r_max_m = so.packing.r_max_m;
  prov.seed = o.seed;
  prov.density_kg_m3 = so.density;
  prov.settled = o.settle;
  prov.zone_breaks_deg = so.zone_breaks_deg;
  prov.grid_column_m = so.grid_column_m;
  prov.grid_row_m = so.grid_row_m;
  const io::SlopeData data = io::slope_data(slope, std::move(prov));
  io::write_walls_gpkg(dir / "walls.gpkg", data);
  io::write_slope_h5(dir / "slope.h5", data);
  io::write_section_png(dir / "slope.png", data);
  // --- end io outputs ---
  write_atomically(dir / "prepare.json", [&](std::ostream& f) { f << report.dump(2) << '\n'; });
  std::cout << report.dump(2) << "\nwrote " << (dir / "walls.csv").string() << ", "
            << (dir / "particles.csv").string() << ", " << (dir / "walls.gpkg").string() << ", "
            << (dir / "slope.h5").string() << ", " << (dir / "slope.png").string() << ", "
            << (dir / "prepare.json").string() << "\n";
  return 0;
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto o = std::make_shared<PrepareOptions>();
  auto* cmd = app.add_subcommand(
      "prepare", "A profile to walls and a packed, settled slope (walls.csv, particles.csv, "
                 "walls.gpkg, slope.h5, slope.png, prepare.json; see docs/outputs.md)");
  auto* scn = cmd->add_option("scenario", o->scenario,
                              "scenario file (TOML; see `runout help scenario`): supplies the "
                              "profile, source stretch, soil thickness, material and seed")
                  ->check(CLI::ExistingFile);
  cmd->add_option("--profile", o->profile, "profile CSV (station and elevation columns with units), without a scenario")
      ->check(CLI::ExistingFile)
      ->excludes(scn);
  cmd->add_option("--out", o->out, "output folder")->required();
  cmd->add_option("--from", o->from_m, "soil body start station [m]")->capture_default_str();
  cmd->add_option("--to", o->to_m, "soil body end station [m]")->capture_default_str();
  cmd->add_option("--soil-thickness", o->soil_thickness_m,
                  "vertical soil thickness [m] (GSI: 1.5-1.6 m failed at Malin)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--dmin", o->dmin_m, "smallest particle diameter [m]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--dmax", o->dmax_m, "largest particle diameter [m]")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--porosity", o->porosity, "target 2D porosity [-] (paper Table 3: 0.15)")
      ->check(CLI::Range(0.05, 0.6))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "packing seed")->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0 = all)")->check(CLI::Range(0, 1024));
  cmd->add_flag("!--no-settle", o->settle, "skip settling under gravity");
  cmd->add_flag("--rough-base", o->rough_base,
                "fixed disks under the base, for the soil to interlock and bond with");
  cmd->callback([o]() {
    if (o->scenario.empty() && o->profile.empty())
      throw CLI::ValidationError("prepare", "give a SCENARIO file or --profile CSV");
    if (o->dmin_m > o->dmax_m)
      throw CLI::ValidationError("--dmin", "dmin " + std::to_string(o->dmin_m) +
                                               " m exceeds dmax " + std::to_string(o->dmax_m) + " m");
    throw CLI::RuntimeError(run_prepare(*o));
  });
}

}  // namespace runout::app
