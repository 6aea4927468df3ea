#include "app/scenario/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "core/error.hpp"

namespace runout::scenario {
namespace {

std::string format_issues(const std::filesystem::path& file, const std::vector<Issue>& issues) {
  std::string out;
  const std::string name = file.string();
  const std::size_t shown = std::min(issues.size(), ScenarioError::kMaxShown);
  for (std::size_t i = 0; i < shown; ++i) {
    const Issue& is = issues[i];
    std::string where = name;
    if (is.line > 0) where += fmt::format(":{}:{}", is.line, is.column);
    if (i) out += '\n';
    out += where.empty() ? is.message : where + ": " + is.message;
  }
  if (issues.size() > shown)
    out += fmt::format("\n... and {} more problem{}", issues.size() - shown,
                       issues.size() - shown == 1 ? "" : "s");
  return out;
}

std::vector<Issue> sorted(std::vector<Issue> v) {
  std::stable_sort(v.begin(), v.end(), [](const Issue& a, const Issue& b) {
    return std::tie(a.line, a.column) < std::tie(b.line, b.column);
  });
  return v;
}

std::string num(double v) { return fmt::format("{}", v); }

/// Collects cross-field problems at the place of a key.
struct Checker {
  std::vector<Issue>& issues;

  void at(const SectionValues& sv, std::string_view leaf, std::string message) {
    Issue is = sv.place(leaf);
    is.message = std::move(message);
    issues.push_back(std::move(is));
  }
  void at_section(const SectionValues& sv, std::string message) {
    issues.push_back({sv.line(), sv.column(), std::move(message)});
  }
};

std::vector<std::string> material_names(const ParsedFile& pf) {
  std::vector<std::string> names;
  for (const auto& sv : pf.all("materials"))
    names.push_back(sv.path().substr(std::string_view("materials.").size()));
  return names;
}

/// Checks that `leaf` of `sv` names a material; returns whether it does.
bool check_material_ref(Checker& c, const SectionValues& sv, std::string_view leaf,
                        const std::string& name, const std::vector<std::string>& names) {
  if (!sv.ok(leaf) || std::find(names.begin(), names.end(), name) != names.end()) return true;
  const std::string defined = names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "));
  std::string msg = fmt::format("{}.{} = \"{}\": no such material; defined: {}", sv.path(), leaf,
                                name, defined);
  if (auto near = nearest(name, names); !near.empty())
    msg += fmt::format("; did you mean '{}'?", near);
  else
    msg += fmt::format("; add a [materials.{}] section", name);
  c.at(sv, leaf, std::move(msg));
  return false;
}

core::ContactLaw law_of(const std::string& s) {
  return s == "hooke" ? core::ContactLaw::Hooke : core::ContactLaw::Linear;
}

Trigger::Kind trigger_of(const std::string& s) {
  if (s == "phreatic_rise") return Trigger::Kind::PhreaticRise;
  if (s == "bond_degradation") return Trigger::Kind::BondDegradation;
  return Trigger::Kind::Saturation;
}

std::optional<std::filesystem::path> opt_path(const SectionValues& sv, std::string_view leaf) {
  std::string p = sv.text(leaf);
  if (p.empty()) return std::nullopt;
  return std::filesystem::path(p);
}

Site read_site(const SectionValues& sv, Checker& c) {
  Site s{sv.text("name"), sv.text("crs"), sv.text("description")};
  const std::string_view prefix = "EPSG:";
  const bool epsg = s.crs.size() > prefix.size() && s.crs.compare(0, prefix.size(), prefix) == 0 &&
                    std::all_of(s.crs.begin() + static_cast<std::ptrdiff_t>(prefix.size()),
                                s.crs.end(), [](unsigned char ch) { return std::isdigit(ch); });
  if (sv.ok("crs") && !s.crs.empty() && !epsg)
    c.at(sv, "crs", fmt::format("site.crs = \"{}\": not an EPSG code; valid: 'EPSG:<code>' "
                                "(e.g. 'EPSG:32643'), or '' for a local section", s.crs));
  return s;
}

Transect read_transect(const SectionValues& sv, Checker& c) {
  Transect t{sv.text("id"), opt_path(sv, "csv"), opt_path(sv, "dem"), opt_path(sv, "lines"),
             sv.text("line_name"), sv.number("spacing_m")};
  // The id names the transect's result folder, DIR/<id>: a plain name, so that no id
  // reaches outside DIR ("../x"), into a subfolder ("a/b") or DIR itself ("").
  const bool plain = !t.id.empty() && t.id.front() != '.' &&
                     std::all_of(t.id.begin(), t.id.end(), [](char ch) {
                       return std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '.';
                     });
  if (sv.ok("id") && !plain)
    c.at(sv, "id", fmt::format("{}.id = \"{}\": not a plain name; valid: letters, digits, '-', "
                               "'_' and '.', not first (it names the result folder DIR/<id>)",
                               sv.path(), t.id));
  const bool csv = sv.given("csv"), dem = sv.given("dem"), lines = sv.given("lines");
  if (csv && (dem || lines))
    c.at(sv, "csv", fmt::format("{}: give either csv, or dem + lines, not both", sv.path()));
  else if (!csv && !dem && !lines)
    c.at_section(sv, fmt::format("{}: no profile; give csv = \"file.csv\", or dem = \"...\" "
                                 "with lines = \"...\"", sv.path()));
  else if (!csv && dem != lines)
    c.at(sv, dem ? "dem" : "lines",
         fmt::format("{}: '{}' needs '{}' too (a DEM is sampled along lines)", sv.path(),
                     dem ? "dem" : "lines", dem ? "lines" : "dem"));
  if (csv && sv.given("spacing_m"))
    c.at(sv, "spacing_m",
         fmt::format("{}.spacing_m: applies to dem + lines only, not to a csv profile", sv.path()));
  return t;
}

MaterialSpec read_material(const SectionValues& sv, Checker& c) {
  MaterialSpec m;
  m.name = sv.path().substr(std::string_view("materials.").size());
  m.density_kg_m3 = sv.number("density_kg_m3");
  m.law = law_of(sv.text("law"));
  m.emod_pa = sv.number("emod_pa");
  m.kratio = sv.number("kratio");
  m.fric = sv.number("fric");
  m.dp_nratio = sv.number("dp_nratio");
  m.dp_sratio = sv.number("dp_sratio");
  m.rr_fric = sv.number("rr_fric");
  m.kn_n_m = sv.number("kn_n_m");
  m.kt_n_m = sv.number("kt_n_m");
  m.gamma_n_per_s = sv.number("gamma_n_per_s");
  m.gamma_t_per_s = sv.number("gamma_t_per_s");
  m.kroll_n_m = sv.number("kroll_n_m");
  m.pb_emod_pa = sv.number("pb_emod_pa");
  m.pb_kratio = sv.number("pb_kratio");
  m.pb_coh_pa = sv.number("pb_coh_pa");
  m.pb_ten_pa = sv.number("pb_ten_pa");
  m.pb_fa_deg = sv.number("pb_fa_deg");
  m.gap_m = sv.number("gap_m");
  m.arr_f0_n = sv.number("arr_f0_n");
  m.arr_d0_m = sv.number("arr_d0_m");
  m.dmin_m = sv.number("dmin_m");
  m.dmax_m = sv.number("dmax_m");
  m.porosity = sv.number("porosity");

  const std::string& p = sv.path();
  if (sv.ok("dmin_m") && sv.ok("dmax_m") && !(m.dmin_m < m.dmax_m))
    c.at(sv, "dmin_m", fmt::format("{}.dmin_m = {}: must be < dmax_m = {}; valid: "
                                   "0 < dmin_m < dmax_m", p, num(m.dmin_m), num(m.dmax_m)));
  if (sv.ok("law") && m.law == core::ContactLaw::Hooke) {
    for (const char* k : {"kn_n_m", "kt_n_m"})
      if (sv.ok(k) && !(sv.number(k) > 0.0))
        c.at(sv, k, fmt::format("{}.{} = {}: law 'hooke' needs a stiffness; valid: > 0 N/m", p,
                                k, num(sv.number(k))));
    if (sv.ok("rr_fric") && m.rr_fric > 0.0 && sv.ok("kroll_n_m") && !(m.kroll_n_m > 0.0))
      c.at(sv, "kroll_n_m", fmt::format("{}.kroll_n_m = {}: law 'hooke' with rr_fric > 0 needs "
                                        "a rolling stiffness; valid: > 0 N/m",
                                        p, num(m.kroll_n_m)));
  }
  if (m.law == core::ContactLaw::Linear) {
    for (const char* k : {"kn_n_m", "kt_n_m", "gamma_n_per_s", "gamma_t_per_s", "kroll_n_m"})
      if (sv.given(k))
        c.at(sv, k, fmt::format("{}.{}: applies to law = \"hooke\" only (this material is "
                                "\"linear\": give emod_pa, kratio, dp_nratio, dp_sratio)", p, k));
  }
  const bool strength = m.pb_coh_pa > 0.0 || m.pb_ten_pa > 0.0;
  if (strength && sv.ok("pb_emod_pa") && !(m.pb_emod_pa > 0.0))
    c.at(sv, "pb_emod_pa", fmt::format("{}.pb_emod_pa = {}: bond strengths are given, so the "
                                       "bond needs a modulus; valid: > 0 Pa",
                                       p, num(m.pb_emod_pa)));
  if (sv.ok("arr_f0_n") && sv.ok("arr_d0_m") && ((m.arr_f0_n > 0.0) != (m.arr_d0_m > 0.0)))
    c.at(sv, m.arr_f0_n > 0.0 ? "arr_d0_m" : "arr_f0_n",
         fmt::format("{}: attraction needs both arr_f0_n > 0 and arr_d0_m > 0 (got {} N, {} m)",
                     p, num(m.arr_f0_n), num(m.arr_d0_m)));
  return m;
}

Slope read_slope(const SectionValues& sv, Checker& c, const std::vector<std::string>& mats) {
  Slope s;
  s.material = sv.text("material");
  s.source_from_m = sv.number("source_from_m");
  s.source_to_m = sv.number("source_to_m");
  s.soil_thickness_m = sv.number("soil_thickness_m");
  s.erodible_bed_m = sv.number("erodible_bed_m");
  s.erodible_from_m = sv.optional_number("erodible_from_m").value_or(s.source_to_m);
  s.erodible_to_m = sv.optional_number("erodible_to_m");
  s.lateral_convergence = sv.number("lateral_convergence");
  s.zone_breaks_deg = sv.numbers("zone_breaks_deg");
  s.grid_column_m = sv.number("grid_column_m");
  s.grid_row_m = sv.number("grid_row_m");
  s.simplify_tolerance_m = sv.number("simplify_tolerance_m");
  s.end_wall_height_m = sv.number("end_wall_height_m");
  s.open_end = sv.boolean("open_end");
  s.rough_base = sv.boolean("rough_base");

  check_material_ref(c, sv, "material", s.material, mats);
  if (sv.ok("source_from_m") && sv.ok("source_to_m") && !(s.source_from_m < s.source_to_m))
    c.at(sv, "source_to_m", fmt::format("slope.source_to_m = {}: must be > source_from_m = {}",
                                        num(s.source_to_m), num(s.source_from_m)));
  if (s.erodible_to_m && !(s.erodible_from_m <= *s.erodible_to_m))
    c.at(sv, "erodible_to_m", fmt::format("slope.erodible_to_m = {}: must be >= erodible_from_m "
                                          "= {}", num(*s.erodible_to_m), num(s.erodible_from_m)));
  const bool stretch_given = sv.given("erodible_from_m") || sv.given("erodible_to_m");
  if (sv.ok("erodible_bed_m") && s.erodible_bed_m == 0.0 && stretch_given) {
    c.at(sv, "erodible_bed_m", "slope.erodible_bed_m = 0: erodible_from_m/erodible_to_m are "
                               "given, but a 0 m bed cannot be scoured; valid: > 0 m, or drop "
                               "erodible_from_m/erodible_to_m");
  }
  for (std::size_t i = 1; i < s.zone_breaks_deg.size(); ++i)
    if (!(s.zone_breaks_deg[i - 1] < s.zone_breaks_deg[i])) {
      c.at(sv, "zone_breaks_deg", fmt::format("slope.zone_breaks_deg: item {} (= {}) is not "
                                              "above the one before (= {}); valid: increasing",
                                              i + 1, num(s.zone_breaks_deg[i]),
                                              num(s.zone_breaks_deg[i - 1])));
      break;
    }
  return s;
}

Trigger read_trigger(const SectionValues& sv, Checker& c) {
  Trigger t;
  t.kind = trigger_of(sv.text("kind"));
  t.phreatic_depth_m = sv.number("phreatic_depth_m");
  t.bond_strength_factor = sv.number("bond_strength_factor");
  t.seepage_in_debris = sv.boolean("seepage_in_debris");
  t.ramp_s = sv.number("ramp_s");
  // A key of another trigger kind is most likely a mistaken kind: say so.
  if (sv.ok("kind")) {
    const std::string kind = sv.text("kind");
    if (sv.given("phreatic_depth_m") && t.kind != Trigger::Kind::PhreaticRise)
      c.at(sv, "phreatic_depth_m", fmt::format("trigger.phreatic_depth_m: applies to kind = "
                                               "\"phreatic_rise\" only (kind is \"{}\")", kind));
  }
  return t;
}

Run read_run(const SectionValues& sv) {
  Run r;
  r.duration_s = sv.number("duration_s");
  r.stop_ke_fraction = sv.number("stop_ke_fraction");
  r.stop_static_s = sv.number("stop_static_s");
  r.dt_s = sv.number("dt_s");
  r.dt_safety = sv.number("dt_safety");
  r.skin_m = sv.number("skin_m");
  r.threads = static_cast<int>(sv.integer("threads"));
  r.seed = static_cast<std::uint64_t>(sv.integer("seed"));
  r.settle_local_damping = sv.number("settle_local_damping");
  r.local_damping = sv.number("local_damping");
  r.gravity_m_s2 = sv.number("gravity_m_s2");
  r.checkpoint_every_s = sv.number("checkpoint_every_s");
  r.dry_hold_s = sv.number("dry_hold_s");
  r.settle_fric = sv.number("settle_fric");
  r.settle_rr_fric = sv.number("settle_rr_fric");
  r.max_particles = sv.integer("max_particles");
  r.sleep = sv.boolean("sleep");
  r.sleep_speed_m_s = sv.number("sleep_speed_m_s");
  r.sleep_steps = static_cast<std::uint32_t>(sv.integer("sleep_steps"));
  r.sleep_force_ratio = sv.number("sleep_force_ratio");
  return r;
}

Output read_output(const SectionValues& sv, const std::filesystem::path& folder, const Run& run,
                   bool run_ok, Checker& c) {
  Output o;
  std::filesystem::path dir(sv.text("directory"));
  o.directory = (dir.is_relative() ? folder / dir : dir).lexically_normal();
  o.snapshot_times_s = sv.numbers("snapshot_times_s");
  o.fields = sv.texts("fields");
  o.record_every_s = sv.number("record_every_s");
  o.station_spacing_m = sv.number("station_spacing_m");
  o.arrival_threshold_m = sv.number("arrival_threshold_m");
  o.moving_speed_m_s = sv.number("moving_speed_m_s");
  o.max_snapshot_bytes = sv.integer("max_snapshot_bytes");
  if (sv.ok("directory") && dir.empty())
    c.at(sv, "directory", "output.directory = \"\": empty; valid: a folder name");
  const auto& t = o.snapshot_times_s;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && !(t[i - 1] < t[i])) {
      c.at(sv, "snapshot_times_s",
           fmt::format("output.snapshot_times_s: item {} (= {}) is not after the one before "
                       "(= {}); valid: increasing", i + 1, num(t[i]), num(t[i - 1])));
      break;
    }
    if (run_ok && t[i] > run.duration_s) {
      c.at(sv, "snapshot_times_s",
           fmt::format("output.snapshot_times_s: item {} (= {} s) is after run.duration_s = {} s{}",
                       i + 1, num(t[i]), num(run.duration_s),
                       sv.given("snapshot_times_s") ? "" : " (the default times; set "
                                                           "output.snapshot_times_s)"));
      break;
    }
  }
  return o;
}

