#include "app/study/study.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/output_files.hpp"

namespace runout::study {
namespace {

double num(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : kNaN;
}

// Linear interpolation of y(x) at s; 0 outside [x.front(), x.back()].
double interp0(const std::vector<double>& x, const std::vector<double>& y, double s) {
  if (x.empty() || s < x.front() || s > x.back()) return 0.0;
  const auto it = std::upper_bound(x.begin(), x.end(), s);
  if (it == x.end()) return y.back();
  const std::size_t k = static_cast<std::size_t>(it - x.begin());
  if (k == 0) return y.front();
  const double a = (s - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + a * (y[k] - y[k - 1]);
}

// |a - b|; both missing agree (0), one missing is not comparable (NaN).
double abs_diff(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return 0.0;
  if (std::isnan(a) || std::isnan(b)) return kNaN;
  return std::abs(a - b);
}

double tol_of(double relative, double reference, double floor) {
  return std::max(relative * (std::isfinite(reference) ? std::abs(reference) : 0.0), floor);
}

nlohmann::json jnum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::string cell(double v, const char* f = "{:.3g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string();
}

std::string md_num(double v, const char* f = "{:.2f}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(f), v) : std::string("–");
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

const TransectResult* find_transect(const Variant& v, const std::string& id) {
  for (const auto& t : v.transects)
    if (t.id == id) return &t;
  return nullptr;
}

const MarkerResult* find_marker(const TransectResult& t, const std::string& name) {
  for (const auto& m : t.markers)
    if (m.name == name) return &m;
  return nullptr;
}

// Checks of one variant, ordered as in the reference's transects and markers.
struct Row {
  const Variant* v;
  const TransectResult* t;
  std::vector<Check> checks;  ///< of this transect
};

std::vector<Row> rows_of(const Study& s) {
  std::vector<Row> rows;
  const Variant& ref = s.variants[s.reference];
  for (const Variant& v : s.variants) {
    const auto checks = compare(v, ref, s.tolerance);
    for (const auto& t : v.transects) {
      Row r{&v, &t, {}};
      for (const auto& c : checks)
        if (c.transect == t.id) r.checks.push_back(c);
      rows.push_back(std::move(r));
    }
  }
  return rows;
}

bool all_within(const Variant& v, const Study& s) {
  if (!v.ok()) return false;
  const auto checks = compare(v, s.variants[s.reference], s.tolerance);
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.within(); });
}

const Check* worst(const std::vector<Check>& checks) {
  const Check* w = nullptr;
  double worst_ratio = -1.0;
  for (const auto& c : checks) {
    const double ratio = std::isnan(c.error) ? 1e300 : c.error / std::max(c.tolerance, 1e-300);
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      w = &c;
    }
  }
  return w;
}

std::string check_text(const Check& c) {
  if (std::isnan(c.error))
    return fmt::format("{} of {}: {} against {} for the reference (not comparable)", c.output,
                       c.transect, std::isnan(c.value) ? "none" : fmt::format("{:.3g} {}", c.value, c.unit),
                       std::isnan(c.reference) ? "none" : fmt::format("{:.3g} {}", c.reference, c.unit));
  return fmt::format("{} of {} is off by {:.3g} {} (tolerance {:.3g} {})", c.output, c.transect,
                     c.error, c.unit, c.tolerance, c.unit);
}

// station_m and deposit_depth_m of an envelopes.csv (app/run/run_outputs.cpp writes it;
// maps::read_envelopes is not used: it refuses the negative stations of a section whose
// stations start upslope of the crown, which `runout map` never sees).
void read_profile(const std::filesystem::path& path, std::vector<double>& station,
                  std::vector<double>& deposit) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open");
  std::string line;
  int is = -1, id = -1, lineno = 0;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::string cur;
    for (char c : l) {
      if (c == ',') {
        f.push_back(cur);
        cur.clear();
      } else if (c != '\r') {
        cur += c;
      }
    }
    f.push_back(cur);
    return f;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line[0] == '#') continue;
    const auto f = split(line);
    if (is < 0) {
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i] == "station_m") is = static_cast<int>(i);
        if (f[i] == "deposit_depth_m") id = static_cast<int>(i);
      }
      if (is < 0 || id < 0)
        throw std::runtime_error(path.string() + ":" + std::to_string(lineno) +
                                 ": header without station_m and deposit_depth_m");
      continue;
    }
    auto value = [&](int col) {
      const std::string& v = f.at(static_cast<std::size_t>(col));
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(x))
        throw std::runtime_error(fmt::format("{}:{}: '{}' is not a number", path.string(), lineno, v));
      return x;
    };
    if (f.size() <= static_cast<std::size_t>(std::max(is, id)))
      throw std::runtime_error(fmt::format("{}:{}: too few fields", path.string(), lineno));
    station.push_back(value(is));
    deposit.push_back(value(id));
  }
  if (station.size() < 2) throw std::runtime_error(path.string() + ": fewer than 2 stations");
}

}  // namespace

