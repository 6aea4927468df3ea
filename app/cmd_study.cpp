// `runout study`: speed against error (issue 7). The scenario is run once per variant (a
// combination of --vary values) with the run pipeline of `runout run` into DIR/<variant>/,
// a finished variant with the same inputs (digest) being reused, and each variant's outputs
// are compared with the reference variant's: app/study/study.hpp writes the tables and the
// figure. Every --vary value is checked as a scenario file would be before anything runs.
#include "app/cmd_study.hpp"

#include <omp.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "app/batch/transect_batch.hpp"
#include "app/limits.hpp"
#include "app/output_files.hpp"
#include "app/run/run_transect.hpp"
#include "app/scenario/scenario.hpp"
#include "app/study/study.hpp"
#include "app/study/vary.hpp"
#include "core/error.hpp"

namespace runout::app {

namespace {

struct StudyOptions {
  std::string scenario;
  std::vector<std::string> vary;
  bool zip = false;
  std::string out;
  int threads = 0;
  int jobs = 1;  ///< variant runs at once (batch::choose_concurrency); 1: one after another
  std::vector<std::string> only;
  int reference = 0;  ///< 1-based; 0 = the finest
  double tolerance = 0.1;
  bool quiet = false;
};

std::optional<double> as_number(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// The transect's folder holds a finished result with these inputs (run::finished_with).
bool finished_with(const std::filesystem::path& dir, const std::string& digest) {
  nlohmann::json j;
  return run::finished_with(dir, digest, j);
}

struct Planned {
  study::Variant variant;
  std::shared_ptr<const scenario::Scenario> sc;
  std::vector<run::TransectInput> inputs;
};

int run_study(const StudyOptions& o) {
  const std::filesystem::path file = std::filesystem::absolute(o.scenario).lexically_normal();
  std::string text;
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error(file.string() + ": cannot open the scenario file");
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }
  // The scenario as it is (its own messages, with lines), then the same serialised again:
  // the variants are made that way, so the round trip must not change a value.
  const scenario::Scenario base = scenario::load_scenario(file);
  if (study::load_with(text, file, {}, "runout study").resolved != base.resolved)
    throw std::logic_error("runout study: " + file.string() +
                           " reads differently after a TOML round trip; please report this");

  // --vary arguments, each value checked alone first (the message names the argument).
  std::vector<study::Vary> varies;
  std::vector<std::string> keys;
  for (const std::string& a : o.vary) {
    study::Vary v = study::parse_vary(a);
    for (const auto& k : v.keys) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end())
        throw core::InputError(fmt::format("--vary '{}': key '{}' is already varied by another "
                                           "--vary", a, k));
      keys.push_back(k);
    }
    for (const auto& tuple : v.values) {
      std::vector<study::Setting> settings;
      for (std::size_t k = 0; k < v.keys.size(); ++k) settings.push_back({v.keys[k], tuple[k]});
      study::load_with(text, file, settings,
                       fmt::format("--vary '{}' (value {})", a, fmt::join(tuple, ":")));
    }
    varies.push_back(std::move(v));
  }
  // Combinations: the grid (the first --vary outermost), or paired in order with --zip.
  const std::vector<std::vector<study::Setting>> combos =
      study::combinations(varies, o.zip, "--zip");
  const bool full_keys = study::leaves_repeat(keys);

  std::vector<Planned> plan;
  for (std::size_t c = 0; c < combos.size(); ++c) {
    const std::vector<study::Setting>& settings = combos[c];
    study::Variant v;
    v.number = static_cast<int>(c) + 1;
    v.label = study::label_of(settings, full_keys);
    v.folder = study::folder_of(settings, full_keys);
    v.settings = settings;
    std::vector<std::string> args;
    for (const auto& va : varies) args.push_back("--vary '" + va.argument + "'");
    scenario::Scenario sc = study::load_with(
        text, file, settings,
        fmt::format("{}: variant {} ({})", fmt::join(args, " "), v.number, v.label));
    if (!sc.slope) throw core::InputError(file.string() + ": no [slope]: nothing to run");
    const scenario::MaterialSpec& m = sc.material(sc.slope->material);
    v.mean_diameter_m = 0.5 * (m.dmin_m + m.dmax_m);
    v.record_every_s = sc.output.record_every_s;
    std::vector<run::TransectInput> inputs = run::load_transects(sc);
    if (!o.only.empty()) {
      std::vector<run::TransectInput> kept;
      for (auto& t : inputs)
        if (std::find(o.only.begin(), o.only.end(), t.id) != o.only.end()) kept.push_back(std::move(t));
      if (kept.empty())
        throw core::InputError(fmt::format("--transect {}: not a transect of {}",
                                           fmt::join(o.only, ", "), file.string()));
      inputs = std::move(kept);
    }
    plan.push_back({std::move(v), std::make_shared<const scenario::Scenario>(std::move(sc)),
                    std::move(inputs)});
  }
  std::set<std::string> folders;
  for (const auto& p : plan)
    if (!folders.insert(p.variant.folder).second)
      throw core::InputError(fmt::format("--vary: two variants would share the folder '{}'; "
                                         "give values that differ in letters or digits",
                                         p.variant.folder));

