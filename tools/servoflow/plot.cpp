#include "plot.hpp"
#include "temp_dir.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <complex>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>

#include "servoflow/recording.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace servoflow::plot {

std::string axis_label(const std::string& text, const std::string& unit) {
  if (unit.empty()) return text;
  return text.empty() ? "[" + unit + "]" : text + " [" + unit + "]";
}

namespace {

std::string join_fields(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

// One recording folder's topics, read once per figure.
class TopicCache {
 public:
  const TopicRecording& get(const std::string& dir, const std::string& topic) {
    auto key = dir + '\n' + topic;
    auto it = cache_.find(key);
    if (it == cache_.end()) it = cache_.emplace(key, std::make_unique<TopicRecording>(read_topic(dir, topic))).first;
    return *it->second;
  }

 private:
  std::map<std::string, std::unique_ptr<TopicRecording>> cache_;
};

}  // namespace

void build_series(const PlotSpec& spec, const std::vector<RunRecording>& runs, Figure& fig) {
  if (fig.title.empty()) fig.title = spec.title.empty() ? spec.name : spec.title;
  TopicCache cache;
  const bool many_runs = runs.size() > 1;
  auto field_label = [&](std::size_t f) { return spec.labels.empty() ? spec.fields[f] : spec.labels[f]; };
  auto legend = [&](const std::string& run, std::size_t f, std::size_t nfields) {
    std::string s;
    if (many_runs || (nfields == 1 && spec.labels.empty())) s = run;
    if (nfields > 1 || !spec.labels.empty()) s += (s.empty() ? "" : " ") + field_label(f);
    return s;
  };

  if (spec.kind == PlotKind::xy) {
    if (fig.xlabel.empty()) fig.xlabel = axis_label(spec.xlabel.empty() ? spec.x_field : spec.xlabel, spec.unit);
    if (fig.ylabel.empty()) fig.ylabel = axis_label(spec.ylabel.empty() ? spec.y_field : spec.ylabel, spec.unit);
    fig.equal_axes = true;
    auto path = [&](const TopicRecording& t, Series& s) {
      const auto& x = t.column(spec.x_field);
      const auto& y = t.column(spec.y_field);
      for (std::size_t i = 0; i < t.rows(); ++i)
        if (spec.window.contains(t.t_ns[i])) {
          s.x.push_back(x[i]);
          s.y.push_back(y[i]);
        }
    };
    if (!spec.reference.empty() && !runs.empty()) {
      Series s{spec.reference_label, {}, {}, true};
      path(cache.get(runs.front().dir, spec.reference), s);
      fig.series.push_back(std::move(s));
    }
    for (const auto& run : runs) {
      Series s{run.label, {}, {}, false};
      path(cache.get(run.dir, spec.topic), s);
      fig.series.push_back(std::move(s));
    }
    // Equal scales show a path's true shape, but a path 25 times taller than wide (the ICaSbot
    // parabola: 5 cm across, 25 cm down) would be a sliver: then each axis gets its own scale.
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& s : fig.series)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        x0 = std::min(x0, s.x[i]);
        x1 = std::max(x1, s.x[i]);
        y0 = std::min(y0, s.y[i]);
        y1 = std::max(y1, s.y[i]);
      }
    const double wx = x1 - x0, wy = y1 - y0;
    if (wx > 0 && wy > 0 && std::max(wx / wy, wy / wx) > 3.0) fig.equal_axes = false;
    return;
  }

  if (fig.xlabel.empty()) fig.xlabel = axis_label(spec.xlabel.empty() ? "t" : spec.xlabel, spec.xlabel.empty() ? "s" : "");
  if (fig.ylabel.empty()) {
    std::string text = spec.ylabel;
    if (text.empty()) text = spec.kind == PlotKind::error ? "error " + join_fields(spec.fields) : join_fields(spec.fields);
    fig.ylabel = axis_label(text, spec.unit);
  }
  const std::size_t nf = spec.fields.size();
  if (spec.kind == PlotKind::time && !spec.reference.empty() && !runs.empty()) {
    const TopicRecording& r = cache.get(runs.front().dir, spec.reference);
    for (std::size_t f = 0; f < nf; ++f) {
      Series s{nf > 1 ? spec.reference_label + " " + field_label(f) : spec.reference_label, {}, {}, true};
      const auto& c = r.column(spec.reference_fields[f]);
      for (std::size_t i = 0; i < r.rows(); ++i)
        if (spec.window.contains(r.t_ns[i])) {
          s.x.push_back(static_cast<double>(r.t_ns[i]) * 1e-9);
          s.y.push_back(c[i]);
        }
      fig.series.push_back(std::move(s));
    }
  }
  for (const auto& run : runs) {
    const TopicRecording& t = cache.get(run.dir, spec.topic);
    for (std::size_t f = 0; f < nf; ++f) {
      Series s{legend(run.label, f, nf), {}, {}, false};
      if (spec.kind == PlotKind::error) {
        ErrorSeries e = tracking_error(t, spec.fields[f], cache.get(run.dir, spec.reference), spec.reference_fields[f]);
        for (std::size_t i = 0; i < e.t_ns.size(); ++i)
          if (spec.window.contains(e.t_ns[i])) {
            s.x.push_back(static_cast<double>(e.t_ns[i]) * 1e-9);
            s.y.push_back(e.error[i]);
          }
      } else {
        const auto& c = t.column(spec.fields[f]);
        for (std::size_t i = 0; i < t.rows(); ++i)
          if (spec.window.contains(t.t_ns[i])) {
            s.x.push_back(static_cast<double>(t.t_ns[i]) * 1e-9);
            s.y.push_back(c[i]);
          }
      }
      fig.series.push_back(std::move(s));
    }
  }
}

