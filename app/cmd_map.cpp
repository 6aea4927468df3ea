// `runout map SCENARIO --out DIR`: per-transect envelopes back on the map (docs/maps.md).
// The scenario's DEM transects are re-sampled (profiles::sample_transects) to get each
// station's map position and the DEM's grid and CRS; maps/ does the rest.
#include "app/cmd_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "app/cmd_transect.hpp"
#include "app/limits.hpp"
#include "app/output_files.hpp"
#include "app/scenario/scenario.hpp"
#include "maps/envelopes.hpp"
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

#include "app/cmd_run.hpp"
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

struct MappedLine {
  std::string id;
  profiles::Transect line;
  fs::path dem;
};

// Re-samples the scenario's DEM transects; CSV-only transects are reported and skipped.
std::vector<MappedLine> map_lines(const scenario::Scenario& sc, nlohmann::json& skipped) {
  std::vector<MappedLine> out;
  for (const auto& t : sc.transects) {
    if (!t.dem || !t.lines) {
      const std::string why = "a CSV profile (" + (t.csv ? t.csv->string() : std::string("?")) +
                              ") has no map position; give dem + lines to map it";
      std::cout << "transect '" << t.id << "': skipped: " << why << "\n";
      skipped.push_back({{"id", t.id}, {"reason", why}});
      continue;
    }
    profiles::TransectOptions opt;
    opt.spacing_m = t.spacing_m;
    std::vector<profiles::Transect> lines =
        profiles::sample_transects(t.dem->string(), t.lines->string(), opt);
    if (!t.line_name.empty()) {
      std::string names;
      for (auto& l : lines) {
        if (l.name == t.line_name) {
          out.push_back({map_transect_id(t.id, l.name, false), std::move(l), *t.dem});
          names.clear();
          break;
        }
        names += (names.empty() ? "" : ", ") + ("'" + l.name + "'");
      }
      if (!names.empty())
        throw std::runtime_error(sc.file.string() + ": transect '" + t.id + "': line_name '" +
                                 t.line_name + "' is not a line of " + t.lines->string() +
                                 "; its lines are " + names);
      continue;
    }
    const bool several = lines.size() > 1;
    for (auto& l : lines) {
      const std::string id = map_transect_id(t.id, l.name, several);
      out.push_back({id, std::move(l), *t.dem});
    }
  }
  return out;
}

}  // namespace

std::string map_transect_id(const std::string& transect_id, const std::string& line_name,
                            bool several_lines) {
  return several_lines ? transect_id + "_" + sanitise(line_name) : transect_id;
}

EnsureTransectResults existing_results(const fs::path& dir, const std::string& scenario) {
  return [dir, scenario](const std::string& id) {
    const fs::path f = dir / id / "envelopes.csv";
    std::error_code ec;
    if (!fs::is_regular_file(f, ec))
      throw std::runtime_error("transect '" + id + "': no results: " + f.string() +
                               " does not exist; `runout run " + scenario + " --out " +
                               dir.string() + "` makes it");
    return f;
  };
}