TransectResult read_transect_result(const std::filesystem::path& dir) {
  TransectResult t;
  const auto jf = dir / "transect.json";
  std::ifstream in(jf);
  if (!in) throw std::runtime_error(jf.string() + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error(jf.string() + ": not valid JSON: " + e.what());
  }
  t.id = j.value("transect", "");
  t.particles = j.value("particles", std::size_t{0});
  t.wall_s = num(j, "wall_s");
  if (j.contains("runout")) {
    t.front_station_m = num(j["runout"], "front_station_m");
    t.length_from_crown_m = num(j["runout"], "length_from_crown_m");
  }
  for (const auto& m : j.value("markers", nlohmann::json::array())) {
    MarkerResult mr;
    mr.name = m.value("name", "");
    mr.deposit_mean_m = num(m, "deposit_depth_mean_m");
    mr.arrival_s = num(m, "arrival_time_s");
    if (m.contains("field_check")) {
      const auto& fc = m["field_check"];
      if (fc.contains("value_m")) mr.field_depth_m = fc["value_m"].get<double>();
      if (fc.contains("range_m"))
        mr.field_range_m = std::array<double, 2>{fc["range_m"][0].get<double>(),
                                                 fc["range_m"][1].get<double>()};
    }
    t.markers.push_back(std::move(mr));
  }
  read_profile(dir / "envelopes.csv", t.station_m, t.deposit_m);
  t.ok = true;
  return t;
}

bool Variant::ok() const {
  return !transects.empty() &&
         std::all_of(transects.begin(), transects.end(), [](const TransectResult& t) { return t.ok; });
}

double Variant::wall_s() const {
  double w = 0.0;
  for (const auto& t : transects) w += t.ok ? t.wall_s : 0.0;
  return w;
}

std::size_t Variant::particles() const {
  std::size_t n = 0;
  for (const auto& t : transects) n += t.particles;
  return n;
}

double profile_rmse_m(const std::vector<double>& ref_station_m, const std::vector<double>& ref_m,
                      const std::vector<double>& station_m, const std::vector<double>& depth_m,
                      double* ref_rms_m) {
  double sum = 0.0, sum_ref = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ref_station_m.size(); ++i) {
    const double r = ref_m[i], v = interp0(station_m, depth_m, ref_station_m[i]);
    if (!(r > 0.0) && !(v > 0.0)) continue;  // outside both deposits
    sum += (v - r) * (v - r);
    sum_ref += r * r;
    ++n;
  }
  if (ref_rms_m) *ref_rms_m = n ? std::sqrt(sum_ref / static_cast<double>(n)) : 0.0;
  return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