namespace {

// A gnuplot double-quoted string (backslash escapes are interpreted inside).
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// x ± 360° k nearest to `near` [deg].
double on_branch(double x, double near) { return x + 360.0 * std::round((near - x) / 360.0); }

}  // namespace

void build_bode(const PlotSpec& spec, const MetricSpec& metric, const std::vector<RunRecording>& runs, Figure& fig) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  auto value = [&](std::complex<double> h) { return spec.phase ? std::arg(h) * kDeg : 20.0 * std::log10(std::abs(h)); };
  fig.title = spec.title;
  fig.xlabel = spec.xlabel.empty() ? "frequency [Hz]" : spec.xlabel;
  fig.ylabel = spec.ylabel.empty() ? (spec.phase ? "phase [deg]" : "magnitude [dB]") : spec.ylabel;
  fig.log_x = true;
  const double f0 = *std::min_element(metric.frequencies.begin(), metric.frequencies.end());
  const double f1 = *std::max_element(metric.frequencies.begin(), metric.frequencies.end());
  Series model{"model", {}, {}, true, false};
  constexpr int kPoints = 400;
  for (int i = 0; i <= kPoints; ++i) {
    const double f = f0 * std::pow(f1 / f0, static_cast<double>(i) / kPoints);
    double v = value(model_response(metric, f));
    if (spec.phase && !model.y.empty()) v = on_branch(v, model.y.back());  // unwrap
    model.x.push_back(f);
    model.y.push_back(v);
  }
  for (const auto& r : runs) {
    Series s{r.label + " (measured)", {}, {}, false, true};
    for (const FrequencyLine& l : measure_frequency_response(metric, r.dir)) {
      double v = value(l.measured);
      if (spec.phase) {  // the model's unwrapped phase at this line picks the branch
        const auto it = std::lower_bound(model.x.begin(), model.x.end(), l.frequency_hz);
        const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - model.x.begin()), model.x.size() - 1);
        v = on_branch(v, on_branch(value(l.model), model.y[k]));
      }
      s.x.push_back(l.frequency_hz);
      s.y.push_back(v);
    }
    fig.series.push_back(std::move(s));
  }
  fig.series.push_back(std::move(model));
}