int run_map(const MapArgs& a, const EnsureTransectResults& ensure) {
  const scenario::Scenario sc = scenario::load_scenario(a.scenario);
  const scenario::MapOptions& mo = sc.map;
  const fs::path dir(a.out);
  nlohmann::json report;
  report["skipped"] = nlohmann::json::array();
  const std::vector<MappedLine> lines = map_lines(sc, report["skipped"]);
  if (lines.empty())
    throw std::runtime_error(sc.file.string() + ": no transect with dem + lines, so nothing to "
                             "map (CSV profiles have no map position)");
  for (std::size_t i = 0; i < lines.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (lines[i].id == lines[k].id)
        throw std::runtime_error(sc.file.string() + ": two mapped lines get the id '" +
                                 lines[i].id + "' ('" + lines[k].line.name + "' and '" +
                                 lines[i].line.name + "'); rename a line or a transect");
  for (const auto& l : lines)
    if (fs::weakly_canonical(l.dem) != fs::weakly_canonical(lines.front().dem))
      throw std::runtime_error(sc.file.string() + ": transects '" + lines.front().id + "' and '" +
                               l.id + "' are on different DEMs (" + lines.front().dem.string() +
                               ", " + l.dem.string() + "); one map needs one DEM");

  // The raster grid, checked against map.max_raster_cells before any transect is run or
  // any raster is allocated (app/limits.hpp). The cell count is computed in floating point
  // from the DEM's extent: an absurd cell size must not overflow the grid's int columns.
  const fs::path dem = lines.front().dem;
  {
    const maps::Grid native = maps::grid_of_raster(dem, 0.0);
    double nx = native.nx, ny = native.ny;
    std::string from = "the grid of the DEM " + dem.string() + " (map.cell_size_m = 0)";
    if (mo.cell_size_m > 0.0) {
      nx = std::max(1.0, std::round(native.nx * native.dx_m / mo.cell_size_m));
      ny = std::max(1.0, std::round(native.ny * native.dy_m / mo.cell_size_m));
      from = "map.cell_size_m = " + g(mo.cell_size_m) + " m over the DEM " + dem.string() + " (" +
             g(native.nx * native.dx_m) + " m x " + g(native.ny * native.dy_m) + " m)";
    }
    check_raster_cells(sc, nx, ny, from);
  }

  // Envelopes, with each station placed on its map line.
  std::vector<maps::MapTransect> mts;
  for (const auto& l : lines) {
    const fs::path file = ensure(l.id);
    maps::MapTransect mt;
    mt.id = l.id;
    mt.envelope = maps::read_envelopes(file);
    const double thr = mt.envelope.arrival_threshold_m;
    if (std::abs(thr - mo.arrival_threshold_m) > 1e-9 * std::max(1.0, mo.arrival_threshold_m))
      throw std::runtime_error(file.string() + ": arrival_threshold_m = " + g(thr) +
                               " m, but the scenario's output.arrival_threshold_m is " +
                               g(mo.arrival_threshold_m) + " m; re-run `runout run` or set it");
    maps::place_stations(l.line.station_m, l.line.map_x, l.line.map_y, mt.envelope.station_m,
                         file.string() + " (line '" + l.line.name + "')", mt.x_m, mt.y_m);
    mts.push_back(std::move(mt));
  }

  const fs::path rules_file = mo.intensity_rules ? *mo.intensity_rules : default_rules();
  const maps::IntensityRules rules = maps::load_intensity_rules(rules_file);
  const maps::Grid grid = maps::grid_of_raster(dem, mo.cell_size_m);
  if (lines.front().line.crs != grid.crs_name)
    throw std::runtime_error(dem.string() + ": transects were walked in " +
                             lines.front().line.crs + ", not in the DEM's CRS " + grid.crs_name);
  maps::RasteriseOptions ro;
  ro.support_distance_m = mo.support_distance_m;
  ro.arrival_threshold_m = mo.arrival_threshold_m;
  const maps::HazardRasters r = maps::rasterise(mts, grid, rules, ro);

  // Metadata on every raster.
  std::string ids;
  for (const auto& m : mts) ids += (ids.empty() ? "" : ",") + m.id;
  const maps::Metadata md{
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
      {"INTENSITY_RULES", rules_file.string()},
      {"INTENSITY_SOURCE", rules.source},
  };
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

void add_map_command(CLI::App& app) {
  auto a = std::make_shared<MapArgs>();
  auto* cmd = app.add_subcommand(
      "map",
      "hazard maps from per-transect envelopes (DIR/<id>/envelopes.csv, made by `runout run`): "
      "COG rasters, runout_extent.gpkg, map.png, QGIS styles (docs/maps.md)");
  cmd->add_option("scenario", a->scenario,
                  "scenario file (TOML; transects with dem + lines are mapped, options in [map])")
      ->required();
  cmd->add_option("--out", a->out, "results folder: reads DIR/<id>/envelopes.csv, writes the maps")
      ->required();
  cmd->add_flag("--no-run", a->no_run,
                "use only the envelopes already in DIR; a missing one is an error (default: "
                "transects not simulated yet, or simulated with other inputs, are run first)");
  cmd->add_option("--threads", a->threads, "OpenMP threads for transects run first (0 = the scenario's)")
      ->check(CLI::Range(0, 1024));
  cmd->callback([a]() {
    // Transects without results (or with results of other inputs) are run first.
    int rc = run_map(*a, a->no_run ? existing_results(a->out, a->scenario)
                                   : run_missing_transects(a->scenario, a->out, a->threads));
    const scenario::Scenario sc = scenario::load_scenario(a->scenario);
    if (rc == 0 && sc.map.field_file) {
      ValidateArgs v;
      v.dir = a->out;
      v.field = sc.map.field_file->string();
      v.options.deposit_threshold_m = sc.map.deposit_threshold_m;
      v.options.impact_threshold_m = sc.map.impact_threshold_m;
      rc = run_validate(v);
    }
    throw CLI::RuntimeError(rc);
  });
}

}  // namespace runout::app
