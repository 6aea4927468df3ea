// `runout map SCENARIO --out DIR`: per-transect envelopes back on the map (docs/maps.md).
// The scenario's DEM transects are sampled once (run::load_transects()) for each station's
// map position, the profile to run and the DEM's grid and CRS; maps/ does the rest.
#include "app/cmd_map.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <fmt/format.h>

#include "app/batch/ranks.hpp"
#include "app/batch/transect_batch.hpp"
#include "app/cmd_transect.hpp"
#include "app/ensemble/members.hpp"
#include "app/limits.hpp"
#include "app/run/run_transect.hpp"
#include "app/run/transect_setup.hpp"
#include "app/study/study.hpp"
#include "app/output_files.hpp"
#include "app/scenario/scenario.hpp"
#include "maps/envelopes.hpp"
#include "maps/exceedance.hpp"
#include "maps/grid.hpp"
#include "maps/intensity.hpp"
#include "maps/quicklook.hpp"
#include "maps/raster_io.hpp"
#include "maps/rasterise.hpp"
#include "maps/styles.hpp"
#include "maps/summary.hpp"
#include "maps/vectors.hpp"
#include "profiles/dem_transect.hpp"

#ifndef RUNOUT_DATA_DIR
#define RUNOUT_DATA_DIR "data"
#endif

#include "app/cmd_validate.hpp"