Marker read_marker(const SectionValues& sv, Checker& c) {
  Marker m;
  m.name = sv.text("name");
  m.station_m = sv.optional_number("station_m");
  m.from_m = sv.optional_number("from_m");
  m.to_m = sv.optional_number("to_m");
  m.field_depth_m = sv.optional_number("field_depth_m");
  const auto range = sv.numbers("field_depth_range_m");
  if (range.size() == 2) m.field_depth_range_m = std::array<double, 2>{range[0], range[1]};
  m.source = sv.text("source");

  const std::string& p = sv.path();
  const bool st = sv.given("station_m"), fr = sv.given("from_m"), to = sv.given("to_m");
  if (st && (fr || to))
    c.at(sv, "station_m", fmt::format("{} ('{}'): give station_m, or from_m and to_m, not both",
                                      p, m.name));
  else if (!st && !fr && !to)
    c.at_section(sv, fmt::format("{} ('{}'): no place; give station_m, or from_m and to_m", p,
                                 m.name));
  else if (!st && fr != to)
    c.at(sv, fr ? "from_m" : "to_m",
         fmt::format("{} ('{}'): {} needs {} too", p, m.name, fr ? "from_m" : "to_m",
                     fr ? "to_m" : "from_m"));
  else if (!st && m.from_m && m.to_m && !(*m.from_m <= *m.to_m))
    c.at(sv, "to_m", fmt::format("{}.to_m = {}: must be >= from_m = {}", p, num(*m.to_m),
                                 num(*m.from_m)));
  if (m.field_depth_range_m) {
    const auto [lo, hi] = *m.field_depth_range_m;
    if (!(lo <= hi))
      c.at(sv, "field_depth_range_m",
           fmt::format("{}.field_depth_range_m = [{}, {}]: lo > hi; valid: [lo, hi] with lo <= hi",
                       p, num(lo), num(hi)));
    else if (m.field_depth_m && (*m.field_depth_m < lo || *m.field_depth_m > hi))
      c.at(sv, "field_depth_m",
           fmt::format("{}.field_depth_m = {}: outside its field_depth_range_m [{}, {}]", p,
                       num(*m.field_depth_m), num(lo), num(hi)));
  }
  return m;
}

