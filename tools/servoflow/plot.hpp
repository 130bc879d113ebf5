#pragma once
// Plots of recordings, drawn by gnuplot: the one place both `servoflow plot` and `servoflow
// experiment` draw with. A Figure is built from recorded CSVs (build_series) and rendered by
// writing a data file and a script into a temporary folder and running `gnuplot script`
// (pngcairo for .png, svg for .svg; both are in Debian's headless gnuplot-nox package).
// Throws std::runtime_error (gnuplot missing or failing) and RecordingError (data missing).

#include <string>
#include <utility>
#include <vector>

#include "servoflow/experiment.hpp"

namespace servoflow::plot {

struct Series {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;  // references
  bool points = false;  // a scatter: points, not lines
};

// One distribution of a box plot: whiskers p5..p95, the box p25..p75, a line at the median, a
// mark at the worst value.
struct Box {
  std::string label;
  double p5 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0, worst = 0;
};

struct Figure {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::vector<Box> boxes;   // a box plot (then no series)
  bool equal_axes = false;  // paths: one metre is as long on both axes
  bool log_x = false;       // Bode plots: a logarithmic frequency axis
};

// A run to draw: its legend name and its recording folder.
struct RunRecording {
  std::string label;
  std::string dir;
};

// "text [unit]" (just text when unit is empty).
std::string axis_label(const std::string& text, const std::string& unit);

// The series `spec` asks for, one per run and field (reference dashed, from the first run).
// Legends: the run name when there are several runs or a single unlabeled field, plus the
// field's label when there are several fields or labels were given. xlabel/ylabel/title of
// `figure` are filled from spec when empty.
void build_series(const PlotSpec& spec, const std::vector<RunRecording>& runs, Figure& figure);

// A bode plot: the measured lines of `metric` (a frequency_response_error) in every run as
// points, its model as a dashed curve, in dB or in degrees (unwrapped along the model, each
// measured phase on the model's branch). Throws what measure_frequency_response throws.
void build_bode(const PlotSpec& spec, const MetricSpec& metric, const std::vector<RunRecording>& runs, Figure& figure);

// Writes out_file (.png or .svg). Throws std::runtime_error with gnuplot's own message.
// Series longer than 4000 points are drawn from the min and max of each of 2000 buckets, which
// keeps every peak visible at the image's width.
void render(const Figure& figure, const std::string& out_file);
// Several figures through one gnuplot process (its start-up dominates a figure's cost). Returns
// one error message per figure, empty when it was written; never throws.
std::vector<std::string> render_all(const std::vector<std::pair<Figure, std::string>>& figures);

// `servoflow plot DIR... --out FILE`: time plots of recorded fields, error plots against a
// reference topic, or an x-y path. Prints errors to stderr; returns an exit code.
struct PlotOptions {
  std::vector<std::string> dirs;       // recording folders; several: one line per folder
  std::vector<std::string> topics;     // empty: every recorded topic (of the first folder)
  std::vector<std::string> fields;     // empty: every field of each topic
  std::string xy;                      // "x_field,y_field": a path plot
  std::string error_reference;         // a reference topic: plot reference - topic
  std::string reference;               // a reference topic drawn dashed
  std::string title, ylabel, unit;
  double from = -1e300, to = 1e300;
  std::string out;                     // .png or .svg
};

int plot_recordings(const PlotOptions& options);

}  // namespace servoflow::plot