namespace runout::app {

namespace {

namespace fs = std::filesystem;

// The bundled intensity rules: $RUNOUT_DATA_DIR/intensity/..., else the source tree's data/.
fs::path default_rules() {
  const char* env = std::getenv("RUNOUT_DATA_DIR");
  const fs::path dir = env && *env ? fs::path(env) : fs::path(RUNOUT_DATA_DIR);
  return dir / "intensity" / "swiss-debris-flow.toml";
}

std::string g(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// The scenario's DEM transects, sampled once (run::load_transects()); CSV-only transects are
// reported and skipped.
std::vector<run::TransectInput> map_lines(const scenario::Scenario& sc, nlohmann::json& skipped) {
  for (const auto& t : sc.transects) {
    if (t.dem && t.lines) continue;
    const std::string why = "a CSV profile (" + (t.csv ? t.csv->string() : std::string("?")) +
                            ") has no map position; give dem + lines to map it";
    std::cout << "transect '" << t.id << "': skipped: " << why << "\n";
    skipped.push_back({{"id", t.id}, {"reason", why}});
  }
  return run::load_transects(sc, run::TransectKinds::dem_lines);
}

}  // namespace

EnsureTransectResults existing_results(const fs::path& dir, const std::string& scenario) {
  return [dir, scenario](const std::string& id) {
    const fs::path f = dir / id / "envelopes.csv";
    std::error_code ec;
    if (!fs::is_regular_file(f, ec))
      throw std::runtime_error("transect '" + id + "': no results: " + f.string() +
                               " does not exist; `runout run " + scenario + " --out " +
                               dir.string() + "` makes it");
    if (run::outputs_incomplete(dir / id))
      throw std::runtime_error("transect '" + id + "': results incomplete: " +
                               (dir / id / run::kOutputsIncomplete).string() +
                               " is there (its run stopped while writing its outputs); `runout run " +
                               scenario + " --out " + dir.string() + " --resume` runs it again");
    return f;
  };
}

namespace {

// What every map of a scenario shares: the mapped lines, the DEM, the grid and the rules.
struct MapSetup {
  std::vector<run::TransectInput> lines;  ///< each with its map_line
  fs::path dem;
  maps::Grid grid;
  fs::path rules_file;
  maps::IntensityRules rules;
};

MapSetup prepare_map(const scenario::Scenario& sc, nlohmann::json& skipped) {
  const scenario::MapOptions& mo = sc.map;
  MapSetup m;
  m.lines = map_lines(sc, skipped);
  const std::vector<run::TransectInput>& lines = m.lines;
  if (lines.empty())
    throw std::runtime_error(sc.file.string() + ": no transect with dem + lines, so nothing to "
                             "map (CSV profiles have no map position)");
  // (run::load_transects() refused two lines with one id.)
  for (const auto& l : lines)
    if (fs::weakly_canonical(l.dem) != fs::weakly_canonical(lines.front().dem))
      throw std::runtime_error(sc.file.string() + ": transects '" + lines.front().id + "' and '" +
                               l.id + "' are on different DEMs (" + lines.front().dem.string() +
                               ", " + l.dem.string() + "); one map needs one DEM");

  // The raster grid, checked against map.max_raster_cells before any transect is run or
  // any raster is allocated (app/limits.hpp). The cell count is computed in floating point
  // from the DEM's extent: an absurd cell size must not overflow the grid's int columns.
  m.dem = lines.front().dem;
  {
    const maps::Grid native = maps::grid_of_raster(m.dem, 0.0);
    double nx = native.nx, ny = native.ny;
    std::string from = "the grid of the DEM " + m.dem.string() + " (map.cell_size_m = 0)";
    if (mo.cell_size_m > 0.0) {
      nx = std::max(1.0, std::round(native.nx * native.dx_m / mo.cell_size_m));
      ny = std::max(1.0, std::round(native.ny * native.dy_m / mo.cell_size_m));
      from = "map.cell_size_m = " + g(mo.cell_size_m) + " m over the DEM " + m.dem.string() +
             " (" + g(native.nx * native.dx_m) + " m x " + g(native.ny * native.dy_m) + " m)";
    }
    check_raster_cells(sc, nx, ny, from);
  }
  m.rules_file = mo.intensity_rules ? *mo.intensity_rules : default_rules();
  m.rules = maps::load_intensity_rules(m.rules_file);
  m.grid = maps::grid_of_raster(m.dem, mo.cell_size_m);
  if (lines.front().map_line->crs != m.grid.crs_name)
    throw std::runtime_error(m.dem.string() + ": transects were walked in " +
                             lines.front().map_line->crs + ", not in the DEM's CRS " + m.grid.crs_name);
  return m;
}

// The envelopes of every mapped line, each station placed on its map line.
std::vector<maps::MapTransect> envelopes_on_map(const MapSetup& setup,
                                                const scenario::MapOptions& mo,
                                                const EnsureTransectResults& ensure) {
  std::vector<maps::MapTransect> mts;
  for (const auto& l : setup.lines) {
    const fs::path file = ensure(l.id);
    maps::MapTransect mt;
    mt.id = l.id;
    mt.envelope = maps::read_envelopes(file);
    const double thr = mt.envelope.arrival_threshold_m;
    if (std::abs(thr - mo.arrival_threshold_m) > 1e-9 * std::max(1.0, mo.arrival_threshold_m))
      throw std::runtime_error(file.string() + ": arrival_threshold_m = " + g(thr) +
                               " m, but the scenario's output.arrival_threshold_m is " +
                               g(mo.arrival_threshold_m) + " m; re-run `runout run` or set it");
    const profiles::Transect& line = *l.map_line;
    maps::place_stations(line.station_m, line.map_x, line.map_y, mt.envelope.station_m,
                         file.string() + " (line '" + line.name + "')", mt.x_m, mt.y_m);
    mts.push_back(std::move(mt));
  }
  return mts;
}

maps::RasteriseOptions rasterise_options(const scenario::MapOptions& mo) {
  maps::RasteriseOptions ro;
  ro.support_distance_m = mo.support_distance_m;
  ro.arrival_threshold_m = mo.arrival_threshold_m;
  return ro;
}

// The metadata every raster of the scenario's maps carries.
maps::Metadata map_metadata(const scenario::Scenario& sc, const MapSetup& setup) {
  const scenario::MapOptions& mo = sc.map;
  std::string ids;
  for (const auto& l : setup.lines) ids += (ids.empty() ? "" : ",") + l.id;
  return {
      {"RUNOUT_VERSION", "runout 0.1.0"},
      {"SCENARIO_FILE", sc.file.string()},
      {"SCENARIO_SHA256", maps::sha256_of_file(sc.file)},
      {"SITE", sc.site.name},
      {"TRANSECTS", ids},
      {"DEPTH_CONVENTION", "vertical"},
      {"DEPOSIT_DEPTH", "final surface minus pre-failure ground, measured vertically"},
      {"ARRIVAL_THRESHOLD_M", g(mo.arrival_threshold_m)},
      {"IMPACT_THRESHOLD_M", g(mo.impact_threshold_m)},
      {"DEPOSIT_THRESHOLD_M", g(mo.deposit_threshold_m)},
      {"SUPPORT_DISTANCE_M", g(mo.support_distance_m)},
      {"INTERPOLATION",
       "linear in CGAL Delaunay triangles of all transect stations; outside their hull the "
       "nearest point of the nearest transect; intensity class = max of contributing stations"},
      {"NODATA_MEANING", "not assessed (farther than SUPPORT_DISTANCE_M from every transect)"},
      {"ZERO_MEANING", "assessed, reached by no flow"},
      {"INTENSITY_RULES", setup.rules_file.string()},
      {"INTENSITY_SOURCE", setup.rules.source},
  };
}

// The maps of the scenario's own runs (the envelopes `ensure` gives) into dir; `skipped`
// lists the transects prepare_map skipped, for map.json.
int write_maps(const scenario::Scenario& sc, const MapSetup& setup, const nlohmann::json& skipped,
               const EnsureTransectResults& ensure, const fs::path& dir) {
  const scenario::MapOptions& mo = sc.map;
  nlohmann::json report;
  report["skipped"] = skipped;
  const fs::path& dem = setup.dem;
  const maps::Grid& grid = setup.grid;
  const maps::IntensityRules& rules = setup.rules;
  const fs::path& rules_file = setup.rules_file;
  const std::vector<maps::MapTransect> mts = envelopes_on_map(setup, mo, ensure);
  const maps::HazardRasters r = maps::rasterise(mts, grid, rules, rasterise_options(mo));

  // Metadata on every raster.
  const maps::Metadata md = map_metadata(sc, setup);
  make_output_dir(dir);
  struct Out {
    const char* file;
    const std::vector<double>* v;
    const char* description;
    const char* unit;
  };
  const Out outs[] = {
      {"deposit_depth", &r.deposit_depth_m,
       "deposit depth (final surface - pre-failure ground, vertical)", "m"},
      {"max_flow_height", &r.max_flow_height_m, "maximum flow height (vertical)", "m"},
      {"max_velocity", &r.max_velocity_m_s, "maximum flow velocity", "m/s"},
      {"max_pressure", &r.max_pressure_pa, "maximum pressure", "Pa"},
      {"arrival_time", &r.arrival_time_s,
       "arrival time (first flow height > ARRIVAL_THRESHOLD_M; -1 = never reached)", "s"},
      {"support", &r.support_m, "distance to the nearest transect", "m"},
  };
  for (const Out& o : outs) {
    maps::Metadata m = md;
    if (std::string(o.file) == "arrival_time")
      m.emplace_back("NEVER_REACHED", g(maps::kNeverReached));
    const fs::path tif = dir / (std::string(o.file) + ".tif");
    maps::write_float_raster(tif, grid, *o.v, o.description, o.unit, m);
    double vmax = 0.0;
    for (double x : *o.v) vmax = std::max(vmax, x);
    const std::string name = o.file;
    maps::write_ramp_qml(dir / (name + ".qml"), vmax, o.unit,
                         name == "arrival_time" ? maps::RampKind::Arrival
                         : name == "support"    ? maps::RampKind::Distance
                                                : maps::RampKind::Intensity);
    std::cout << tif.string() << ": " << o.description << " [" << o.unit << "], max " << g(vmax)
              << "\n";
  }
  const fs::path cls = dir / "intensity_class.tif";
  maps::write_class_raster(cls, grid, r.intensity, rules, "intensity class (" + rules.name + ")",
                           md);
  maps::write_class_qml(dir / "intensity_class.qml", rules);
  std::cout << cls.string() << ": intensity class by " << rules_file.string() << "\n";

  std::vector<maps::MarkerSpan> markers;
  for (const auto& m : sc.markers) markers.push_back({m.name, m.begin_m(), m.end_m()});
  std::vector<maps::TransectSummary> sums;
  for (const auto& m : mts)
    sums.push_back(maps::summarise(m.envelope, mo.impact_threshold_m, markers));
  const fs::path gpkg = dir / "runout_extent.gpkg";
  maps::write_extent_gpkg(gpkg, r, {mo.impact_threshold_m, mo.deposit_threshold_m}, mts, sums,
                          markers);
  std::cout << gpkg.string() << ": layers impact, deposit, transects\n";

  const std::vector<double> dem_z = maps::sample_raster(dem, grid);
  maps::QuicklookOptions qo;
  qo.title = "runout map: " + sc.site.name + " - deposit depth (vertical), " +
             std::to_string(mts.size()) + " transect(s)";
  qo.impact_threshold_m = mo.impact_threshold_m;
  const fs::path png = dir / "map.png";
  maps::write_quicklook_png(png, r, dem_z, mts, qo);
  std::cout << png.string() << ": quick-look figure\n";

  // map.json: what was mapped, for the record.
  report["scenario"] = sc.file.string();
  report["scenario_sha256"] = maps::sha256_of_file(sc.file);
  report["dem"] = dem.string();
  report["crs"] = grid.crs_name;
  report["grid"] = {{"nx", grid.nx}, {"ny", grid.ny}, {"cell_m", grid.dx_m}};
  report["assessed_cells"] = r.assessed_cells;
  report["intensity_rules"] = rules_file.string();
  report["options"] = sc.resolved.contains("map") ? sc.resolved["map"] : nlohmann::json{};
  auto num_or_null = [](double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); };
  for (std::size_t t = 0; t < mts.size(); ++t) {
    const auto& s = sums[t];
    nlohmann::json j{{"id", mts[t].id},
                     {"stations", mts[t].envelope.size()},
                     {"runout_length_m", num_or_null(s.runout_length_m)},
                     {"drop_height_m", num_or_null(s.drop_height_m)},
                     {"tan_reach", num_or_null(s.tan_reach)},
                     {"max_deposit_m", s.max_deposit_m}};
    for (std::size_t k = 0; k < markers.size(); ++k)
      j["arrival_s"][markers[k].name] = num_or_null(s.marker_arrival_s[k]);
    report["transects"].push_back(j);
  }
  const fs::path js = dir / "map.json";
  write_atomically(js, [&](std::ostream& f) { f << report.dump(2) << "\n"; });
  std::cout << js.string() << ": " << r.assessed_cells << " cells assessed of " << grid.cells()
            << "\n";
  return 0;
}

}  // namespace

int run_map(const MapArgs& a, const EnsureTransectResults& ensure) {
  const scenario::Scenario sc = scenario::load_scenario(a.scenario);
  nlohmann::json skipped = nlohmann::json::array();
  const MapSetup setup = prepare_map(sc, skipped);
  return write_maps(sc, setup, skipped, ensure, a.out);
}

namespace {

struct BatchArgs {
  MapArgs map;
  bool quiet = false;
};

// The exceedance rasters of the ensemble members (maps/exceedance.hpp) and ensemble.json.
// `member_dirs[m][l]` is member m's results folder for mapped line l. Returns 0, or 1 when a
// member's envelopes cannot be read (then no ensemble file is written).
int write_ensemble_maps(const scenario::Scenario& sc, const MapSetup& setup,
                        const std::vector<ensemble::Member>& members,
                        const std::vector<std::vector<fs::path>>& member_dirs,
                        const fs::path& dir) {
  const scenario::MapOptions& mo = sc.map;
  maps::ExceedanceCounter counter(setup.rules, setup.grid.cells());
  nlohmann::json members_json = nlohmann::json::array();
  for (std::size_t m = 0; m < members.size(); ++m) {
    const auto& mb = members[m];
    const std::vector<maps::MapTransect> mts =
        envelopes_on_map(setup, mo, [&](const std::string& id) {
          for (std::size_t l = 0; l < setup.lines.size(); ++l)
            if (setup.lines[l].id == id) return member_dirs[m][l] / "envelopes.csv";
          throw std::logic_error("ensemble: no line " + id);
        });
    const maps::HazardRasters r = maps::rasterise(mts, setup.grid, setup.rules, rasterise_options(mo));
    counter.add(r.intensity);
    nlohmann::json j{{"member", mb.number}, {"label", mb.label}, {"assessed_cells", r.assessed_cells}};
    for (const auto& st : mb.settings) j["settings"][st.key] = st.value;
    std::size_t by_class[256] = {};
    for (std::uint8_t c : r.intensity) ++by_class[c];
    for (const auto& c : setup.rules.classes) j["cells_by_class"][c.name] = by_class[c.code];
    for (std::size_t l = 0; l < setup.lines.size(); ++l) {
      nlohmann::json t{{"id", setup.lines[l].id},
                       {"folder", member_dirs[m][l].lexically_relative(dir).string()}};
      // The marker figures of the run, when it wrote transect.json (runout run does).
      std::error_code ec;
      if (fs::exists(member_dirs[m][l] / "transect.json", ec)) {
        const study::TransectResult tr = study::read_transect_result(member_dirs[m][l]);
        for (const auto& mk : tr.markers)
          t["markers"][mk.name] = {
              {"deposit_depth_mean_m", std::isnan(mk.deposit_mean_m) ? nlohmann::json()
                                                                     : nlohmann::json(mk.deposit_mean_m)},
              {"arrival_s", std::isnan(mk.arrival_s) ? nlohmann::json() : nlohmann::json(mk.arrival_s)}};
        t["front_station_m"] = std::isnan(tr.front_station_m) ? nlohmann::json()
                                                                : nlohmann::json(tr.front_station_m);
      }
      j["transects"].push_back(t);
    }
    members_json.push_back(j);
  }

  maps::Metadata md = map_metadata(sc, setup);
  std::string vary;
  for (const auto& v : sc.ensemble->vary) vary += (vary.empty() ? "" : "; ") + v;
  md.emplace_back("ENSEMBLE_VARY", vary);
  md.emplace_back("ENSEMBLE_COMBINE", sc.ensemble->zip ? "zip (values paired in order)"
                                                       : "grid (every combination)");
  md.emplace_back("ENSEMBLE_MEMBERS", std::to_string(members.size()));
  md.emplace_back("ENSEMBLE_WEIGHTS", "equal");
  md.emplace_back("PROBABILITY", "members whose intensity class here is at least CLASS, over "
                                 "the members that assess the cell");
  nlohmann::json files = nlohmann::json::array();
  for (std::size_t k = 0; k < counter.codes().size(); ++k) {
    const std::uint8_t code = counter.codes()[k];
    const std::string name = setup.rules.class_name(code);
    const std::vector<double> p = counter.probability(k);
    maps::Metadata m = md;
    m.emplace_back("CLASS", name);
    m.emplace_back("CLASS_CODE", std::to_string(code));
    const std::string base = "exceedance_" + sanitise(name);
    const fs::path tif = dir / (base + ".tif");
    const std::string description = "probability that the intensity class is at least '" + name +
                                    "' (" + setup.rules.name + "), over " +
                                    std::to_string(members.size()) + " ensemble members";
    maps::write_float_raster(tif, setup.grid, p, description, "1", m);
    maps::write_ramp_qml(dir / (base + ".qml"), 1.0, "probability", maps::RampKind::Intensity);
    std::size_t any = 0, all = 0;
    for (double v : p) {
      if (v > 0.0) ++any;
      if (v >= 1.0) ++all;
    }
    files.push_back({{"file", tif.filename().string()}, {"class", name}, {"code", code},
                     {"cells_probability_above_0", any}, {"cells_probability_1", all}});
    std::cout << tif.string() << ": " << description << "; " << any << " cells > 0, " << all
              << " cells = 1\n";
  }
  nlohmann::json report{{"scenario", sc.file.string()},
                        {"vary", sc.ensemble->vary},
                        {"zip", sc.ensemble->zip},
                        {"weights", "equal"},
                        {"intensity_rules", setup.rules_file.string()},
                        {"members", members_json},
                        {"rasters", files}};
  const fs::path js = dir / "ensemble.json";
  write_atomically(js, [&](std::ostream& f) { f << report.dump(2) << "\n"; });
  std::cout << js.string() << ": " << members.size() << " members\n";
  return 0;
}

// `runout map`: the transects (and those of every ensemble member) are run first where no
// finished result with the same inputs is there, spread over the ranks of an MPI job; then
// rank 0 writes the maps, the ensemble's exceedance rasters and the validation.
int run_map_batch(const BatchArgs& args) {
  const MapArgs& a = args.map;
  const scenario::Scenario sc = scenario::load_scenario(a.scenario);
  const batch::Ranks rk = batch::ranks();
  const fs::path dir(a.out);
  // Everything is checked on every rank before anything runs (each rank reads the same
  // files, so each fails alike and none is left waiting).
  nlohmann::json skipped = nlohmann::json::array();
  const MapSetup setup = prepare_map(sc, skipped);
  const std::vector<ensemble::Member> members = ensemble::members_of(sc);

  const int threads = a.threads > 0 ? a.threads : sc.run.threads;
  if (threads > 0) {
    omp_set_num_threads(threads);
  } else if (rk.node_size > 1 && std::getenv("OMP_NUM_THREADS") == nullptr) {
    // No thread count given: the ranks on this machine share its cores, so that N ranks do
    // not each start a run per core. Open MPI's default binding already gives each rank
    // its own core (OpenMP then counts 1); with --bind-to none each would see them all.
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    const int share = static_cast<int>(std::max(1L, cores / rk.node_size));
    omp_set_num_threads(std::min(omp_get_max_threads(), share));
  }
  auto base = std::make_shared<const scenario::Scenario>(sc);

  // The jobs: the scenario's mapped lines, then each member's; a member's transect whose
  // inputs are the scenario's own (same digest) uses the scenario's folder.
  std::vector<batch::TransectJob> jobs;
  std::vector<std::vector<fs::path>> member_dirs(members.size());
  for (const auto& l : setup.lines) {
    const fs::path d = dir / l.id;
    std::error_code ec;
    // Made elsewhere (used as is): an envelopes.csv with no transect.json, unless a run of
    // this tool stopped while writing it (run::kOutputsIncomplete).
    const bool given = fs::exists(d / "envelopes.csv", ec) && !fs::exists(d / "transect.json", ec) &&
                       !run::outputs_incomplete(d);
    if (!given) jobs.push_back({l.id, base, l, d});
  }
  for (std::size_t m = 0; m < members.size(); ++m)
    for (const auto& l : setup.lines) {
      const auto& mb = members[m];
      if (run::run_digest(*mb.scenario, l.id) == run::run_digest(sc, l.id)) {
        member_dirs[m].push_back(dir / l.id);
        continue;
      }
      const fs::path d = dir / "ensemble" / mb.folder / l.id;
      member_dirs[m].push_back(d);
      jobs.push_back({fmt::format("member {}/{} ({}) {}", mb.number, members.size(), mb.label, l.id),
                      mb.scenario, l, d});
    }

  std::vector<batch::JobOutcome> outcomes;
  if (!a.no_run) {
    // Size limits of everything that will be simulated, before the first run (app/limits.hpp).
    for (const auto& j : jobs) {
      nlohmann::json done;
      if (!run::finished_with(j.dir, run::run_digest(*j.scenario, j.input.id), done))
        check_run_limits(*j.scenario, {j.input});
    }
    outcomes = batch::run_transect_jobs(jobs, args.quiet, a.jobs);
  }
  if (!rk.root()) return 0;  // rank 0 reports and writes the maps

  int rc = 0;
  std::vector<std::string> failed;
  for (std::size_t i = 0; i < outcomes.size(); ++i)
    if (!outcomes[i].ok) failed.push_back(jobs[i].label + ": " + outcomes[i].error);
  if (!failed.empty()) {
    std::cerr << "runout map: " << failed.size() << " of " << jobs.size()
              << " transect runs failed:\n";
    for (const auto& f : failed) std::cerr << "  " << f << "\n";
    rc = 1;
  }
  auto base_failed = [&] {
    for (std::size_t i = 0; i < outcomes.size(); ++i)
      if (!outcomes[i].ok && jobs[i].scenario == base) return true;
    return false;
  };
  if (base_failed()) {
    std::cerr << "runout map: the scenario's own transects did not all finish: no map written\n";
    return 1;
  }
  rc = std::max(rc, write_maps(sc, setup, skipped, existing_results(dir, a.scenario), dir));
  if (!members.empty()) {
    if (!failed.empty()) {
      std::cerr << "runout map: ensemble members did not all finish: no exceedance raster "
                   "written (the probabilities would leave members out)\n";
      rc = 1;
    } else {
      rc = std::max(rc, write_ensemble_maps(sc, setup, members, member_dirs, dir));
    }
  }
  if (rc == 0 && sc.map.field_file) {
    ValidateArgs v;
    v.dir = a.out;
    v.field = sc.map.field_file->string();
    v.options.deposit_threshold_m = sc.map.deposit_threshold_m;
    v.options.impact_threshold_m = sc.map.impact_threshold_m;
    rc = run_validate(v);
  }
  return rc;
}

}  // namespace

void add_map_command(CLI::App& app) {
  auto a = std::make_shared<BatchArgs>();
  auto* cmd = app.add_subcommand(
      "map",
      "hazard maps from per-transect envelopes (DIR/<id>/envelopes.csv, made by `runout run`, "
      "or here first): COG rasters, runout_extent.gpkg, map.png, QGIS styles; with [ensemble], "
      "per-cell probabilities of exceeding each intensity class (docs/maps.md). The transects "
      "run first go side by side, one per thread (--jobs); under `mpirun -np N` they are "
      "spread over the N ranks");
  cmd->add_option("scenario", a->map.scenario,
                  "scenario file (TOML; transects with dem + lines are mapped, options in [map], "
                  "members in [ensemble])")
      ->required();
  cmd->add_option("--out", a->map.out,
                  "results folder: reads DIR/<id>/envelopes.csv (members: "
                  "DIR/ensemble/<member>/<id>/), writes the maps")
      ->required();
  cmd->add_flag("--no-run", a->map.no_run,
                "use only the envelopes already in DIR; a missing one is an error (default: "
                "transects not simulated yet, or simulated with other inputs, are run first)");
  cmd->add_option("--threads", a->map.threads,
                  "OpenMP threads for transects run first (0 = the scenario's); with mpirun, "
                  "per rank")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--jobs", a->map.jobs,
                  "transect runs at once (per rank with mpirun), each on threads / jobs OpenMP "
                  "threads; 0 = auto: one per thread, fewer if memory is short. The maps do not "
                  "depend on it")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--quiet", a->quiet, "no progress output for the transects run first");
  cmd->callback([a]() { throw CLI::RuntimeError(run_map_batch(*a)); });
}

}  // namespace runout::app