Calibration read_calibration(const SectionValues& sv, Checker& c,
                             const std::vector<std::string>& mats) {
  Calibration k;
  k.test = sv.text("test");
  k.material = sv.text("material");
  k.confinements_pa = sv.numbers("confinements_pa");
  k.target_c_pa = sv.number("target_c_pa");
  k.target_phi_deg = sv.number("target_phi_deg");
  k.sample_width_m = sv.number("sample_width_m");
  k.sample_height_m = sv.number("sample_height_m");
  k.strain_rate_per_s = sv.optional_number("strain_rate_per_s").value_or(0.0);
  k.max_axial_strain = sv.number("max_axial_strain");
  k.local_damping = sv.number("local_damping");
  check_material_ref(c, sv, "material", k.material, mats);
  return k;
}

MapOptions read_map(const SectionValues& sv) {
  MapOptions m;
  m.cell_size_m = sv.number("cell_size_m");
  m.support_distance_m = sv.number("support_distance_m");
  m.intensity_rules = opt_path(sv, "intensity_rules");
  m.field_file = opt_path(sv, "field_file");
  m.impact_threshold_m = sv.number("impact_threshold_m");
  m.deposit_threshold_m = sv.number("deposit_threshold_m");
  m.max_raster_cells = sv.integer("max_raster_cells");
  return m;
}