  // The reference.
  study::Study st;
  st.scenario = file;
  st.keys = keys;
  st.vary_arguments = o.vary;
  st.zip = o.zip;
  if (o.reference > 0) {
    if (static_cast<std::size_t>(o.reference) > plan.size())
      throw core::InputError(fmt::format("--reference {}: there are {} variants (1 to {})",
                                         o.reference, plan.size(), plan.size()));
    st.reference = static_cast<std::size_t>(o.reference - 1);
    st.reference_reason = "chosen with --reference";
  } else {
    // The finest: the smallest value of the first varied key, ties broken by the first key of
    // the next --vary, and so on (numbers only; otherwise the first variant).
    bool numeric = true;
    std::vector<std::size_t> first_keys;  // index into settings of each --vary's first key
    for (std::size_t a = 0, at = 0; a < varies.size(); at += varies[a].keys.size(), ++a)
      first_keys.push_back(at);
    for (const auto& p : plan)
      for (std::size_t i : first_keys) numeric = numeric && as_number(p.variant.settings[i].value);
    if (numeric) {
      auto key_of = [&](const Planned& p) {
        std::vector<double> k;
        for (std::size_t i : first_keys) k.push_back(*as_number(p.variant.settings[i].value));
        return k;
      };
      for (std::size_t i = 1; i < plan.size(); ++i)
        if (key_of(plan[i]) < key_of(plan[st.reference])) st.reference = i;
      st.reference_reason = fmt::format("the finest run, taken as the one with the smallest {}{}",
                                        keys[0], varies.size() > 1 ? " (ties: the smallest first key "
                                                                     "of the next --vary)" : "");
    } else {
      st.reference = 0;
      st.reference_reason = fmt::format("the first variant ({} is not a number, so no finest "
                                        "run could be chosen; use --reference N)", keys[0]);
    }
  }

  // Size limits for everything that will be simulated, before the first run.
  for (const auto& p : plan) {
    std::vector<run::TransectInput> to_run;
    for (const auto& t : p.inputs)
      if (!finished_with(std::filesystem::path(o.out) / p.variant.folder / t.id,
                         run::run_digest(*p.sc, t.id)))
        to_run.push_back(t);
    check_run_limits(*p.sc, to_run);
  }

