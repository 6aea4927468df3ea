// `runout transect --dem DEM --lines LINES --spacing S --out DIR`: samples the DEM along
// each line (profiles/dem_transect.hpp) and writes one profile CSV per line, which
// `runout prepare --profile` reads, and a GeoPackage of the sampled lines.
#include "app/cmd_transect.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <vector>

#include "app/io/geopackage.hpp"
#include "app/output_files.hpp"
#include "profiles/dem_transect.hpp"

namespace runout::app {

std::string sanitise(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_';
    s += ok ? c : '_';
  }
  return s.empty() ? "line" : s;
}

namespace {

// Unique ids in line order: the sanitised name, then _2, _3 ... for repeats.
std::vector<std::string> transect_ids(const std::vector<profiles::Transect>& ts) {
  std::vector<std::string> ids;
  std::set<std::string> used;
  for (const auto& t : ts) {
    const std::string base = sanitise(t.name);
    std::string id = base;
    for (int k = 2; used.count(id); ++k) id = base + "_" + std::to_string(k);
    used.insert(id);
    ids.push_back(id);
  }
  return ids;
}

void require_input(const std::string& path, const char* option, const char* what) {
  if (path.rfind("/vsi", 0) == 0) return;  // GDAL virtual file systems
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw std::runtime_error(path + ": " + what + " file does not exist (" + option + ")");
}

std::string f4(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  return buf;
}

void write_csv(std::ostream& f, const profiles::Transect& t, const std::string& id,
               const TransectArgs& a, const std::string& dem_crs) {
  f << "# runout transect: line '" << t.name << "' (id " << id << ") sampled from the DEM "
    << a.dem << "\n";
  if (t.utm_from_geographic)
    f << "# crs: " << t.crs << " (UTM zone " << io::utm_zone_label(t.crs)
      << "): the DEM is geographic (" << dem_crs
      << "), so the line was walked in the UTM zone of its centroid; stations, map_x_m and "
         "map_y_m are in "
      << t.crs << "\n";
  else
    f << "# crs: " << t.crs << " (the DEM's, projected): stations, map_x_m and map_y_m are in it\n";
  f << "# lines: " << a.lines << " ("
    << (a.layer.empty() ? std::string("first layer") : "layer '" + a.layer + "'") << ")\n";
  f << "# spacing_m: " << a.spacing_m << " (stations from the line's start, and its end at "
    << f4(t.station_m.back()) << " m)\n";
  f << "# z_m: band " << a.band
    << " of the DEM, bilinear between pixel centres (DEM units, metres assumed)\n";
  f << "station_m,map_x_m,map_y_m,z_m\n";
  // Four decimals (0.1 mm). The line's end may lie within 0.05 mm of the sample before it;
  // that sample is then left out, so that the printed stations stay strictly increasing.
  const std::size_t n = t.station_m.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (k + 2 == n && f4(t.station_m[k]) == f4(t.station_m[k + 1])) continue;
    f << f4(t.station_m[k]) << ',' << f4(t.map_x[k]) << ',' << f4(t.map_y[k]) << ','
      << f4(t.z_m[k]) << '\n';
  }
}

}  // namespace

int run_transect(const TransectArgs& a) {
  require_input(a.dem, "--dem", "DEM");
  require_input(a.lines, "--lines", "line layer");
  profiles::TransectOptions opt;
  opt.spacing_m = a.spacing_m;
  opt.layer = a.layer;
  opt.band = a.band;
  const std::vector<profiles::Transect> ts = profiles::sample_transects(a.dem, a.lines, opt);
  const std::vector<std::string> ids = transect_ids(ts);
  const std::string dem_crs = io::raster_crs(a.dem);

  const std::filesystem::path dir(a.out);
  make_output_dir(dir);
  for (std::size_t i = 0; i < ts.size(); ++i) {
    const auto file = dir / ("transect_" + ids[i] + ".csv");
    write_atomically(file, [&](std::ostream& f) { write_csv(f, ts[i], ids[i], a, dem_crs); });
    std::cout << file.string() << ": line '" << ts[i].name << "', " << ts[i].station_m.size()
              << " samples over " << f4(ts[i].station_m.back()) << " m in " << ts[i].crs << "\n";
  }
  const auto gpkg = dir / "transects.gpkg";
  io::write_transects_gpkg(gpkg, ts, ids, {a.dem, dem_crs, a.lines, a.spacing_m});
  std::cout << gpkg.string() << ": layer 'transects', " << ts.size() << " line(s)\n";
  return 0;
}

void add_transect_command(CLI::App& app) {
  auto a = std::make_shared<TransectArgs>();
  auto* cmd = app.add_subcommand(
      "transect",
      "DEM transects along lines: one profile CSV per line (transect_<id>.csv, readable by "
      "'runout prepare --profile') and the sampled lines (transects.gpkg)");
  cmd->add_option("--dem", a->dem,
                  "DEM raster, any GDAL format with a CRS (projected in metres, or geographic: "
                  "each line is then walked in the UTM zone of its centroid)")
      ->required();
  cmd->add_option("--lines", a->lines,
                  "line layer, any OGR format (GeoPackage, GeoJSON, Shapefile ...): one "
                  "LINESTRING (or MULTILINESTRING of one part) per transect, stations from its "
                  "first vertex (draw it from the top of the slope down: `runout run` refuses a "
                  "source whose ground rises); a 'name' field gives the id; a layer without CRS "
                  "is taken to be in the DEM's")
      ->required();
  cmd->add_option("--layer", a->layer, "layer of --lines to use (default: the first)");
  cmd->add_option("--band", a->band, "DEM band holding the elevations")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--spacing", a->spacing_m,
                  "station spacing along each line [m]; the line's end is always sampled")
      ->check(CLI::Range(0.001, 1.0e5))
      ->capture_default_str();
  cmd->add_option("--out", a->out,
                  "output folder (created): transect_<id>.csv per line and transects.gpkg")
      ->required();
  cmd->callback([a]() { throw CLI::RuntimeError(run_transect(*a)); });
}

}  // namespace runout::app