template <class F>
void check_unique(const ParsedFile& pf, std::string_view section, std::string_view leaf,
                  Checker& c, F&& value_of) {
  std::vector<std::string> seen;
  for (const auto& sv : pf.all(section)) {
    if (!sv.ok(leaf)) continue;
    std::string v = value_of(sv);
    if (std::find(seen.begin(), seen.end(), v) != seen.end())
      c.at(sv, leaf, fmt::format("{}.{} = \"{}\": used twice; valid: a unique name", sv.path(),
                                 leaf, v));
    seen.push_back(std::move(v));
  }
}

Scenario build(const toml::table& root, const std::filesystem::path& file) {
  const std::filesystem::path folder = file.parent_path();
  ParsedFile pf = read_with_schema(root, scenario_schema(), folder);
  std::vector<Issue> issues = std::move(pf.issues);
  Checker c{issues};

  Scenario sc;
  sc.file = file;
  if (!pf.all("site").empty()) sc.site = read_site(pf.one("site"), c);
  for (const auto& sv : pf.all("materials")) sc.materials.push_back(read_material(sv, c));
  const auto mats = material_names(pf);
  for (const auto& sv : pf.all("transects")) sc.transects.push_back(read_transect(sv, c));
  check_unique(pf, "transects", "id", c, [](const SectionValues& sv) { return sv.text("id"); });
  if (!pf.all("slope").empty()) sc.slope = read_slope(pf.one("slope"), c, mats);
  const SectionValues& trig = pf.one("trigger");
  sc.trigger = read_trigger(trig, c);
  const SectionValues& run = pf.one("run");
  sc.run = read_run(run);
  sc.output = read_output(pf.one("output"), folder, sc.run, run.ok("duration_s"), c);
  for (const auto& sv : pf.all("markers")) sc.markers.push_back(read_marker(sv, c));
  check_unique(pf, "markers", "name", c, [](const SectionValues& sv) { return sv.text("name"); });
  if (!pf.all("calibration").empty())
    sc.calibration = read_calibration(pf.one("calibration"), c, mats);
  sc.map = read_map(pf.one("map"));
  sc.map.arrival_threshold_m = sc.output.arrival_threshold_m;  // one option, [output]
  if (pf.present.count("ensemble") > 0) {
    const SectionValues& e = pf.one("ensemble");
    sc.ensemble = Ensemble{e.texts("vary"), e.boolean("zip"), e.integer("samples"),
                           e.integer("seed")};
  }

  // What kind of scenario: a runout (transects + slope) and/or a lab calibration.
  const bool has_transects = !sc.transects.empty(), has_slope = pf.present.count("slope") > 0;
  if (has_transects && !has_slope)
    issues.push_back({0, 0, "[[transects]] given without a [slope] section (which material, "
                            "source stretch and depth); add [slope]"});
  if (has_slope && !has_transects)
    issues.push_back({pf.one("slope").line(), pf.one("slope").column(),
                      "[slope] given without any [[transects]] to apply it to"});
  if (!has_transects && !has_slope && pf.present.count("calibration") == 0)
    issues.push_back({0, 0, "nothing to run: give [[transects]] and [slope] for a runout, or "
                            "[calibration] for a lab test"});
  if (sc.slope && std::find(mats.begin(), mats.end(), sc.slope->material) != mats.end()) {
    // As profiles::build_slope(): a layer must hold at least one largest particle.
    const SectionValues& sl = pf.one("slope");
    const MaterialSpec& m = sc.material(sc.slope->material);
    for (const char* k : {"soil_thickness_m", "erodible_bed_m"}) {
      const double v = sl.number(k);
      if (sl.ok(k) && std::isfinite(m.dmax_m) && v > 0.0 && v < m.dmax_m)
        c.at(sl, k, fmt::format("slope.{} = {}: thinner than one largest particle of material "
                                "'{}' (dmax_m = {}); valid: >= {} m (one particle layer), or "
                                "smaller particles",
                                k, num(v), m.name, num(m.dmax_m), num(m.dmax_m)));
    }
  }
  if (sc.trigger.kind == Trigger::Kind::BondDegradation && sc.slope && trig.ok("kind")) {
    const auto it = std::find(mats.begin(), mats.end(), sc.slope->material);
    if (it != mats.end() && !sc.material(sc.slope->material).bonded())
      c.at(trig, "kind", fmt::format("trigger.kind = \"bond_degradation\": slope material '{}' "
                                     "has no bonds (pb_emod_pa = 0)", sc.slope->material));
  } else if (sc.trigger.bond_strength_factor < 1.0 && sc.slope && trig.ok("bond_strength_factor")) {
    const auto it = std::find(mats.begin(), mats.end(), sc.slope->material);
    if (it != mats.end() && !sc.material(sc.slope->material).bonded())
      c.at(trig, "bond_strength_factor",
           fmt::format("trigger.bond_strength_factor = {}: slope material '{}' has no bonds to "
                       "weaken (pb_emod_pa = 0); leave it at 1", sc.trigger.bond_strength_factor,
                       sc.slope->material));
  }

  // Programming check: the loader above reads every option schema.cpp declares.
  for (const auto& [name, list] : pf.sections)
    for (const auto& sv : list)
      if (auto missing = sv.unread(); !missing.empty())
        throw std::logic_error(fmt::format("scenario loader ignores declared option(s): {}",
                                           fmt::join(missing, ", ")));

  if (!issues.empty()) throw ScenarioError(file, sorted(std::move(issues)));

  for (const auto& spec : scenario_schema()) {
    const auto& list = pf.all(spec.name);
    if (list.empty()) continue;
    nlohmann::json& j = sc.resolved[spec.name];
    switch (spec.kind) {
      case SectionSpec::Table: j = list.front().to_json(); break;
      case SectionSpec::ArrayOfTables:
        j = nlohmann::json::array();
        for (const auto& sv : list) j.push_back(sv.to_json());
        break;
      case SectionSpec::NamedTables:
        for (const auto& sv : list)
          j[sv.path().substr(spec.name.size() + 1)] = sv.to_json();
        break;
    }
  }
  sc.resolved["output"]["directory"] = sc.output.directory.string();
  sc.resolved["file"] = file.string();
  return sc;
}

