#pragma once
// `servoflow experiment FILE --out DIR`: every run of an experiment file as a child process
// (`servoflow run GRAPH --variant ... --set ... --record DIR/runs/NAME --domain D --no-progress`,
// the binary re-executed through /proc/self/exe), up to `jobs` at a time, each concurrent run on
// its own DDS domain; then the metrics of each run, DIR/summary.csv, DIR/summary.md, a copy of
// the experiment file and the plots. A failed run does not stop the others; it is marked
// failed in the summary, and the command exits 1 (0 with keep_going).

#include <string>
#include <vector>

namespace servoflow {

struct ExperimentOptions {
  std::string file;
  std::string out_dir;
  int jobs = 0;                        // <= 0: the number of cores
  int domain = 0;                      // runs use domain .. domain + jobs - 1
  std::vector<std::string> sets;       // applied to every run, after the file's own
  std::vector<std::string> only;       // run only these runs (empty = all)
  bool keep_going = false;             // exit 0 even when some runs failed
  bool progress = true;                // a progress line, only when stderr is a terminal
};

int run_experiment(const ExperimentOptions& options);

}  // namespace servoflow
