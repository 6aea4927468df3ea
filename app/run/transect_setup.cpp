#include "app/run/transect_setup.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "app/cmd_map.hpp"  // map_transect_id: run folders are named as the map names lines
#include "profiles/profile_csv.hpp"

namespace runout::run {

std::vector<TransectInput> load_transects(const scenario::Scenario& sc) {
  std::vector<TransectInput> out;
  std::vector<std::string> origins;  // of out[k], for app::require_unique_transect_ids()
  for (const scenario::Transect& t : sc.transects) {
    if (t.csv) {
      out.push_back({t.id, profiles::read_profile_csv(t.csv->string()), std::nullopt});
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
          lines[app::line_named(lines, t.line_name, sc.file.string(), t.id, t.lines->string())]));
    else
      chosen = std::move(lines);
    for (auto& l : chosen) {
      TransectInput in;
      in.id = app::map_transect_id(t.id, l.name, t.line_name.empty() && chosen.size() > 1);
      in.profile = l.to_profile(t.dem->string());
      origins.push_back(app::line_origin(t.id, l.name, t.lines->string()));
      in.map_line = std::move(l);
      out.push_back(std::move(in));
    }
  }
  std::vector<std::string> ids;
  for (const auto& in : out) ids.push_back(in.id);
  app::require_unique_transect_ids(ids, origins, sc.file.string());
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