std::filesystem::path absolute_normal(const std::filesystem::path& p) {
  std::error_code ec;
  auto a = std::filesystem::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

}  // namespace

ScenarioError::ScenarioError(const std::filesystem::path& file, std::vector<Issue> issues)
    : std::runtime_error(format_issues(file, issues)), issues_(std::move(issues)) {}

const MaterialSpec& Scenario::material(const std::string& name) const {
  for (const auto& m : materials)
    if (m.name == name) return m;
  throw std::out_of_range("no material '" + name + "' in " + file.string());
}

Scenario load_scenario_text(std::string_view toml_text, const std::filesystem::path& file) {
  const std::filesystem::path abs = absolute_normal(file);
  toml::table root;
  try {
    root = toml::parse(toml_text, abs.string());
  } catch (const toml::parse_error& e) {
    throw ScenarioError(abs, {{e.source().begin.line, e.source().begin.column,
                               fmt::format("TOML syntax error: {}", e.description())}});
  }
  return build(root, abs);
}

Scenario load_scenario(const std::filesystem::path& file) {
  const std::filesystem::path abs = absolute_normal(file);
  std::ifstream in(abs, std::ios::binary);
  std::error_code ec;
  if (!in || std::filesystem::is_directory(abs, ec))
    throw ScenarioError(abs, {{0, 0, "cannot open the scenario file (no such file, or not "
                                     "readable)"}});
  std::ostringstream text;
  text << in.rdbuf();
  return load_scenario_text(text.str(), abs);
}

