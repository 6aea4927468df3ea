// `runout run SCENARIO --out DIR [--threads N] [--jobs N] [--resume] [--transect ID]`:
// prepare, settle, trigger and simulate each transect of the scenario, several at once when
// there are threads for them (app/batch/transect_batch.hpp); per transect a folder with
// envelopes.csv, series.csv, run.h5 + run.xdmf, figures and transect.json; then
// summary.json over all of them (docs/outputs.md). A transect that fails is reported and
// the others still run; the exit status is then non-zero.
#include "app/cmd_run.hpp"

#include <omp.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/batch/transect_batch.hpp"
#include "app/limits.hpp"
#include "app/output_files.hpp"
#include "app/run/run_outputs.hpp"
#include "app/run/run_transect.hpp"
#include "app/scenario/scenario.hpp"

namespace runout::app {

namespace {

struct RunOptions {
  std::string scenario;
  std::string out;
  int threads = 0;
  int jobs = 0;  ///< transects at once (batch::choose_concurrency); 0 = auto
  bool resume = false;
  std::vector<std::string> only;
  std::uint64_t stop_after_steps = 0;
  double checkpoint_every_s = -1.0;
  bool quiet = false;
};

int run_all(const RunOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const scenario::Scenario sc = scenario::load_scenario(o.scenario);
  const int threads = o.threads > 0 ? o.threads : sc.run.threads;
  if (threads > 0) omp_set_num_threads(threads);
  const std::filesystem::path out = o.out.empty() ? sc.output.directory : std::filesystem::path(o.out);
  std::vector<run::TransectInput> inputs = run::load_transects(sc);
  if (!o.only.empty()) {
    std::vector<run::TransectInput> kept;
    for (auto& t : inputs)
      if (std::find(o.only.begin(), o.only.end(), t.id) != o.only.end()) kept.push_back(std::move(t));
    if (kept.empty()) throw std::runtime_error("--transect: none of the given ids is in " + o.scenario);
    inputs = std::move(kept);
  }
  // Sizes that would exhaust memory or disk are refused before anything is packed or
  // written (app/limits.hpp); the output folder is made only after this check.
  check_run_limits(sc, inputs);
  make_output_dir(out);
  auto scenario = std::make_shared<const scenario::Scenario>(sc);
  std::vector<batch::TransectJob> jobs;
  for (const run::TransectInput& in : inputs)
    jobs.push_back({"transect " + in.id, scenario, in, out / in.id});
  batch::JobControl control;
  control.reuse = o.resume;
  control.checkpoint_every_s = o.checkpoint_every_s;
  control.stop_after_steps = o.stop_after_steps;
  batch::Concurrency used;
  const std::vector<batch::JobOutcome> outcomes =
      batch::run_transect_jobs(jobs, o.quiet, o.jobs, &used, control);
  nlohmann::json summary = {{"scenario", sc.file.string()}, {"site", sc.site.name},
                            {"runout", "0.1.0"}, {"threads", used.threads_per_job},
                            {"runs_at_once", used.jobs},
                            {"transects", nlohmann::json::array()},
                            {"failures", nlohmann::json::array()}};
  bool incomplete = false;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const batch::JobOutcome& oc = outcomes[i];
    if (oc.stopped)
      incomplete = true;
    else if (oc.ok)
      summary["transects"].push_back(oc.result);
    else
      summary["failures"].push_back({{"transect", jobs[i].input.id}, {"error", oc.error}});
  }
  summary["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (incomplete) return 3;
  write_atomically(out / "summary.json", [&](std::ostream& f) { f << summary.dump(2) << '\n'; });
  // Marker checks on the console.
  for (const auto& t : summary["transects"])
    for (const auto& m : t["markers"])
      if (m.contains("field_check"))
        std::cout << fmt::format("{} / {}: deposit {:.2f} m (mean), {:.2f} m (max); field {}{}\n",
                                 t["transect"].get<std::string>(), m["name"].get<std::string>(),
                                 m["deposit_depth_mean_m"].get<double>(),
                                 m["deposit_depth_max_m"].get<double>(),
                                 m["field_check"].contains("value_m")
                                     ? fmt::format("{} m", m["field_check"]["value_m"].get<double>())
                                     : std::string("-"),
                                 m["field_check"].contains("result")
                                     ? " -> " + m["field_check"]["result"].get<std::string>()
                                     : std::string());
  std::cout << "wrote " << (out / "summary.json").string() << "\n";
  if (!summary["failures"].empty()) {
    std::cerr << "runout: " << summary["failures"].size() << " of " << inputs.size()
              << " transects failed (see summary.json)\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand(
      "run", "Simulate every transect of a scenario: pack, settle, trigger, run out; writes "
             "per transect envelopes.csv, series.csv, run.h5/run.xdmf, figures, transect.json, "
             "then summary.json (docs/outputs.md)");
  cmd->add_option("scenario", o->scenario, "scenario file (TOML; see `runout help scenario`)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "output folder (default: the scenario's output.directory)");
  cmd->add_option("--threads", o->threads, "OpenMP threads (0 = the scenario's run.threads, else all)")
      ->check(CLI::Range(0, 1024));
  cmd->add_option("--jobs", o->jobs,
                  "transects run at once, each on threads / jobs OpenMP threads; 0 = auto: one "
                  "per thread, at most the transects to run, fewer if memory is short. The "
                  "results do not depend on it")
      ->check(CLI::Range(0, 1024));
  cmd->add_flag("--resume", o->resume,
                "reuse finished transects and continue interrupted ones from their last "
                "checkpoint (same results as an uninterrupted run)");
  cmd->add_option("--transect", o->only, "run only these transect ids");
  cmd->add_option("--checkpoint-every", o->checkpoint_every_s,
                  "wall seconds between checkpoints (default: the scenario's run.checkpoint_every_s)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stop-after-steps", o->stop_after_steps,
                  "stop each transect after this many steps past the trigger and write a "
                  "checkpoint (for testing --resume)");
  cmd->add_flag("--quiet", o->quiet, "no progress output");
  cmd->callback([o]() { throw CLI::RuntimeError(run_all(*o)); });
}

}  // namespace runout::app
