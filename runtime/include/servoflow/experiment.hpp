#pragma once
// Experiment files (README, "Experiments"): a graph, the runs to make of it (variants and --set
// overrides), the metrics to compute from each run's recorded CSVs, reference values to show
// next to them, and the plots to draw. The runtime parses them (it owns YAML) and evaluates the
// metrics (it owns the recording format); the `servoflow experiment` command runs the runs as
// child processes and writes the summary and plots. Not part of the plugin SDK.
//
// load_experiment() checks everything that can be checked without running: keys, types, kinds,
// metric and run names, that the graph file exists. It throws ExperimentError listing every
// problem as file:line:col: error: key '...': what was expected, what is valid. Problems that
// only a recording can reveal (a topic that was not recorded, a misspelt field) are reported by
// evaluate_metrics() in the same format, at the metric's key.

#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace servoflow {

class ExperimentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A position in the experiment file (1-based; 0 = unknown).
struct ExperimentWhere {
  int line = 0;
  int column = 0;
};

// Samples with from <= t <= to (seconds) take part.
struct TimeWindow {
  double from = -std::numeric_limits<double>::infinity();
  double to = std::numeric_limits<double>::infinity();
  bool contains(std::int64_t t_ns) const {
    double t = static_cast<double>(t_ns) * 1e-9;
    return t >= from && t <= to;
  }
};

enum class MetricKind {
  max_abs_error,    // max |reference - measured| over the joined samples and the fields
  rms_error,        // sqrt(mean((reference - measured)^2)), all fields pooled
  mean_abs_error,   // mean |reference - measured|, all fields pooled
  max_abs,          // max |value| over the samples and the fields
  min,              // smallest value
  max,              // largest value
  mean,             // mean value, all fields pooled
  any_abs_at_least,  // 1 if some |value| >= threshold, else 0
  max_norm_error,    // max over samples of the Euclidean norm of the error vector over the fields
                     // (e.g. the distance to the path from pose.0 and pose.2)
  rms_norm_error,    // sqrt(mean over samples of that norm squared)
  max_path_distance,  // max over the measured samples of their distance to the reference's PATH:
                      // the polyline through the reference's samples in the fields' space (the
                      // normal distance to the path; unlike the errors above, timing does not count)
  rms_path_distance   // sqrt(mean over the measured samples of that distance squared)
};
const char* metric_kind_name(MetricKind kind);
bool is_error_metric(MetricKind kind);

struct MetricSpec {
  std::string name;
  MetricKind kind = MetricKind::max_abs;
  std::string topic;
  std::vector<std::string> fields;            // of topic
  std::string reference;                      // error kinds: the reference topic
  std::vector<std::string> reference_fields;  // error kinds: paired with fields (default: the same names)
  std::string unit;                           // shown in the summary header
  std::string description;
  double threshold = 0;                       // any_abs_at_least
  double scale = 1;                           // every value is multiplied by it (e.g. 100: m -> cm)
  TimeWindow window;
  ExperimentWhere where;                      // of the metric's entry
  std::map<std::string, ExperimentWhere> key_where;  // of each key's value
};

struct RunSpec {
  std::string name;                      // also the folder runs/<name>
  std::string description;
  std::vector<std::string> variants;     // after the experiment's common variants
  std::vector<std::string> sets;         // after the experiment's common sets
  std::map<std::string, double> paper;   // metric name -> reference value (e.g. the paper's)
  ExperimentWhere where;
};

enum class PlotKind {
  time,   // fields of topic against t, one line per run and field
  error,  // reference - measured against t (the metrics' join)
  xy      // y_field against x_field of topic (a path, e.g. x-z of a task-space topic)
};
const char* plot_kind_name(PlotKind kind);

struct PlotSpec {
  std::string name;                      // the file <name>.png
  PlotKind kind = PlotKind::time;
  std::string title;                     // default: the name
  std::string topic;
  std::vector<std::string> fields;       // time, error
  std::vector<std::string> labels;       // legend text per field (default: the field names)
  std::string reference;                 // error: required; time and xy: drawn dashed (first run)
  std::vector<std::string> reference_fields;
  std::string reference_label = "reference";  // its legend (plus the field's label)
  std::string x_field, y_field;          // xy
  std::vector<std::string> runs;         // empty = every run
  std::string xlabel, ylabel, unit;      // axis text; unit is appended as " [unit]"
  TimeWindow window;
  ExperimentWhere where;
  std::map<std::string, ExperimentWhere> key_where;
};

struct ExperimentSpec {
  std::string file;                      // the experiment file as given
  std::string name;                      // `experiment:`, default the file's stem
  std::string description;
  std::string graph;                     // path of the graph, resolved against the file's folder
  std::vector<std::string> variants;     // applied to every run first
  std::vector<std::string> sets;
  std::vector<RunSpec> runs;
  std::vector<MetricSpec> metrics;
  std::vector<PlotSpec> plots;

  // "file:line:col: error: key 'key': message", the graph loader's format.
  std::string diagnostic(ExperimentWhere where, const std::string& key, const std::string& message) const;
  const RunSpec* find_run(const std::string& name) const;
};

ExperimentSpec load_experiment(const std::string& path);

struct MetricValue {
  bool ok = false;
  double value = 0;
  std::size_t samples = 0;  // samples (times fields) that took part
  std::string error;        // when !ok: a diagnostic naming the metric's key in the file
};

// Every metric of `spec` on the recording in run_dir (each topic's CSV read once).
std::vector<MetricValue> evaluate_metrics(const ExperimentSpec& spec, const std::string& run_dir);

}  // namespace servoflow
