#include "app/run/transect_setup.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "app/cmd_transect.hpp"  // sanitise()
#include "profiles/profile_csv.hpp"

namespace runout::run {

std::string map_transect_id(const std::string& transect_id, const std::string& line_name,
                            bool several_lines) {
  return several_lines ? transect_id + "_" + app::sanitise(line_name) : transect_id;
}

namespace {

// Throws if two transects have one id: their results would go to one folder (DIR/<id>).
// origins[k] says where in[k] comes from ("transect 'x' (FILE)", line_origin()).
void require_unique_ids(const std::vector<TransectInput>& in, const std::vector<std::string>& origins,
                        const std::string& scenario_file) {
  for (std::size_t a = 0; a < in.size(); ++a)
    for (std::size_t b = a + 1; b < in.size(); ++b)
      if (in[a].id == in[b].id)
        throw std::runtime_error(
            scenario_file + ": " + origins[a] + " and " + origins[b] + " both have the transect id '" +
            in[a].id + "', so their results would go to one folder; rename one of them (a line's "
            "name is used with every character but letters, digits, '-' and '_' replaced by '_')");
}

// The index of the one line of `lines` named `name`; throws naming the scenario, the
// transect and the lines file if none or several have it.
std::size_t line_named(const std::vector<profiles::Transect>& lines, const std::string& name,
                       const std::string& scenario_file, const std::string& transect_id,
                       const std::string& lines_file) {
  std::size_t found = lines.size(), count = 0;
  std::string names;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].name == name && count++ == 0) found = k;
    names += (names.empty() ? "" : ", ") + ("'" + lines[k].name + "'");
  }
  const std::string head = scenario_file + ": transect '" + transect_id + "': line_name = \"" + name + "\"";
  if (count == 0)
    throw std::runtime_error(head + " is not a line of " + lines_file + "; its lines are " + names);
  if (count > 1)
    throw std::runtime_error(head + " names " + std::to_string(count) + " lines of " + lines_file +
                             "; valid: a name that one line has (rename the others)");
  return found;
}

// "line 'NAME' of FILE (transect 'ID')", an origin for require_unique_ids().
std::string line_origin(const std::string& transect_id, const std::string& line_name,
                        const std::string& lines_file) {
  return "line '" + line_name + "' of " + lines_file + " (transect '" + transect_id + "')";
}

}  // namespace

std::vector<TransectInput> load_transects(const scenario::Scenario& sc, TransectKinds kinds) {
  std::vector<TransectInput> out;
  std::vector<std::string> origins;  // of out[k], for require_unique_ids()
  for (const scenario::Transect& t : sc.transects) {
    if (t.csv) {
      if (kinds == TransectKinds::dem_lines) continue;
      out.push_back({t.id, profiles::read_profile_csv(t.csv->string()), std::nullopt, {}});
      origins.push_back("transect '" + t.id + "' (" + t.csv->string() + ")");
      continue;
    }
    if (!t.dem || !t.lines)
      throw std::runtime_error(fmt::format("{}: transect '{}': needs csv, or dem and lines",
                                           sc.file.string(), t.id));
    profiles::TransectOptions to;
    to.spacing_m = t.spacing_m;
    std::vector<profiles::Transect> lines =
        profiles::sample_transects(t.dem->string(), t.lines->string(), to);
    std::vector<profiles::Transect> chosen;
    if (!t.line_name.empty())
      chosen.push_back(std::move(
          lines[line_named(lines, t.line_name, sc.file.string(), t.id, t.lines->string())]));
    else
      chosen = std::move(lines);
    for (auto& l : chosen) {
      TransectInput in;
      in.id = map_transect_id(t.id, l.name, t.line_name.empty() && chosen.size() > 1);
      in.profile = l.to_profile(t.dem->string());
      origins.push_back(line_origin(t.id, l.name, t.lines->string()));
      in.map_line = std::move(l);
      in.dem = *t.dem;
      out.push_back(std::move(in));
    }
  }
  require_unique_ids(out, origins, sc.file.string());
  return out;
}

