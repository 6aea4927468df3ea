#include "app/batch/transect_batch.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>

#include <omp.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/batch/ranks.hpp"
#include "app/limits.hpp"
#include "app/output_files.hpp"
#include "app/run/run_outputs.hpp"
#include "app/run/run_transect.hpp"

namespace runout::batch {

namespace {

// Each message is one line in one write (fmt::print), not several: the ranks of an MPI job
// share stderr, and with one write per piece their lines were interleaved mid-line.
// What a job's folder holds from before: looked at or not (the look threw: run_one looks
// again, where an exception fails this job alone), and a finished result with the same
// inputs (run::finished_with), its transect.json.
struct Earlier {
  bool looked = false;
  std::optional<nlohmann::json> result;
};

Earlier look_in_folder(const TransectJob& job) {
  Earlier e;
  nlohmann::json done;
  if (run::finished_with(job.dir, run::run_digest(*job.scenario, job.input.id), done))
    e.result = std::move(done);
  e.looked = true;
  return e;
}

std::string clock_text(double s) {
  if (s < 0) return "--:--";
  const auto t = static_cast<long>(s + 0.5);
  return t >= 3600 ? fmt::format("{}:{:02d}:{:02d}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{:d}:{:02d}", t / 60, t % 60);
}

// One run's progress on stderr: each stage on a line; while it runs, a bar redrawn in place
// when `bar` (a terminal, the run alone), else a line at most every 10 s.
class ProgressPrinter {
 public:
  ProgressPrinter(std::string head, bool quiet, bool bar)
      : head_(std::move(head)), quiet_(quiet), bar_(bar) {}
  void operator()(const run::Progress& p) {
    if (quiet_) return;
    if (p.stage != "running") {
      end_line();
      fmt::print(stderr, "{}: {}\n", head_, p.stage);
      return;
    }
    const double frac = p.duration_s > 0 ? std::min(1.0, p.t_s / p.duration_s) : 0.0;
    const auto now = std::chrono::steady_clock::now();
    if (bar_) {
      const int width = 30, full = static_cast<int>(frac * width);
      fmt::print(stderr, "\r{} [{}{}] t = {:.1f}/{:.0f} s, {:.0f} steps/s, ETA {}   ", head_,
                 std::string(full, '#'), std::string(width - full, '-'), p.t_s, p.duration_s,
                 p.steps_per_s, clock_text(p.eta_s));
      std::fflush(stderr);
      open_line_ = true;
    } else if (std::chrono::duration<double>(now - last_).count() >= 10.0) {
      fmt::print(stderr, "{}: t = {:.1f} of {:.0f} s, {:.0f} steps/s, ETA {}\n", head_, p.t_s,
                 p.duration_s, p.steps_per_s, clock_text(p.eta_s));
      last_ = now;
    }
  }
  void end_line() {
    if (open_line_) fmt::print(stderr, "\n");
    open_line_ = false;
  }

