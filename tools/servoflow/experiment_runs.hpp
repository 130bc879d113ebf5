#pragma once
// One run of an experiment from start to result, shared by every executor (one process per run,
// batched workers on this machine, Slurm tasks): the run's folder runs/<name>/ holds its log
// (servoflow.log, first line the equivalent `servoflow run` command), its recording (run.yaml and
// the CSVs the keep policy leaves) and result.yaml: status, exit code, the metrics, and the
// run's variants and sets. result.yaml is written last, by rename, so a run whose result.yaml
// exists is complete: the summary reads only those files, and --resume keeps those runs.

#include <filesystem>
#include <string>
#include <vector>

#include "servoflow/experiment.hpp"
#include "servoflow/runner.hpp"

namespace servoflow::experiment {

enum class RunStatus { pending, running, ok, failed, interrupted, skipped };
const char* status_name(RunStatus s);

struct RunResult {
  RunStatus status = RunStatus::pending;
  int exit_code = 0;
  std::string message;               // failed: the last error line
  std::vector<MetricValue> metrics;  // the experiment's, in order (empty unless ok)
};

// How the runs of one invocation are made.
struct RunSettings {
  KeepRecordings keep = KeepRecordings::all;
  std::vector<std::string> record_topics;  // empty: every topic
  bool dds = false;                        // batched runs: publish on DDS (domain) so they can be watched
  int domain = 0;
};

std::filesystem::path run_dir(const std::filesystem::path& out, const PlannedRun& run);

// Topics the metrics and the recording plots read; empty (record everything) when every run keeps
// its recording.
std::vector<std::string> needed_topics(const ExperimentSpec& x);

// `servoflow run ...` for this run, as a shell would take it (quoted where needed).
std::vector<std::string> run_arguments(const ExperimentSpec& x, const PlannedRun& run, const std::filesystem::path& dir,
                                       const RunSettings& s);
std::string shell_command(const std::vector<std::string>& args);

// The `study:` entry appended to run.yaml: the run's case, point, sample and drawn values ("" outside
// a study). The process executor appends it after its child has written run.yaml.
std::string study_yaml(const ExperimentSpec& x, const PlannedRun& run);

// After the run's process or session ended: its metrics (when it completed), result.yaml, and
// the CSVs removed when the keep policy says so. `message` is the run's own ("completed").
RunResult finish_run(const ExperimentSpec& x, const PlannedRun& run, const std::filesystem::path& dir, int exit_code,
                     const std::string& message, const RunSettings& s);

// The run in this process: its output to its servoflow.log, then finish_run().
RunResult run_in_session(RunSession& session, const ExperimentSpec& x, const PlannedRun& run,
                         const std::filesystem::path& out, const RunSettings& s);

// result.yaml of a finished run; false when there is none, or it was made with other variants
// or sets than `run` has now (why says which).
bool read_result(const std::filesystem::path& dir, const ExperimentSpec& x, const PlannedRun& run, RunResult& r,
                 std::string& why);

// The last line of a log that says what went wrong.
std::string last_error_line(const std::filesystem::path& log);

}  // namespace servoflow::experiment
