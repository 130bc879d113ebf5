#pragma once
// `servoflow experiment FILE --out DIR`: every run of an experiment file (a study's every sweep
// point and Monte Carlo sample), made by one of the executors of experiment_executors.hpp; then
// the metrics of each run, DIR/summary.csv, DIR/summary.md (a study's statistics too), a copy of
// the experiment file and the plots. A failed run does not stop the others; it is marked failed
// in the summary, and the command exits 1 (0 with keep_going).

#include <string>
#include <vector>

namespace servoflow {

struct ExperimentOptions {
  std::string file;
  std::string out_dir;
  int jobs = 0;                        // <= 0: the number of cores
  int domain = 0;                      // process executor (and --observe): domain .. domain + jobs - 1
  std::vector<std::string> sets;       // applied to every run, after the file's own
  std::vector<std::string> only;       // run only these runs (empty = all); a study's case or one run
  long samples = 0;                    // > 0: the study's first N Monte Carlo samples (a quick look, CI)
  bool keep_going = false;             // exit 0 even when some runs failed
  bool progress = true;                // a progress line, only when stderr is a terminal
  std::string executor = "local";      // local (batched workers) | process (one per run) | slurm
  std::string partition;               // slurm: sbatch --partition
  int batch = 25;                      // slurm: runs per array task
  double poll_s = 2.0;                 // slurm: seconds between looks at the queue
  bool resume = false;                 // keep the runs that have a result.yaml made with today's settings
  bool retry_failed = false;           // with resume: make the failed ones again too
  std::string recordings;              // "" = the file's choice; else all | failed | none
  bool observe = false;                // local: batched runs publish on DDS, worker i on domain + i
  bool worker = false;                 // internal: be a batch worker (run names on stdin)
};

int run_experiment(const ExperimentOptions& options);

}  // namespace servoflow