  const int threads = o.threads > 0 ? o.threads : base.run.threads;
  if (threads > 0) omp_set_num_threads(threads);
  st.threads = omp_get_max_threads();
  const std::filesystem::path out(o.out);
  make_output_dir(out);
  // Every variant's transects as one batch (app/batch/transect_batch.hpp): a finished run
  // with the same inputs is reused, a checkpoint continued, a failure reported.
  std::vector<batch::TransectJob> jobs;
  for (const Planned& p : plan)
    for (const run::TransectInput& in : p.inputs)
      jobs.push_back({fmt::format("variant {}/{} ({}) {}", p.variant.number, plan.size(),
                                  p.variant.label, in.id),
                      p.sc, in, out / p.variant.folder / in.id});
  batch::Concurrency used;
  const std::vector<batch::JobOutcome> outcomes = batch::run_transect_jobs(jobs, o.quiet, o.jobs, &used);
  st.threads = used.threads_per_job;
  st.runs_at_once = used.jobs;
  bool failures = false;
  std::size_t job = 0;
  for (Planned& p : plan)
    for (const run::TransectInput& in : p.inputs) {
      const batch::JobOutcome& oc = outcomes[job];
      const std::filesystem::path dir = jobs[job++].dir;
      study::TransectResult tr;
      tr.id = in.id;
      tr.error = oc.error;
      if (oc.ok) {
        try {
          tr = study::read_transect_result(dir);
          tr.reused = oc.reused;
        } catch (const std::exception& e) {
          std::cerr << "runout study: " << dir.string() << ": " << e.what() << "\n";
          tr.ok = false;
          tr.error = e.what();
        }
      }
      failures = failures || !tr.ok;
      p.variant.transects.push_back(std::move(tr));
    }
  for (auto& p : plan) st.variants.push_back(std::move(p.variant));
  const study::Variant& ref = st.variants[st.reference];
  if (!ref.ok())
    throw std::runtime_error(fmt::format("the reference variant {} ({}) did not finish: nothing "
                                         "to compare with; no study files written",
                                         ref.number, ref.label));
  st.tolerance.relative = o.tolerance;
  st.tolerance.length_floor_m = ref.mean_diameter_m;
  st.tolerance.time_floor_s = ref.record_every_s;
  const nlohmann::json j = study::write_study(st, out);
  std::cout << "reference: variant " << ref.number << " (" << ref.label << ")\n";
  if (j["knee"].is_null())
    std::cout << "knee: none (no variant within tolerance)\n";
  else
    std::cout << "knee: variant " << j["knee"]["variant"].get<int>() << " ("
              << j["knee"]["label"].get<std::string>() << ")\n";
  std::cout << "wrote " << (out / "study.md").string() << ", study.csv, study.json, speed_vs_error.png\n";
  return failures ? 1 : 0;
}

}  // namespace

void add_study_command(CLI::App& app) {
  auto o = std::make_shared<StudyOptions>();
  auto* cmd = app.add_subcommand(
      "study",
      "Speed against error: run the scenario with other values of some options (particle "
      "size, time step ...) and compare each run's outputs (marker deposits and arrival times, "
      "runout front, deposit profile) with the finest; writes DIR/study.csv, study.md, "
      "study.json, speed_vs_error.png (docs/speed-vs-error.md)");
  cmd->footer(
      "--vary syntax:\n"
      "  --vary KEY=V1,V2,...        one option, by its dotted name as in `runout help scenario`:\n"
      "                              run.dt_safety, slope.soil_thickness_m, materials.NAME.dmin_m,\n"
      "                              transects[0].spacing_m (one table), markers.KEY (every table)\n"
      "  --vary K1,K2=A1:A2,B1:B2    options varied together, a value per key separated by ':'\n"
      "                              e.g. --vary materials.soil.dmin_m,materials.soil.dmax_m=0.6:1.0,1.0:1.5\n"
      "Values are written as in a scenario file and checked as there (a string may go unquoted).\n"
      "Several --vary make every combination (the first varies slowest), or pair their values in\n"
      "order with --zip. Each variant runs into DIR/<variant>/<transect>/; a finished one with the\n"
      "same inputs is reused. The reference is the variant with the smallest value of the first\n"
      "key (the finest), unless --reference N. An output is within tolerance when its error is at\n"
      "most max(F x the reference's value, one mean particle diameter of the reference for\n"
      "lengths or its record interval for times); the knee is the cheapest variant with every\n"
      "output within tolerance.");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML; see `runout help scenario`)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--vary", o->vary, "KEY=V1,V2,... or K1,K2=A1:A2,B1:B2,... (repeatable; see below)")
      ->required()
      ->allow_extra_args(false);
  cmd->add_flag("--zip", o->zip, "pair the values of several --vary in order instead of the grid");
  cmd->add_option("--out", o->out, "study folder")->required();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0 = the scenario's run.threads, else all)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--jobs", o->jobs,
                  "variant runs at once, each on threads / jobs OpenMP threads (0 = one per "
                  "thread, fewer if memory is short). Default 1: runs side by side share the "
                  "machine, which skews the wall times the study compares")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--transect", o->only, "run only these transect ids");
  cmd->add_option("--reference", o->reference, "variant number (1-based, as in study.md) to compare with")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--tolerance", o->tolerance,
                  "relative tolerance F of the knee (default 0.1 = 10 % of the reference's value)")
      ->check(CLI::Range(1e-6, 10.0));
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  cmd->callback([o]() { throw CLI::RuntimeError(run_study(*o)); });
}

}  // namespace runout::app