 private:
  std::string head_;
  bool quiet_, bar_;
  bool open_line_ = false;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// `earlier`: what the caller found in the job's folder (looked at here if it could not).
// `bar`: the progress as a bar (ProgressPrinter).
JobOutcome run_one(const TransectJob& job, const std::string& prefix, bool quiet,
                   Earlier earlier, const JobControl& control, bool bar) {
  JobOutcome out;
  out.ran_here = true;
  const std::string head = prefix + job.label;
  ProgressPrinter progress(head, quiet, bar);
  try {
    if (control.reuse) {
      if (!earlier.looked) earlier = look_in_folder(job);
      if (earlier.result) {
        if (!quiet) fmt::print(stderr, "{}: finished earlier with the same inputs, reused\n", head);
        out.ok = out.reused = true;
        out.result = std::move(*earlier.result);
        return out;
      }
      if (!quiet) fmt::print(stderr, "{}: not simulated yet (or with other inputs): running it\n", head);
    }
    app::make_output_dir(job.dir);
    run::RunControl rc;
    rc.resume = control.reuse;  // a checkpoint with the same inputs is continued
    rc.checkpoint_every_s = control.checkpoint_every_s;
    rc.stop_after_steps = control.stop_after_steps;
    rc.progress = [&](const run::Progress& p) { progress(p); };
    const run::TransectRun r = run::run_transect(*job.scenario, job.input, job.dir, rc);
    progress.end_line();
    if (!r.complete) {
      out.stopped = true;
      if (!quiet)
        fmt::print(stderr, "{}: stopped after {} steps (--stop-after-steps); checkpoint written, "
                           "continue with --resume\n", head, r.steps);
      return out;
    }
    out.result = run::write_transect_outputs(*job.scenario, r, job.dir);
    std::error_code ec;
    std::filesystem::remove(job.dir / "checkpoint.h5", ec);
    out.ok = true;
    out.wall_s = r.wall_s;
    if (!quiet)
      fmt::print(stderr, "{}: {} particles, {} steps, {:.1f} s simulated ({}), {:.1f} s wall\n", head,
                 r.slope.particles.size(), r.steps, r.simulated_s, r.stop_reason, r.wall_s);
  } catch (const std::exception& e) {
    progress.end_line();
    out.error = e.what();
    fmt::print(stderr, "runout: {} failed: {}\n", head, e.what());
  }
  return out;
}

}  // namespace

Concurrency choose_concurrency(int requested, int threads, std::size_t pending, double job_bytes,
                               double available_bytes) {
  Concurrency c;
  threads = std::max(threads, 1);
  const auto most = static_cast<long long>(std::max<std::size_t>(pending, 1));
  long long jobs = requested > 0 ? requested : threads;
  jobs = std::min(jobs, most);
  if (requested <= 0 && job_bytes > 0.0 && available_bytes > 0.0) {
    const double fit = std::floor(0.8 * available_bytes / job_bytes);
    if (fit < static_cast<double>(jobs)) {
      jobs = std::max(1LL, static_cast<long long>(fit));
      c.memory_bound = true;
    }
  }
  c.jobs = static_cast<int>(jobs);
  c.threads_per_job = std::max(1, threads / c.jobs);
  return c;
}

double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kib = 0.0;
  std::string unit;
  while (f >> key >> kib) {
    std::getline(f, unit);
    if (key == "MemAvailable:") return kib * 1024.0;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES), size = sysconf(_SC_PAGESIZE);
  return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

std::vector<JobOutcome> run_transect_jobs(const std::vector<TransectJob>& jobs, bool quiet,
                                          int requested_jobs, Concurrency* used,
                                          const JobControl& control) {
  const Ranks r = ranks();
  const std::string prefix = r.size > 1 ? fmt::format("[rank {}/{}] ", r.rank, r.size) : "";
  // No rank writes before every rank has made its list. Callers list from the files there
  // (`runout map` leaves out a line whose envelopes.csv was made elsewhere: no
  // transect.json beside it), and a rank that started late once found the envelopes.csv
  // another rank had just written, before its transect.json, and left that line out: the
  // lists differed (CI of fcecd1f: job 3 reported to rank 0, which had 3 jobs; reproduced
  // by holding rank 0 back 300 ms, gone with this barrier).
  barrier();
  std::vector<JobOutcome> out(jobs.size());
  // This rank's jobs, in job order, and how many of them go at once: those still to run
  // (not finished with the same inputs) decide, with the largest one's memory.
  std::vector<std::size_t> own;
  std::vector<Earlier> earlier(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!r.owns(i)) continue;
    own.push_back(i);
    if (!control.reuse) {
      earlier[i].looked = true;  // nothing to reuse
      continue;
    }
    try {
      earlier[i] = look_in_folder(jobs[i]);
    } catch (const std::exception&) {  // run_one looks again and reports it as this job's
    }
  }
  std::vector<std::size_t> pending_jobs;
  for (const std::size_t i : own)
    if (!earlier[i].result) pending_jobs.push_back(i);
  const std::size_t pending = pending_jobs.size();
  const int threads = omp_get_max_threads();
  // The memory estimate matters only to the automatic count, and only if it could be > 1.
  double job_bytes = 0.0, available = 0.0;
  if (requested_jobs == 0 && std::min<std::size_t>(static_cast<std::size_t>(threads), pending) > 1) {
    for (const std::size_t i : pending_jobs)
      job_bytes = std::max(job_bytes, app::estimated_run_bytes(*jobs[i].scenario, jobs[i].input));
    // The ranks on this machine share its memory: each counts on its part.
    available = available_memory_bytes() / std::max(1, r.node_size);
  }
  const Concurrency c =
      requested_jobs == 1 ? Concurrency{1, threads, false}
                          : choose_concurrency(requested_jobs, threads, pending, job_bytes, available);
  if (used != nullptr) *used = c;
  // A bar only where it can be redrawn alone: one run at a time, one process, a terminal.
  const bool bar = c.jobs == 1 && r.size == 1 && isatty(fileno(stderr)) != 0;
  if (c.jobs == 1) {
    for (const std::size_t i : own) {
      out[i] = run_one(jobs[i], prefix, quiet, std::move(earlier[i]), control, bar);
      out[i].rank = r.rank;
    }
  } else {
    if (!quiet)
      fmt::print(stderr, "{}{} transect runs at once, {} thread{} each{}\n", prefix, c.jobs,
                 c.threads_per_job, c.threads_per_job == 1 ? "" : "s",
                 c.memory_bound ? fmt::format(" (memory: about {:.0f} MB a run, {:.0f} MB available)",
                                              job_bytes / 1e6, available / 1e6)
                                : "");
    // Workers take the next job in order as they finish one. Each worker's OpenMP regions
    // are its own team (an OpenMP thread count is per thread, so each sets its own); only
    // this thread calls MPI (MpiSession: funneled).
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      omp_set_num_threads(c.threads_per_job);
      for (std::size_t k = next++; k < own.size(); k = next++) {
        const std::size_t i = own[k];
        try {
          out[i] = run_one(jobs[i], prefix, quiet, std::move(earlier[i]), control, false);
        } catch (...) {  // run_one reports std::exception itself; anything else ends here
          out[i] = JobOutcome{};
          out[i].ran_here = true;
          out[i].error = "failed with an exception that is not a std::exception";
          fmt::print(stderr, "runout: {}{} {}\n", prefix, jobs[i].label, out[i].error);
        }
        out[i].rank = r.rank;
      }
    };
    std::vector<std::thread> workers;
    try {
      for (int w = 1; w < c.jobs; ++w) workers.emplace_back(work);
    } catch (const std::system_error& e) {  // no more threads: the ones started do the rest
      fmt::print(stderr, "runout: {}started {} of {} workers ({}); the batch goes on with those\n",
                 prefix, workers.size() + 1, c.jobs, e.what());
    }
    work();  // this thread is a worker too, then back to its own thread count
    omp_set_num_threads(threads);
    for (auto& w : workers) w.join();
  }
  nlohmann::json mine = nlohmann::json::array();
  for (const std::size_t i : own)
    mine.push_back({{"job", i}, {"ok", out[i].ok}, {"reused", out[i].reused},
                    {"stopped", out[i].stopped}, {"wall_s", out[i].wall_s}, {"error", out[i].error}});
  // Every rank's outcomes to rank 0 (this also waits for every rank to finish its jobs).
  const std::vector<std::string> all = gather_to_root(mine.dump());
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (static_cast<int>(k) == r.rank) continue;
    for (const auto& j : nlohmann::json::parse(all[k])) {
      const auto i = j.at("job").get<std::size_t>();
      if (i >= out.size())  // the lists differ: a bug, not bad input
        throw std::logic_error(fmt::format("rank {} reported job {} of a batch of {} on rank 0: the ranks "
                                           "listed different jobs", k, i, out.size()));
      JobOutcome& o = out[i];
      o.ok = j.at("ok");
      o.reused = j.at("reused");
      o.stopped = j.at("stopped");
      o.wall_s = j.at("wall_s");
      o.error = j.at("error");
      o.rank = static_cast<int>(k);
    }
  }
  return out;
}

}  // namespace runout::batch
