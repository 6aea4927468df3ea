// `runout run SCENARIO --out DIR [--threads N] [--resume] [--transect ID]`: prepare, settle,
// trigger and simulate each transect of the scenario; per transect a folder with
// envelopes.csv, series.csv, run.h5 + run.xdmf, figures and transect.json; then
// summary.json over all of them (docs/outputs.md). A transect that fails is reported and
// the others still run; the exit status is then non-zero.
#include "app/cmd_run.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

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
  bool resume = false;
  std::vector<std::string> only;
  std::uint64_t stop_after_steps = 0;
  double checkpoint_every_s = -1.0;
  bool quiet = false;
};

std::string clock_text(double s) {
  if (s < 0) return "--:--";
  const auto t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{:d}:{:02d}", t / 60, t % 60);
}

// A progress bar on a terminal, plain lines (at most one every 10 s) otherwise.
class ProgressSink {
 public:
  explicit ProgressSink(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}
  void operator()(const run::Progress& p) {
    if (quiet_) return;
    const auto now = std::chrono::steady_clock::now();
    if (p.stage != "running") {
      end_line();
      std::cerr << p.transect << ": " << p.stage << "\n";
      return;
    }
    const double frac = p.duration_s > 0 ? std::min(1.0, p.t_s / p.duration_s) : 0.0;
    if (tty_) {
      const int width = 30, full = static_cast<int>(frac * width);
      std::cerr << "\r" << p.transect << " [" << std::string(full, '#')
                << std::string(width - full, '-') << "] "
                << fmt::format("t = {:.1f}/{:.0f} s, {:.0f} steps/s, ETA {}   ", p.t_s,
                               p.duration_s, p.steps_per_s, clock_text(p.eta_s))
                << std::flush;
      open_line_ = true;
    } else if (std::chrono::duration<double>(now - last_).count() >= 10.0) {
      std::cerr << fmt::format("{}: t = {:.1f} of {:.0f} s, {:.0f} steps/s, ETA {}\n",
                               p.transect, p.t_s, p.duration_s, p.steps_per_s, clock_text(p.eta_s));
      last_ = now;
    }
  }
  void end_line() {
    if (open_line_) std::cerr << "\n";
    open_line_ = false;
  }

 private:
  bool quiet_, tty_;
  bool open_line_ = false;
  std::chrono::steady_clock::time_point last_{};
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
  ProgressSink sink(o.quiet);
  nlohmann::json summary = {{"scenario", sc.file.string()}, {"site", sc.site.name},
                            {"runout", "0.1.0"}, {"threads", omp_get_max_threads()},
                            {"transects", nlohmann::json::array()},
                            {"failures", nlohmann::json::array()}};
  bool incomplete = false;
  for (const run::TransectInput& in : inputs) {
    const std::filesystem::path dir = out / in.id;
    nlohmann::json done;
    if (o.resume && run::finished_with(dir, run::run_digest(sc, in.id), done)) {
      std::cerr << in.id << ": finished earlier, reused\n";
      summary["transects"].push_back(done);
      continue;
    }
    try {
      make_output_dir(dir);
      run::RunControl rc;
      rc.resume = o.resume;
      rc.progress = [&](const run::Progress& p) { sink(p); };
      rc.checkpoint_every_s = o.checkpoint_every_s;
      rc.stop_after_steps = o.stop_after_steps;
      const run::TransectRun r = run::run_transect(sc, in, dir, rc);
      sink.end_line();
      if (!r.complete) {
        std::cerr << in.id << ": stopped after " << r.steps << " steps (--stop-after-steps); "
                  << "checkpoint written, continue with --resume\n";
        incomplete = true;
        continue;
      }
      nlohmann::json j = run::write_transect_outputs(sc, r, dir);
      std::error_code ec;
      std::filesystem::remove(dir / "checkpoint.h5", ec);
      std::cerr << fmt::format("{}: {} particles, {} steps, {:.1f} s simulated ({}), {:.1f} s wall\n",
                               in.id, r.slope.particles.size(), r.steps, r.simulated_s,
                               r.stop_reason, r.wall_s);
      summary["transects"].push_back(j);
    } catch (const std::exception& e) {
      sink.end_line();
      std::cerr << "runout: transect " << in.id << " failed: " << e.what() << "\n";
      summary["failures"].push_back({{"transect", in.id}, {"error", e.what()}});
    }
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
