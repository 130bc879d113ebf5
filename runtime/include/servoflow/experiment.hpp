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
#include <complex>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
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
  rms_path_distance,  // sqrt(mean over the measured samples of that distance squared)
  frequency_response_error  // max over the lines up to max_frequency of |Ĥ − H|/|H|: Ĥ measured
                            // from a multi-sine run (reference = input, topic = output), H the model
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
  bool worst_is_min = false;                  // a study's "worst" is the largest value, or (worst: min,
                                              // the default for kind min) the smallest
  TimeWindow window;
  // frequency_response_error: the excitation's lines [Hz] on the DFT bins of `period` [s], whole
  // periods dropped first, and the model H(s) = numerator/denominator (descending powers of s)
  // times exp(−s·delay) (delay [s]: e.g. half a sample for the hold), compared up to max_frequency.
  std::vector<double> frequencies;
  double period = 0;
  int skip_periods = 1;
  std::vector<double> numerator, denominator;
  double delay = 0;
  double max_frequency = std::numeric_limits<double>::infinity();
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
  time,    // fields of topic against t, one line per run and field
  error,   // reference - measured against t (the metrics' join)
  xy,      // y_field against x_field of topic (a path, e.g. x-z of a task-space topic)
  box,     // studies: a metric's distribution per case (p5, p25, p50, p75, p95 and the worst)
  scatter,  // studies: a metric against a study parameter, one point per run, a colour per case
  bode      // a frequency_response_error metric's measured lines and its model: magnitude or phase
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
  std::string metric;                    // box, scatter, bode
  bool phase = false;                    // bode: `panel: phase` (degrees), else magnitude (dB)
  std::string parameter;                 // scatter: a key of the study's sweep or monte_carlo
  std::vector<std::string> runs;         // empty = every run; box, scatter: the cases drawn
  std::string xlabel, ylabel, unit;      // axis text; unit is appended as " [unit]"
  TimeWindow window;
  ExperimentWhere where;
  std::map<std::string, ExperimentWhere> key_where;
};

// Studies (docs/experiments.md, "Studies"): `sweep:` gives --set keys lists or ranges of values
// (every combination, or zipped), `monte_carlo:` draws values from distributions, one set per
// sample; both apply to every listed run (a "case"), the samples the same for every case, so the
// cases are compared on the same plants.
enum class StudyDistribution { uniform, normal, log_uniform };

struct RandomParameter {           // monte_carlo.parameters.<key>
  std::string key;                 // a --set key: node.param[.sub|.index] or definition.key[...]
  std::vector<std::string> with;   // more keys given the same draw (relative: the same factor)
  StudyDistribution distribution = StudyDistribution::uniform;
  bool relative = false;           // the draw is a factor of each key's nominal value
  double a = 0, b = 0;             // uniform, log_uniform: from, to; normal: mean, std (factors if relative)
  bool mean_is_nominal = false;    // normal given std only: mean = the nominal value
  double min = -std::numeric_limits<double>::infinity();  // normal: truncation, in the key's unit
  double max = std::numeric_limits<double>::infinity();
  ExperimentWhere where;           // of the key in the file
};

struct SweepParameter {            // sweep.parameters.<key>
  std::string key;
  std::vector<std::string> values; // each value as YAML text, in order
  std::vector<double> numbers;     // the same as numbers, when they all are
  bool relative = false;           // the values are factors of the nominal value
  ExperimentWhere where;
};

struct StudySpec {
  std::vector<SweepParameter> sweep;
  bool zip = false;                // sweep.combine: zip (point i takes every list's i-th value)
  std::size_t samples = 0;         // monte_carlo.samples (0: no Monte Carlo)
  std::uint64_t seed = 0;
  std::vector<RandomParameter> random;
  ExperimentWhere where;           // of the study's first section
  bool active() const { return !sweep.empty() || samples > 0; }
  std::size_t points() const;      // sweep points (1 without a sweep)
  std::vector<std::string> keys() const;  // sweep keys, then monte_carlo keys with their `with`
};

// Which runs keep their recorded CSVs once their metrics are computed (run.yaml, the log and the
// metrics are always kept): a study of a thousand runs would otherwise fill gigabytes.
enum class KeepRecordings { all, failed, none };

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
  StudySpec study;
  KeepRecordings recordings = KeepRecordings::all;  // `recordings:`; default: failed for a study

  // "file:line:col: error: key 'key': message", the graph loader's format.
  std::string diagnostic(ExperimentWhere where, const std::string& key, const std::string& message) const;
  const RunSpec* find_run(const std::string& name) const;
};

ExperimentSpec load_experiment(const std::string& path);

// One run as the runners make it: a listed run, or, in a study, one sweep point and one sample of it.
struct PlannedRun {
  std::string name;                 // runs/<name>: the listed run's, + -p<point> + -s<sample> in a study
  std::size_t run = 0;              // index into ExperimentSpec::runs (its "case")
  std::string group;                // statistics group: the case, + -p<point> with a sweep and Monte Carlo
  long point = -1, sample = -1;     // -1: no sweep / no Monte Carlo
  std::vector<std::string> variants;  // the experiment's, then the run's
  std::vector<std::string> sets;      // the experiment's, the run's, the study's values, the extra sets
  std::vector<std::pair<std::string, std::string>> values;  // study key -> value (YAML text)
};

// Every run of the experiment, in file order (each case's points, each point's samples). For a
// study it first checks every key against the graph as each case builds it (variants and sets
// applied): a key that names no node, parameter or definition, an index past a list, or a
// relative value whose nominal value is not a number is reported at the key's position in the
// experiment file, with the valid choices; throws ExperimentError. Same file, same runs: every
// value is a function of the file (and the seed) only.
std::vector<PlannedRun> plan_runs(const ExperimentSpec& spec, const std::vector<std::string>& extra_sets);
// The names plan_runs() gives, sorted, without looking at the graph.
std::vector<std::string> planned_run_names(const ExperimentSpec& spec);

struct MetricValue {
  bool ok = false;
  double value = 0;
  std::size_t samples = 0;  // samples (times fields) that took part
  std::string error;        // when !ok: a diagnostic naming the metric's key in the file
};

// One line of a measured frequency response beside the model's value there.
struct FrequencyLine {
  double frequency_hz = 0;
  std::complex<double> measured, model;
  double standard_error = 0, coherence = 1;
};
// The lines of a frequency_response_error metric on the recording in run_dir: the input is the
// reference topic's field, the output the topic's field at the same stamps (the latest at or
// before each input stamp; of input rows sharing a stamp, the first), the sample period the
// input's (uniform stamps required). Throws
// RecordingError (topic or field missing, stamps not uniform) or std::invalid_argument (from
// identification: too short a recording, a line off the period's bins).
std::vector<FrequencyLine> measure_frequency_response(const MetricSpec& metric, const std::string& run_dir);
// H(j 2π f) of the metric's model.
std::complex<double> model_response(const MetricSpec& metric, double frequency_hz);

// Every metric of `spec` on the recording in run_dir (each topic's CSV read once).
std::vector<MetricValue> evaluate_metrics(const ExperimentSpec& spec, const std::string& run_dir);

}  // namespace servoflow
