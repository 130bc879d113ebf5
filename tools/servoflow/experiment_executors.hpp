#pragma once
// The ways `servoflow experiment` makes its runs; each leaves the same runs/<name>/ folders and
// result.yaml files (experiment_runs.hpp), so the summary does not know which one ran:
//   process  one child `servoflow run` per run, --jobs at a time, each on its own DDS domain;
//   local    (the default) --jobs batch workers, children `servoflow experiment FILE --out DIR
//            --worker` that make run after run in one process (plugins loaded once, no DDS
//            participant), fed one run name at a time over a pipe;
//   slurm    a Slurm job array whose every task is such a worker with a list of runs
//            (slurm_executor.cpp).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "experiment_runner.hpp"
#include "experiment_runs.hpp"

namespace servoflow::experiment {

struct RunState {
  const PlannedRun* run = nullptr;
  RunStatus status = RunStatus::pending;
  RunResult result;    // filled from result.yaml once finished
  bool resumed = false;  // finished before this invocation (--resume)
};

struct ExecutorContext {
  const ExperimentSpec& x;
  const ExperimentOptions& o;
  RunSettings settings;
  std::filesystem::path out;
  std::string exe;     // this binary, re-executed for children
};

// Each makes the runs still pending and sets their status; false when interrupted (Ctrl-C).
bool run_processes(const ExecutorContext& c, std::vector<RunState>& runs);
bool run_local(const ExecutorContext& c, std::vector<RunState>& runs);
bool run_slurm(const ExecutorContext& c, std::vector<RunState>& runs);

// `--worker`: run names on stdin, one a line, each made in this process; "done NAME STATUS" on
// stdout after each. The local executor's children and the Slurm tasks.
int run_worker(const ExperimentOptions& o);

// The command line of a worker for these options (without the binary); absolute paths for a
// worker that starts in another folder (a Slurm task).
std::vector<std::string> worker_arguments(const ExperimentOptions& o, bool absolute);

// "name: 12/1000 runs done, 1 failed, 8.3 s, ETA 61 s" on a terminal, redrawn in place.
class Progress {
 public:
  Progress(bool on, std::string name, std::size_t total, std::size_t already_done)
      : on_(on), name_(std::move(name)), total_(total), before_(already_done), start_(std::chrono::steady_clock::now()) {}
  void show(std::size_t done, std::size_t failed, const std::string& extra = "") {
    if (!on_) return;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::size_t now = done > before_ ? done - before_ : 0, left = total_ - done;
    std::string eta = now > 0 && left > 0 ? ", ETA " + std::to_string(static_cast<long>(t / static_cast<double>(now) * left + 0.5)) + " s" : "";
    std::fprintf(stderr, "\r\033[K%s: %zu/%zu runs done%s, %.1f s%s%s", name_.c_str(), done, total_,
                 failed ? (", " + std::to_string(failed) + " failed").c_str() : "", t, eta.c_str(), extra.c_str());
    std::fflush(stderr);
  }
  void note(const char* what) {
    if (!on_) return;
    std::fprintf(stderr, "; %s", what);
    std::fflush(stderr);
  }
  void finish() {
    if (on_) std::fputs("\n", stderr);
  }
  bool on() const { return on_; }

 private:
  bool on_;
  std::string name_;
  std::size_t total_, before_;
  std::chrono::steady_clock::time_point start_;
};

// Counts for a progress line.
void count_states(const std::vector<RunState>& runs, std::size_t& done, std::size_t& failed);

}  // namespace servoflow::experiment