TransectSetup setup_transect(const scenario::Scenario& sc, const TransectInput& t) {
  if (!sc.slope)
    throw std::runtime_error(sc.file.string() + ": has no [slope] section: nothing to simulate");
  const scenario::Slope& sl = *sc.slope;
  TransectSetup s;
  profiles::SlopeOptions& so = s.slope;
  so.x_begin_m = sl.source_from_m;
  so.x_end_m = sl.source_to_m;
  so.use_profile_bedrock = false;
  so.soil_thickness_m = sl.soil_thickness_m;
  so.zone_breaks_deg = sl.zone_breaks_deg;
  so.grid_column_m = sl.grid_column_m;
  so.grid_row_m = sl.grid_row_m;
  so.rough_base = sl.rough_base;
  so.simplify_tolerance_m = sl.simplify_tolerance_m;
  so.end_wall_height_m = sl.end_wall_height_m;
  so.open_end = sl.open_end;
  const double x_last = t.profile.x.empty() ? 0.0 : t.profile.x.back();
  if (sl.source_to_m > x_last)
    throw std::runtime_error(fmt::format("{}: slope.source_to_m = {} m is beyond the end of "
                                         "transect '{}' ({} m)", sc.file.string(),
                                         sl.source_to_m, t.id, x_last));
  // Stations grow downslope: the front is the largest station the flow reaches, and the
  // runout, the reach angle and the map's stations are measured that way. A profile whose
  // ground rises across the source was drawn (or listed) from the toe up, and would give a
  // run that goes the other way with every measure of it wrong.
  if (!t.profile.x.empty()) {
    const double z_from = profiles::interpolate(t.profile.x, t.profile.z, sl.source_from_m);
    const double z_to = profiles::interpolate(t.profile.x, t.profile.z, sl.source_to_m);
    if (z_to > z_from)
      throw std::runtime_error(fmt::format(
          "{}: transect '{}': the ground rises across the source, from z = {:.2f} m at "
          "slope.source_from_m = {} m to {:.2f} m at source_to_m = {} m; stations must grow "
          "downslope: draw the line from the crown down (or list the profile's stations so), "
          "and give the source along it",
          sc.file.string(), t.id, z_from, sl.source_from_m, z_to, sl.source_to_m));
  }
  if (sl.erodible_bed_m > 0.0) {
    if (sl.erodible_from_m != sl.source_to_m)
      throw std::runtime_error(fmt::format(
          "{}: slope.erodible_from_m = {} m: the bed must start where the source ends "
          "(source_to_m = {} m); a detached bed is not supported yet",
          sc.file.string(), sl.erodible_from_m, sl.source_to_m));
    so.erodible_bed_m = sl.erodible_bed_m;
    // Without erodible_to_m the bed runs to the last station but one (the end wall needs
    // room).
    so.erodible_to_m = sl.erodible_to_m ? *sl.erodible_to_m : x_last;
    if (so.erodible_to_m > x_last)
      throw std::runtime_error(fmt::format("{}: slope.erodible_to_m = {} m is beyond the end "
                                           "of transect '{}' ({} m)", sc.file.string(),
                                           so.erodible_to_m, t.id, x_last));
  }
  const scenario::MaterialSpec& ms = sc.material(sl.material);
  so.packing.r_min_m = 0.5 * ms.dmin_m;
  so.packing.r_max_m = 0.5 * ms.dmax_m;
  so.packing.target_porosity = ms.porosity;
  so.packing.seed = sc.run.seed;
  s.porosity = ms.porosity;
  const scenario::KernelMaterial km = scenario::to_kernel(ms);
  if (km.law != core::ContactLaw::Linear)
    throw std::runtime_error(fmt::format("{}: material '{}': slopes are simulated with the "
                                         "linear law (paper eqs. 4-5); this one uses another",
                                         sc.file.string(), ms.name));
  s.material = km.material;
  s.law = km.law;
  s.unsupported = km.unsupported;
  so.density = s.material.density;
  if (ms.bonded()) s.bond_gap_m = ms.gap_m;
  s.material_note = "material '" + ms.name + "' of " + sc.file.string();
  s.settle.local_damping = sc.run.settle_local_damping;
  s.settle.settings.gravity_y = -sc.run.gravity_m_s2;
  return s;
}

}  // namespace runout::run