namespace {

// A file name in single quotes (no escapes; a quote is doubled).
std::string path_literal(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

void put(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

class TempDir {
 public:
  TempDir() : path_(tools::make_temp_dir("servoflow_plot_")) {}
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

namespace {

// Series longer than this are drawn from the lowest and the highest point of each of
// kMaxPoints / 2 buckets (in their time order): at 1000 px that is two points per pixel column
// per line, so every peak stays visible while gnuplot gets a tenth of a 10 kHz recording.
constexpr std::size_t kMaxPoints = 4000;

void append_series(std::string& d, const Series& s, bool path) {
  auto point = [&](std::size_t i) {
    put(d, s.x[i]);
    d += ' ';
    put(d, s.y[i]);
    d += '\n';
  };
  const std::size_t n = s.x.size();
  if (n <= kMaxPoints || s.points) {  // a scatter keeps every point
    for (std::size_t i = 0; i < n; ++i) point(i);
  } else if (path) {  // a path is not a function of its index's bucket: thin it evenly
    const std::size_t stride = (n + kMaxPoints - 1) / kMaxPoints;
    for (std::size_t i = 0; i < n; i += stride) point(i);
    if ((n - 1) % stride != 0) point(n - 1);
  } else {
    const std::size_t buckets = kMaxPoints / 2;
    for (std::size_t b = 0; b < buckets; ++b) {
      std::size_t lo = b * n / buckets, hi = (b + 1) * n / buckets;
      if (lo >= hi) continue;
      std::size_t imin = lo, imax = lo;
      for (std::size_t i = lo; i < hi; ++i) {
        if (s.y[i] < s.y[imin]) imin = i;
        if (s.y[i] > s.y[imax]) imax = i;
      }
      point(std::min(imin, imax));
      if (imin != imax) point(std::max(imin, imax));
    }
  }
  d += "\n\n";
}

// Distinct on white, also for the colour-blind (Tableau 10 order).
const char* const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                               "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};

std::string terminal_for(const std::string& out_file) {
  std::string ext = fs::path(out_file).extension().string();
  // noenhanced: run and field names are full of '_', which enhanced text would subscript.
  if (ext == ".png") return "pngcairo size 1000,600 font \"Sans,11\" noenhanced";
  if (ext == ".svg") return "svg size 1000,600 dynamic font \"Sans,11\" noenhanced";
  throw std::runtime_error("cannot plot to '" + out_file + "': the file name must end in .png or .svg");
}

// A box plot: candlesticks from each box's five quantiles, the median as a line, the worst as a point.
std::string box_plot_command(const Figure& fig, const fs::path& data_file, std::string& d) {
  for (std::size_t i = 0; i < fig.boxes.size(); ++i) {
    const Box& b = fig.boxes[i];
    d += std::to_string(i + 1);
    for (double v : {b.p5, b.p25, b.p50, b.p75, b.p95, b.worst}) {
      d += ' ';
      put(d, v);
    }
    d += ' ' + quoted(b.label) + '\n';
  }
  const std::string f = path_literal(data_file.string());
  return "set boxwidth 0.5\nset style fill solid 0.25 border\nset xrange [0.5:" + std::to_string(fig.boxes.size()) +
         ".5]\nset xtics rotate by -30\nplot " + f + " using 1:3:2:6:5:xticlabels(8) with candlesticks whiskerbars 0.5 lw 1.5 lc rgb \"" +
         kColors[0] + "\" title \"p5, p25-p75, p95\", \\\n     " + f +
         " using 1:4:4:4:4 with candlesticks lw 2 lc rgb \"#000000\" title \"median\", \\\n     " + f +
         " using 1:7 with points pt 2 ps 1.5 lc rgb \"" + kColors[1] + "\" title \"worst\"";
}

// The script lines for one figure; its data go to data_file.
std::string figure_script(const Figure& fig, const std::string& out_file, const fs::path& data_file) {
  std::string d, plot_cmd;
  if (!fig.boxes.empty()) plot_cmd = box_plot_command(fig, data_file, d);
  int index = 0, color = 0;
  for (const Series& s : fig.series) {
    if (s.x.empty()) continue;  // gnuplot refuses an empty index
    append_series(d, s, fig.equal_axes);
    plot_cmd += std::string(plot_cmd.empty() ? "plot " : ", \\\n     ") + path_literal(data_file.string()) + " index " +
                std::to_string(index++) + (s.points ? " using 1:2 with points pt 7 ps 0.7 " : " using 1:2 with lines ");
    if (s.points) plot_cmd += std::string("lc rgb \"") + kColors[color++ % 10] + "\"";
    else if (s.dashed) plot_cmd += "lw 2 dt 2 lc rgb \"#000000\"";
    else plot_cmd += std::string("lw 1.6 lc rgb \"") + kColors[color++ % 10] + "\"";
    plot_cmd += " title " + quoted(s.label);
  }
  if (plot_cmd.empty()) throw std::runtime_error("nothing to plot for '" + out_file + "': every series is empty");
  std::ofstream df(data_file);
  df << d;
  if (!df) throw std::runtime_error("cannot write " + data_file.string());

  std::string gp;
  gp += "set terminal " + terminal_for(out_file) + "\n";
  gp += "set output " + path_literal(fs::absolute(out_file).string()) + "\n";
  gp += "set title " + quoted(fig.title) + "\n";
  gp += "set xlabel " + quoted(fig.xlabel) + "\n";
  gp += "set ylabel " + quoted(fig.ylabel) + "\n";
  gp += "set grid\nset key outside right top\nset mxtics\nset mytics\n";
  gp += "set format y \"%g\"\n";
  if (fig.log_x) gp += "set logscale x\nset format x \"%g\"\n";
  if (fig.equal_axes) gp += "set size ratio -1\n";
  else if (fig.boxes.empty() && !(fig.series.size() && fig.series[0].points)) gp += "set autoscale xfix\n";  // time axes end where the data end
  gp += plot_cmd + "\nunset output\nreset\n";
  return gp;
}

// Runs gnuplot on script; returns its output, throws if it failed.
std::string run_gnuplot(const fs::path& script, const fs::path& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::string prog = "gnuplot", arg = script.string();
  char* argv[] = {prog.data(), arg.data(), nullptr};
  pid_t pid = -1;
  int rc = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    throw std::runtime_error(std::string("cannot run gnuplot (") + std::strerror(rc) +
                             "): install it (Debian: apt-get install gnuplot-nox; tools/setup.sh does)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::ifstream lf(log);
  std::string messages((std::istreambuf_iterator<char>(lf)), std::istreambuf_iterator<char>());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("gnuplot failed:\n" + messages);
  return messages;
}

void check_written(const std::string& out_file, const std::string& messages) {
  std::error_code ec;
  if (!fs::exists(out_file, ec) || fs::file_size(out_file, ec) == 0)
    throw std::runtime_error("gnuplot wrote no '" + out_file + "':\n" + messages);
}

}  // namespace

void render(const Figure& fig, const std::string& out_file) {
  terminal_for(out_file);
  TempDir tmp;
  std::ofstream(tmp.path() / "plot.gp") << figure_script(fig, out_file, tmp.path() / "data.txt");
  std::string messages;
  try {
    messages = run_gnuplot(tmp.path() / "plot.gp", tmp.path() / "gnuplot.log");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("'" + out_file + "': " + e.what());
  }
  check_written(out_file, messages);
}

std::vector<std::string> render_all(const std::vector<std::pair<Figure, std::string>>& figures) {
  std::vector<std::string> errors(figures.size());
  if (figures.empty()) return errors;
  // One gnuplot for every figure: its start-up (fonts) costs more than drawing a figure.
  try {
    TempDir tmp;
    std::string gp;
    for (std::size_t i = 0; i < figures.size(); ++i)
      gp += figure_script(figures[i].first, figures[i].second, tmp.path() / ("data" + std::to_string(i) + ".txt"));
    std::ofstream(tmp.path() / "plot.gp") << gp;
    std::string messages = run_gnuplot(tmp.path() / "plot.gp", tmp.path() / "gnuplot.log");
    for (const auto& f : figures) check_written(f.second, messages);
    return errors;
  } catch (const std::exception&) {
    // Draw them one by one to say which figure failed and why.
  }
  for (std::size_t i = 0; i < figures.size(); ++i) {
    try {
      render(figures[i].first, figures[i].second);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  return errors;
}

}  // namespace servoflow::plot