std::vector<Check> compare(const Variant& v, const Variant& ref, const Tolerance& tol) {
  std::vector<Check> out;
  const double rel = tol.relative, lf = tol.length_floor_m, tf = tol.time_floor_s;
  for (const TransectResult& rt : ref.transects) {
    if (!rt.ok) continue;
    const TransectResult* t = find_transect(v, rt.id);
    if (!t || !t->ok) continue;
    // Runout: the front station; the tolerance scales with the run-out length from the crown.
    out.push_back({rt.id, "runout front", "m", t->front_station_m, rt.front_station_m,
                   abs_diff(t->front_station_m, rt.front_station_m),
                   tol_of(rel, rt.length_from_crown_m, lf)});
    double ref_rms = 0.0;
    const double rmse = profile_rmse_m(rt.station_m, rt.deposit_m, t->station_m, t->deposit_m, &ref_rms);
    out.push_back({rt.id, "deposit profile", "m", rmse, 0.0, rmse, tol_of(rel, ref_rms, lf)});
    for (const MarkerResult& rm : rt.markers) {
      const MarkerResult* m = find_marker(*t, rm.name);
      const double d = m ? m->deposit_mean_m : kNaN, a = m ? m->arrival_s : kNaN;
      out.push_back({rt.id, "deposit at " + rm.name, "m", d, rm.deposit_mean_m,
                     abs_diff(d, rm.deposit_mean_m), tol_of(rel, rm.deposit_mean_m, lf)});
      out.push_back({rt.id, "arrival at " + rm.name, "s", a, rm.arrival_s, abs_diff(a, rm.arrival_s),
                     tol_of(rel, rm.arrival_s, tf)});
    }
  }
  return out;
}

std::optional<std::size_t> knee(const Study& s) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < s.variants.size(); ++i) {
    if (!all_within(s.variants[i], s)) continue;
    if (!best || s.variants[i].wall_s() < s.variants[*best].wall_s()) best = i;
  }
  return best;
}

