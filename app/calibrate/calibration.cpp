#include "app/calibrate/calibration.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "app/limits.hpp"

namespace runout::calibrate {

namespace {

nlohmann::json opt(const std::optional<double>& v, double scale = 1.0) {
  return v ? nlohmann::json(*v * scale) : nlohmann::json(nullptr);
}

// |c - c_t| allowed: 10 % of the target, or 1 % of the lowest confinement for c_t ~ 0.
double c_tolerance(const CalibrationInput& in) {
  const double s3_min = *std::min_element(in.confinements_pa.begin(), in.confinements_pa.end());
  return std::max(kFitCTolerance * in.target_c_pa, 0.01 * s3_min);
}

bool mentions_attraction(const std::vector<std::string>& unsupported) {
  return std::any_of(unsupported.begin(), unsupported.end(),
                     [](const std::string& s) { return s.find("attraction") != std::string::npos; });
}

}  // namespace

BiaxialSetup setup_for(const CalibrationInput& in, const scenario::MaterialSpec& spec,
                       std::vector<std::string>* unsupported) {
  const scenario::KernelMaterial km = scenario::to_kernel(spec);
  if (unsupported) *unsupported = km.unsupported;
  BiaxialSetup s = in.setup;
  s.material = km.material;
  s.law = km.law;
  s.bond_gap_m = spec.bonded() ? spec.gap_m : 0.0;
  return s;
}

CalibrationInput calibration_input(const scenario::Scenario& sc) {
  const std::string file = sc.file.string();
  if (!sc.calibration)
    throw std::runtime_error(file + ": no [calibration] section; `runout calibrate` needs one "
                                    "(material, confinements_pa, target_c_pa, target_phi_deg, "
                                    "sample_width_m, sample_height_m; see `runout help scenario`)");
  const scenario::Calibration& cal = *sc.calibration;
  CalibrationInput in;
  in.scenario = file;
  const auto it = std::find_if(sc.materials.begin(), sc.materials.end(),
                               [&](const scenario::MaterialSpec& m) { return m.name == cal.material; });
  if (it == sc.materials.end())
    throw std::runtime_error(fmt::format("{}: calibration.material = \"{}\": no [materials.{}] "
                                         "in the file", file, cal.material, cal.material));
  in.spec = *it;
  const scenario::MaterialSpec& m = in.spec;
  if (!(m.dmin_m > 0.0) || !(m.dmax_m > m.dmin_m))
    throw std::runtime_error(fmt::format(
        "{}: materials.{}: particle sizes dmin_m = {}, dmax_m = {}: the biaxial sample needs "
        "0 < dmin_m < dmax_m", file, m.name, m.dmin_m, m.dmax_m));
  if (!(m.porosity > 0.0 && m.porosity < 1.0))
    throw std::runtime_error(fmt::format("{}: materials.{}.porosity = {}: valid: 0 < n < 1", file,
                                         m.name, m.porosity));
  if (cal.confinements_pa.empty())
    throw std::runtime_error(file + ": calibration.confinements_pa is empty; give at least one "
                                    "confining pressure > 0 [Pa] (the paper: 50e3, 100e3, 150e3)");
  for (std::size_t i = 0; i < cal.confinements_pa.size(); ++i)
    if (!(cal.confinements_pa[i] > 0.0) || !std::isfinite(cal.confinements_pa[i]))
      throw std::runtime_error(fmt::format("{}: calibration.confinements_pa[{}] = {}: must be a "
                                           "confining pressure > 0 [Pa]",
                                           file, i, cal.confinements_pa[i]));
  for (const auto& [key, v] : {std::pair{"sample_width_m", cal.sample_width_m},
                               std::pair{"sample_height_m", cal.sample_height_m}})
    if (!(v >= 4.0 * m.dmax_m))
      throw std::runtime_error(fmt::format(
          "{}: calibration.{} = {} m: too small for particles of material '{}' up to dmax_m = "
          "{} m; valid: >= {} m (4 largest particles; about 20 or more across is usual)",
          file, key, v, m.name, m.dmax_m, 4.0 * m.dmax_m));
  // The sample is packed once per run: refused before packing if its particle count would
  // exhaust memory (app/limits.hpp).
  app::check_particle_limit(
      sc.file, "calibration sample",
      app::estimated_disks(cal.sample_width_m * cal.sample_height_m, 0.5 * m.dmin_m,
                           0.5 * m.dmax_m, m.porosity),
      sc.run.max_particles,
      fmt::format("{} m x {} m at porosity {} in disks of {}-{} m diameter", cal.sample_width_m,
                  cal.sample_height_m, m.porosity, m.dmin_m, m.dmax_m));
  in.confinements_pa = cal.confinements_pa;
  in.target_c_pa = cal.target_c_pa;
  in.target_phi_deg = cal.target_phi_deg;
  in.threads = sc.run.threads;
  if (sc.resolved.contains("materials") && sc.resolved["materials"].contains(m.name))
    in.material_resolved = sc.resolved["materials"][m.name];

  BiaxialSetup& s = in.setup;
  s.width_m = cal.sample_width_m;
  s.height_m = cal.sample_height_m;
  s.r_min_m = 0.5 * m.dmin_m;
  s.r_max_m = 0.5 * m.dmax_m;
  s.porosity = m.porosity;
  s.seed = sc.run.seed;
  s.dt_safety = sc.run.dt_safety;
  s.local_damping = cal.local_damping;
  s.max_axial_strain = cal.max_axial_strain;
  const double s3_min = *std::min_element(cal.confinements_pa.begin(), cal.confinements_pa.end());
  const double d_mean = 0.5 * (m.dmin_m + m.dmax_m);  // mean of uniform diameters
  in.rate_automatic = !(cal.strain_rate_per_s > 0.0);
  // I = rate d sqrt(rho / sigma3) (GDR MiDi 2004) solved for the rate at kDefaultI.
  s.strain_rate_per_s = in.rate_automatic
                            ? kDefaultI / (d_mean * std::sqrt(m.density_kg_m3 / s3_min))
                            : cal.strain_rate_per_s;
  s = setup_for(in, in.spec, &in.unsupported);
  return in;
}

CalibrationRun run_calibration(const Specimen& sp, const BiaxialSetup& setup,
                               const std::vector<double>& confinements_pa, int threads,
                               const Progress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = static_cast<int>(confinements_pa.size());
  CalibrationRun run;
  run.tests.resize(n);
  std::vector<std::exception_ptr> errors(n);
  const int nt = std::max(1, std::min(threads > 0 ? threads : omp_get_max_threads(), n));
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (int k = 0; k < n; ++k) {
    try {
      const std::string head = fmt::format("test {}/{} (sigma3 = {:.0f} kPa): ", k + 1, n,
                                           confinements_pa[k] / 1e3);
      run.tests[k] = run_biaxial(sp, setup, confinements_pa[k], [&](const std::string& m) {
        if (progress) progress(head + m);
      });
    } catch (...) {
      errors[k] = std::current_exception();
    }
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  std::vector<double> s3, s1;
  for (const auto& t : run.tests) {
    s3.push_back(t.peak_sigma3_pa);
    s1.push_back(t.peak_sigma1_pa);
  }
  run.fit = fit_mohr_coulomb(s3, s1);
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

nlohmann::json run_json(const CalibrationInput& in, const CalibrationRun& run, bool with_curves) {
  nlohmann::json tests = nlohmann::json::array();
  for (const auto& t : run.tests) {
    nlohmann::json j = {
        {"sigma3_kpa", t.sigma3_target_pa / 1e3},
        {"peak_q_kpa", t.peak_q_pa / 1e3},
        {"peak_sigma1_kpa", t.peak_sigma1_pa / 1e3},
        {"peak_sigma3_measured_kpa", t.peak_sigma3_pa / 1e3},
        {"peak_axial_strain", t.peak_axial_strain},
        {"peak_at_end_no_softening", t.peak_at_end},
        {"inertial_number", t.inertial_number},
        {"quasi_static", t.inertial_number < kQuasiStaticI},
        {"consolidated", t.consolidated},
        {"consolidated_porosity", t.consolidated_porosity},
        {"consolidation_steps", t.consolidation_steps},
        {"shear_steps", t.shear_steps},
        {"steps", t.consolidation_steps + t.shear_steps},
        {"dt_s", t.dt_s},
        {"simulated_shear_s", static_cast<double>(t.shear_steps) * t.dt_s},
        {"max_sigma3_error_relative", t.max_sigma3_error},
        {"particles", t.particles},
        {"bonds_installed", t.bonds_installed},
        {"bonds_broken", t.bonds_broken},
        {"wall_seconds", t.wall_seconds},
    };
    if (with_curves) {
      nlohmann::json c = {{"axial_strain", nlohmann::json::array()},
                          {"q_kpa", nlohmann::json::array()},
                          {"sigma3_kpa", nlohmann::json::array()},
                          {"volumetric_strain", nlohmann::json::array()},
                          {"lateral_strain", nlohmann::json::array()}};
      for (const auto& p : t.curve) {
        c["axial_strain"].push_back(p.axial_strain);
        c["q_kpa"].push_back(p.q_pa / 1e3);
        c["sigma3_kpa"].push_back(p.sigma3_pa / 1e3);
        c["volumetric_strain"].push_back(p.volumetric_strain);
        c["lateral_strain"].push_back(p.lateral_strain);
      }
      j["curve"] = std::move(c);
    }
    tests.push_back(std::move(j));
  }
  const MohrCoulombFit& f = run.fit;
  nlohmann::json j = {
      {"tests", tests},
      {"mohr_coulomb", {{"points", f.points},
                        {"separable", f.separable},
                        {"c_kpa", opt(f.c_pa, 1e-3)},
                        {"phi_deg", opt(f.phi_deg)},
                        {"n_phi", opt(f.n_phi)},
                        {"residual_rms_sigma1_kpa", opt(f.residual_pa, 1e-3)},
                        {"phi_if_cohesionless_deg", opt(f.phi_if_cohesionless_deg)},
                        {"note", f.note}}},
      {"target", {{"c_kpa", in.target_c_pa / 1e3}, {"phi_deg", in.target_phi_deg}}},
      {"wall_seconds", run.wall_seconds},
  };
  nlohmann::json err = {{"c_kpa", nullptr}, {"c_relative", nullptr}, {"phi_deg", nullptr}};
  if (f.c_pa) {
    err["c_kpa"] = (*f.c_pa - in.target_c_pa) / 1e3;
    if (in.target_c_pa > 0.0) err["c_relative"] = (*f.c_pa - in.target_c_pa) / in.target_c_pa;
  }
  if (f.phi_deg) err["phi_deg"] = *f.phi_deg - in.target_phi_deg;
  j["error"] = err;
  j["within_fit_tolerance"] = {
      {"c", f.c_pa && std::abs(*f.c_pa - in.target_c_pa) <= c_tolerance(in)},
      {"phi", f.phi_deg && std::abs(*f.phi_deg - in.target_phi_deg) <= kFitPhiToleranceDeg}};
  return j;
}

// ---------------------------------------------------------------------------------------
// --fit: coordinate-wise secant search. phi is taken to depend on fric and c on the
// strength knob (pb_coh of a bonded material, arr_f0 of an attractive one); each is moved
// on its own curve, the coupling between them ignored. First step: proportional
// (fric x tan(phi_t)/tan(phi); strength x c_t/c); then the secant through the last two
// points. Each step is limited to a factor of 2 (fric) or 4 (strength).

FitReport fit_parameters(const CalibrationInput& in, const Specimen& sp, int budget, int threads,
                         const Progress& progress) {
  FitReport rep;
  scenario::MaterialSpec spec = in.spec;
  if (spec.bonded()) {
    rep.strength_key = "pb_coh_pa";
  } else if (spec.attractive()) {
    if (mentions_attraction(in.unsupported))
      rep.note = "arr_f0_n not tuned: the kernel does not model attraction yet, so it has no "
                 "effect on c; only fric is searched";
    else
      rep.strength_key = "arr_f0_n";
  } else {
    rep.note = "material has neither bonds nor attraction: nothing gives cohesion; only fric "
               "is searched";
  }
  auto strength = [&](const scenario::MaterialSpec& m) {
    return rep.strength_key == "pb_coh_pa" ? m.pb_coh_pa
           : rep.strength_key == "arr_f0_n" ? m.arr_f0_n
                                             : 0.0;
  };
  auto set_strength = [&](scenario::MaterialSpec& m, double v) {
    if (rep.strength_key == "pb_coh_pa") m.pb_coh_pa = v;
    else if (rep.strength_key == "arr_f0_n") m.arr_f0_n = v;
  };
  const double c_tol = c_tolerance(in);
  double best_score = std::numeric_limits<double>::infinity();
  for (int it = 0; it < budget; ++it) {
    if (progress)
      progress(fmt::format("fit run {}/{}: fric = {:.4g}{}", it + 1, budget, spec.fric,
                           rep.strength_key.empty()
                               ? std::string{}
                               : fmt::format(", {} = {:.4g}", rep.strength_key, strength(spec))));
    const BiaxialSetup setup = setup_for(in, spec);
    CalibrationRun run = run_calibration(sp, setup, in.confinements_pa, threads, progress);
    FitStep st;
    st.fric = spec.fric;
    st.strength = strength(spec);
    st.c_pa = run.fit.c_pa;
    st.phi_deg = run.fit.phi_deg;
    st.residual_pa = run.fit.residual_pa.value_or(0.0);
    st.wall_seconds = run.wall_seconds;
    rep.path.push_back(st);
    const bool have = st.c_pa && st.phi_deg;
    const bool c_ok = have && std::abs(*st.c_pa - in.target_c_pa) <= c_tol;
    const bool phi_ok = have && std::abs(*st.phi_deg - in.target_phi_deg) <= kFitPhiToleranceDeg;
    const double score = have ? std::abs(*st.c_pa - in.target_c_pa) / c_tol +
                                    std::abs(*st.phi_deg - in.target_phi_deg) / kFitPhiToleranceDeg
                              : std::numeric_limits<double>::infinity();
    if (rep.path.size() == 1) rep.first_run = run;
    if (score < best_score || rep.path.size() == 1) {
      best_score = score;
      rep.best = spec;
      rep.best_index = rep.path.size() - 1;
      rep.best_run = std::move(run);
    }
    if (c_ok && phi_ok) {
      rep.converged = true;
      break;
    }
    if (!have) {
      rep.note += std::string(rep.note.empty() ? "" : "; ") +
                  "stopped: the tests gave no Mohr-Coulomb envelope to steer by";
      break;
    }
    if (rep.strength_key.empty() && phi_ok) break;  // nothing else can be tuned
    const FitStep* prev = rep.path.size() >= 2 ? &rep.path[rep.path.size() - 2] : nullptr;
    // phi <- fric
    if (!phi_ok) {
      const double f = spec.fric, phi = *st.phi_deg, pt = in.target_phi_deg;
      double fn = f > 0.0 ? f * std::tan(pt * std::numbers::pi / 180.0) / std::tan(std::max(phi, 1.0) * std::numbers::pi / 180.0)
                          : 0.3;
      if (prev && prev->phi_deg && std::abs(prev->fric - f) > 1e-12) {
        const double slope = (phi - *prev->phi_deg) / (f - prev->fric);
        if (slope > 1e-3) fn = f + (pt - phi) / slope;
      }
      if (f > 0.0) fn = std::clamp(fn, 0.5 * f, 2.0 * f);
      spec.fric = std::clamp(fn, 0.0, 5.0);
    }
    // c <- strength
    if (!rep.strength_key.empty() && !c_ok) {
      const double x = strength(spec), c = *st.c_pa, ct = in.target_c_pa;
      double xn = x > 0.0 ? x * std::clamp(ct / std::max(c, 0.1 * ct), 0.25, 4.0) : ct;
      if (prev && prev->c_pa && std::abs(prev->strength - x) > 1e-12 * std::max(x, 1.0)) {
        const double slope = (c - *prev->c_pa) / (x - prev->strength);
        if (slope > 0.0) xn = x + (ct - c) / slope;
      }
      if (x > 0.0) xn = std::clamp(xn, 0.25 * x, 4.0 * x);
      set_strength(spec, std::max(xn, 0.0));
    }
  }
  return rep;
}

std::string fitted_material_toml(const CalibrationInput& in, const FitReport& fit) {
  std::ostringstream o;
  const FitStep& b = fit.path.at(fit.best_index);
  o << "# Fitted by `runout calibrate --fit` from " << in.scenario << "\n";
  o << fmt::format("# biaxial tests at {} kPa: c = {} kPa, phi = {} deg (targets {:.1f} kPa, "
                   "{:.1f} deg){}\n",
                   fmt::join([&] {
                     std::vector<std::string> v;
                     for (double s : in.confinements_pa) v.push_back(fmt::format("{:.0f}", s / 1e3));
                     return v;
                   }(), ", "),
                   b.c_pa ? fmt::format("{:.1f}", *b.c_pa / 1e3) : "n/a",
                   b.phi_deg ? fmt::format("{:.1f}", *b.phi_deg) : "n/a", in.target_c_pa / 1e3,
                   in.target_phi_deg, fit.converged ? "" : " - NOT within tolerance");
  o << "[materials." << in.spec.name << "]\n";
  nlohmann::json m = in.material_resolved;
  if (!m.is_object()) m = nlohmann::json::object();
  m["fric"] = fit.best.fric;
  if (fit.strength_key == "pb_coh_pa") m["pb_coh_pa"] = fit.best.pb_coh_pa;
  if (fit.strength_key == "arr_f0_n") m["arr_f0_n"] = fit.best.arr_f0_n;
  for (const auto& [k, v] : m.items()) {
    if (v.is_null()) continue;
    const bool fitted = k == "fric" || k == fit.strength_key;
    if (v.is_number_float()) {
      std::string t = fmt::format("{:.6g}", v.get<double>());
      if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // a TOML float
      o << k << " = " << t << (fitted ? "   # searched by --fit" : "") << "\n";
    }
    else
      o << k << " = " << v.dump() << "\n";
  }
  return o.str();
}

}  // namespace runout::calibrate