KernelMaterial to_kernel(const MaterialSpec& m) {
  KernelMaterial k;
  k.law = m.law;
  core::Material& c = k.material;
  c.name = m.name;
  c.density = m.density_kg_m3;
  c.emod = m.emod_pa;
  c.kratio = m.kratio;
  c.dp_nratio = m.dp_nratio;
  c.dp_sratio = m.dp_sratio;
  c.kn = m.kn_n_m;
  c.kt = m.kt_n_m;
  c.gamma_n = m.gamma_n_per_s;
  c.gamma_t = m.gamma_t_per_s;
  c.kroll = m.kroll_n_m;
  c.fric = m.fric;
  c.rr_fric = m.rr_fric;
  // Linear parallel bond (core/contact_bond.hpp); installed by the caller with gap_m.
  c.pb_emod = m.pb_emod_pa;
  c.pb_kratio = m.pb_kratio > 0.0 ? m.pb_kratio : c.pb_kratio;
  c.pb_ten = m.pb_ten_pa;
  c.pb_coh = m.pb_coh_pa;
  c.pb_fa_deg = m.pb_fa_deg;
  // Short-range attraction ('arrlinear', paper Table 2; core/contact_attraction.hpp).
  c.arr_f0 = m.arr_f0_n;
  c.arr_d0 = m.arr_d0_m;
  if (!m.bonded() && (m.pb_coh_pa > 0.0 || m.pb_ten_pa > 0.0))
    k.unsupported.push_back("bond strengths without a bond modulus (pb_emod_pa = 0): no bonds");
  try {
    core::validate(c, k.law);
  } catch (const core::InputError& e) {
    throw ScenarioError({}, {{0, 0, fmt::format("materials.{}: {}", m.name, e.what())}});
  }
  return k;
}

}  // namespace runout::scenario