nlohmann::json write_study(const Study& s, const std::filesystem::path& dir) {
  const Variant& ref = s.variants.at(s.reference);
  const auto rows = rows_of(s);
  const auto k = knee(s);
  // Marker names in the reference's order (the columns of the CSV).
  std::vector<std::string> markers, field_markers;
  for (const auto& t : ref.transects)
    for (const auto& m : t.markers) {
      if (std::find(markers.begin(), markers.end(), m.name) == markers.end()) markers.push_back(m.name);
      if (m.field_depth_m &&
          std::find(field_markers.begin(), field_markers.end(), m.name) == field_markers.end())
        field_markers.push_back(m.name);
    }
  const bool any_field = std::any_of(ref.transects.begin(), ref.transects.end(), [](const auto& t) {
    return std::any_of(t.markers.begin(), t.markers.end(),
                       [](const MarkerResult& m) { return m.field_depth_m || m.field_range_m; });
  });

  // study.json
  nlohmann::json j;
  j["scenario"] = s.scenario.string();
  j["vary"] = s.vary_arguments;
  j["combined"] = s.zip ? "zip (values paired in order)" : "grid (every combination)";
  j["keys"] = s.keys;
  j["threads"] = s.threads;
  j["runs_at_once"] = s.runs_at_once;
  j["reference"] = {{"variant", ref.number}, {"label", ref.label}, {"why", s.reference_reason}};
  j["tolerance"] = {{"relative", s.tolerance.relative},
                    {"length_floor_m", s.tolerance.length_floor_m},
                    {"time_floor_s", s.tolerance.time_floor_s},
                    {"rule", "an output is within tolerance when |value - reference| <= "
                             "max(relative x |reference value|, floor); floors: one mean particle "
                             "diameter of the reference for lengths, its record interval for "
                             "times; runout front: relative x the reference's run-out length from "
                             "the crown; deposit profile: RMSE against relative x the reference's "
                             "RMS deposit depth over the same stations"}};
  j["variants"] = nlohmann::json::array();
  for (const Variant& v : s.variants) {
    nlohmann::json vj = {{"variant", v.number}, {"label", v.label}, {"folder", v.folder},
                         {"settings", nlohmann::json::object()}, {"finished", v.ok()},
                         {"wall_s", v.ok() ? jnum(v.wall_s()) : nlohmann::json()},
                         {"particles", v.particles()},
                         {"within_tolerance", all_within(v, s)},
                         {"transects", nlohmann::json::array()}};
    for (const auto& st : v.settings) vj["settings"][st.key] = st.value;
    const auto checks = compare(v, ref, s.tolerance);
    for (const auto& t : v.transects) {
      nlohmann::json tj = {{"transect", t.id}, {"finished", t.ok}};
      if (!t.ok) {
        tj["error"] = t.error;
        vj["transects"].push_back(tj);
        continue;
      }
      tj["reused"] = t.reused;
      tj["particles"] = t.particles;
      tj["wall_s"] = jnum(t.wall_s);
      tj["front_station_m"] = jnum(t.front_station_m);
      tj["checks"] = nlohmann::json::array();
      for (const auto& c : checks) {
        if (c.transect != t.id) continue;
        tj["checks"].push_back({{"output", c.output}, {"unit", c.unit}, {"value", jnum(c.value)},
                                {"reference", jnum(c.reference)}, {"error", jnum(c.error)},
                                {"tolerance", c.tolerance}, {"within", c.within()}});
      }
      tj["field"] = nlohmann::json::array();
      for (const auto& m : t.markers) {
        if (!m.field_depth_m && !m.field_range_m) continue;
        nlohmann::json fj = {{"marker", m.name}, {"deposit_depth_mean_m", jnum(m.deposit_mean_m)}};
        if (m.field_depth_m) {
          fj["field_depth_m"] = *m.field_depth_m;
          fj["error_m"] = jnum(m.deposit_mean_m - *m.field_depth_m);
        }
        if (m.field_range_m) {
          fj["field_range_m"] = {(*m.field_range_m)[0], (*m.field_range_m)[1]};
          fj["result"] = m.deposit_mean_m >= (*m.field_range_m)[0] &&
                                 m.deposit_mean_m <= (*m.field_range_m)[1] ? "pass" : "miss";
        }
        tj["field"].push_back(fj);
      }
      vj["transects"].push_back(tj);
    }
    j["variants"].push_back(vj);
  }
  j["knee"] = k ? nlohmann::json{{"variant", s.variants[*k].number}, {"label", s.variants[*k].label}}
                : nlohmann::json();

  // study.csv: one row per variant and transect.
  std::vector<std::string> head = {"variant", "label"};
  for (const auto& key : s.keys) head.push_back(key);
  for (const char* h : {"reference", "transect", "finished", "reused", "particles", "wall_s",
                        "front_station_m", "front_error_m", "profile_rmse_m"})
    head.emplace_back(h);
  for (const auto& m : markers) {
    head.push_back(m + "_deposit_mean_m");
    head.push_back(m + "_deposit_error_m");
    head.push_back(m + "_arrival_s");
    head.push_back(m + "_arrival_error_s");
  }
  for (const auto& m : field_markers) head.push_back(m + "_field_error_m");
  head.emplace_back("within_tolerance");
  auto csv_row = [](const std::vector<std::string>& f) {
    std::vector<std::string> q;
    for (const auto& x : f) q.push_back(csv_field(x));
    return fmt::format("{}\n", fmt::join(q, ","));
  };
  std::string csv = fmt::format("# runout study of {}; reference: variant {} ({}); errors are "
                                "absolute, against the reference; field errors are model minus "
                                "field (docs/speed-vs-error.md)\n",
                                s.scenario.string(), ref.number, ref.label);
  csv += csv_row(head);
  for (const Row& r : rows) {
    std::vector<std::string> f = {std::to_string(r.v->number), r.v->label};
    for (const auto& key : s.keys) {
      std::string val;
      for (const auto& st : r.v->settings)
        if (st.key == key) val = st.value;
      f.push_back(val);
    }
    const TransectResult& t = *r.t;
    f.push_back(r.v == &ref ? "1" : "0");
    f.push_back(t.id);
    f.push_back(t.ok ? "1" : "0");
    f.push_back(t.reused ? "1" : "0");
    f.push_back(t.ok ? std::to_string(t.particles) : "");
    f.push_back(t.ok ? cell(t.wall_s, "{:.4g}") : "");
    auto err_of = [&](const std::string& output) {
      for (const auto& c : r.checks)
        if (c.output == output) return c.error;
      return kNaN;
    };
    f.push_back(t.ok ? cell(t.front_station_m, "{:.6g}") : "");
    f.push_back(cell(err_of("runout front"), "{:.4g}"));
    f.push_back(cell(err_of("deposit profile"), "{:.4g}"));
    for (const auto& name : markers) {
      const MarkerResult* m = t.ok ? find_marker(t, name) : nullptr;
      f.push_back(m ? cell(m->deposit_mean_m, "{:.4g}") : "");
      f.push_back(cell(err_of("deposit at " + name), "{:.4g}"));
      f.push_back(m ? cell(m->arrival_s, "{:.4g}") : "");
      f.push_back(cell(err_of("arrival at " + name), "{:.4g}"));
    }
    for (const auto& name : field_markers) {
        const MarkerResult* m = t.ok ? find_marker(t, name) : nullptr;
        f.push_back(m && m->field_depth_m ? cell(m->deposit_mean_m - *m->field_depth_m, "{:.4g}") : "");
      }
    f.push_back(t.ok && std::all_of(r.checks.begin(), r.checks.end(),
                                    [](const Check& c) { return c.within(); })
                    ? "1" : "0");
    csv += csv_row(f);
  }

  // study.md
  std::string md = fmt::format("# Speed against error: `{}`\n\n", s.scenario.filename().string());
  md += fmt::format("Scenario `{}`; varied ({}): {}. Threads: {}{}.\n\n", s.scenario.string(),
                    s.zip ? "values paired in order" : "every combination",
                    fmt::join(s.vary_arguments, "; "), s.threads,
                    s.runs_at_once > 1 ? fmt::format(" per run, {} runs side by side (their wall "
                                                     "times share the machine)", s.runs_at_once)
                                       : "");
  md += fmt::format("**Reference**: variant {} ({}): {}.\n\n", ref.number, ref.label, s.reference_reason);
  md += fmt::format(
      "**Tolerance**: an output is within tolerance when its absolute difference from the "
      "reference is at most max({:g} % of the reference's value, floor), the floor being one "
      "mean particle diameter of the reference ({:.3g} m) for lengths and its record interval "
      "({:.3g} s) for arrival times; for the runout front the reference value is its run-out "
      "length from the crown, for the deposit profile (RMSE of `deposit_depth_m` over the "
      "stations where either run has a deposit) the reference's RMS deposit depth there.\n\n",
      100.0 * s.tolerance.relative, s.tolerance.length_floor_m, s.tolerance.time_floor_s);
  std::vector<std::string> tids;
  for (const auto& t : ref.transects) tids.push_back(t.id);
  for (const auto& tid : tids) {
    md += fmt::format("## Transect `{}`\n\n", tid);
    md += "Errors are absolute differences from the reference (deposit profile: RMSE); "
          "`*` marks an error over its tolerance.\n\n";
    std::string h = "| # | variant | particles | wall [s] | front [m] | Δ front [m] | profile RMSE [m] |";
    std::string sep = "|---|---|---:|---:|---:|---:|---:|";
    for (const auto& m : markers) {
      h += fmt::format(" {} depth [m] | Δ [m] | {} arrival [s] | Δ [s] |", m, m);
      sep += "---:|---:|---:|---:|";
    }
    md += h + " within |\n" + sep + "---|\n";
    for (const Row& r : rows) {
      if (r.t->id != tid) continue;
      const TransectResult& t = *r.t;
      std::string line = fmt::format("| {}{} | {} |", r.v->number, r.v == &ref ? " (ref)" : "", r.v->label);
      if (!t.ok) {
        md += line + fmt::format(" failed: {} |\n", t.error);
        continue;
      }
      auto err = [&](const std::string& output, const char* f) {
        for (const auto& c : r.checks)
          if (c.output == output)
            return std::isnan(c.error) ? std::string("n/c *")
                                       : md_num(c.error, f) + (c.within() ? "" : " *");
        return std::string("–");
      };
      line += fmt::format(" {} | {}{} | {} | {} | {} |", t.particles, md_num(t.wall_s, "{:.1f}"),
                          t.reused ? " (reused)" : "", md_num(t.front_station_m, "{:.1f}"),
                          err("runout front", "{:.1f}"), err("deposit profile", "{:.2f}"));
      for (const auto& name : markers) {
        const MarkerResult* m = find_marker(t, name);
        line += fmt::format(" {} | {} | {} | {} |", m ? md_num(m->deposit_mean_m) : "–",
                            err("deposit at " + name, "{:.2f}"),
                            m ? md_num(m->arrival_s, "{:.1f}") : "–", err("arrival at " + name, "{:.1f}"));
      }
      const bool within = std::all_of(r.checks.begin(), r.checks.end(),
                                      [](const Check& c) { return c.within(); });
      md += line + (within ? " yes |\n" : " no |\n");
    }
    md += "\n";
    if (any_field) {
      md += "Against the field values of the scenario's markers (model mean deposit minus field "
            "value; range check as in `transect.json`):\n\n| # | marker | model [m] | field [m] | "
            "error [m] | field range [m] | result |\n|---|---|---:|---:|---:|---|---|\n";
      for (const Row& r : rows) {
        if (r.t->id != tid || !r.t->ok) continue;
        for (const auto& m : r.t->markers) {
          if (!m.field_depth_m && !m.field_range_m) continue;
          const bool pass = m.field_range_m && m.deposit_mean_m >= (*m.field_range_m)[0] &&
                            m.deposit_mean_m <= (*m.field_range_m)[1];
          md += fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", r.v->number, m.name,
                            md_num(m.deposit_mean_m),
                            m.field_depth_m ? md_num(*m.field_depth_m) : "–",
                            m.field_depth_m ? md_num(m.deposit_mean_m - *m.field_depth_m) : "–",
                            m.field_range_m ? fmt::format("{:g}–{:g}", (*m.field_range_m)[0],
                                                          (*m.field_range_m)[1]) : "–",
                            m.field_range_m ? (pass ? "pass" : "miss") : "–");
        }
      }
      md += "\n";
    }
  }
  md += "## Knee\n\n";
  if (k) {
    const Variant& kv = s.variants[*k];
    md += fmt::format("Variant {} ({}) is the knee of this study: the cheapest ({:.1f} s wall, "
                      "{} particles) whose errors against the reference are all within "
                      "tolerance.", kv.number, kv.label, kv.wall_s(), kv.particles());
    for (const Variant& v : s.variants) {
      if (!v.ok() || v.wall_s() >= kv.wall_s() || &v == &kv) continue;
      const auto checks = compare(v, ref, s.tolerance);
      if (const Check* w = worst(checks))
        md += fmt::format(" Variant {} ({}, {:.1f} s) is cheaper, but its {}.", v.number, v.label,
                          v.wall_s(), check_text(*w));
    }
    if (*k == s.reference)
      md += " No other variant is within tolerance, so the study shows no cheaper choice than "
            "the reference itself.";
    md += "\n";
  } else {
    md += "No variant finished with all errors within tolerance.\n";
  }
  md += "\nWall times are those recorded in each run's `transect.json` (`wall_s`, this "
        "process's time for the transect); a reused run keeps the time it was measured with.\n";

  app::make_output_dir(dir);
  app::write_atomically(dir / "study.csv", [&](std::ostream& f) { f << csv; });
  app::write_atomically(dir / "study.md", [&](std::ostream& f) { f << md; });
  write_speed_vs_error_png(s, dir / "speed_vs_error.png");
  app::write_atomically(dir / "study.json", [&](std::ostream& f) { f << j.dump(2) << '\n'; });
  return j;
}

}  // namespace runout::study
