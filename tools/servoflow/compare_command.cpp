#include "compare_command.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cli_checks.hpp"
#include "plot.hpp"
#include "servoflow/compare.hpp"
#include "servoflow/runner.hpp"

namespace servoflow::tools {

namespace {

constexpr std::size_t kMaxPlotted = 12;  // lines in --plot: more are unreadable

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string tolerance_text(const FieldDiff& f) {
  std::string s = number(f.tol.abs);
  if (f.tol.rel > 0) s += "," + number(f.tol.rel);
  return s;
}

void print_topic(const TopicDiff& d, bool quiet) {
  if (!d.in_a || !d.in_b) {
    std::printf("%s: only in %s\n", d.topic.c_str(), d.in_a ? "A" : "B");
    return;
  }
  if (quiet && !d.failed()) return;
  std::printf("%s: %zu samples paired (A %zu, B %zu)", d.topic.c_str(), d.paired, d.rows_a, d.rows_b);
  if (d.missing_in_b) std::printf("; %zu of A missing in B from t = %s s", d.missing_in_b, stamp_text(*d.first_missing_in_b_ns).c_str());
  if (d.missing_in_a) std::printf("; %zu of B missing in A from t = %s s", d.missing_in_a, stamp_text(*d.first_missing_in_a_ns).c_str());
  std::printf("\n");
  auto list = [](const char* what, const std::vector<std::string>& v) {
    if (v.empty()) return;
    std::printf("  fields only in %s:", what);
    for (const auto& f : v) std::printf(" %s", f.c_str());
    std::printf("\n");
  };
  list("A", d.fields_only_a);
  list("B", d.fields_only_b);
  std::printf("  %-18s %13s %13s %13s %15s %8s %15s\n", "field", "max |B-A|", "at t [s]", "rms", "tolerance", "beyond",
              "first beyond [s]");
  for (const auto& f : d.fields) {
    if (quiet && f.beyond == 0) continue;
    std::printf("  %-18s %13s %13s %13s %15s %8zu %15s\n", f.field.c_str(), number(f.max_abs).c_str(),
                f.max_abs > 0 ? stamp_text(f.max_at_ns).c_str() : "-", number(f.rms).c_str(), tolerance_text(f).c_str(),
                f.beyond, f.first_beyond_ns ? stamp_text(*f.first_beyond_ns).c_str() : "-");
  }
}

// What differs first, across topics: where a drift started.
std::string first_divergence(const Comparison& c) {
  const TopicDiff* topic = nullptr;
  std::int64_t at = 0;
  for (const auto& d : c.topics) {
    if (!d.in_a || !d.in_b) continue;
    auto first = d.first_divergence_ns();
    if (first && (!topic || *first < at)) {
      topic = &d;
      at = *first;
    }
  }
  if (!topic) return "";
  std::string what;
  for (const auto& f : topic->fields)
    if (f.first_beyond_ns && *f.first_beyond_ns == at) {
      what = f.field;
      break;
    }
  if (what.empty()) what = "a missing sample";
  return topic->topic + " " + what + " at t = " + stamp_text(at) + " s";
}

void plot_differences(const Comparison& c, const CompareCommandOptions& o) {
  std::vector<std::pair<const TopicDiff*, const FieldDiff*>> lines;
  for (const auto& d : c.topics)
    for (const auto& f : d.fields) lines.emplace_back(&d, &f);
  // The largest differences first; with none at all, the first fields (flat lines say so).
  std::stable_sort(lines.begin(), lines.end(), [](const auto& x, const auto& y) { return x.second->max_abs > y.second->max_abs; });
  const bool any = !lines.empty() && lines.front().second->max_abs > 0;
  std::size_t drawn = 0, left = 0;
  plot::Figure fig;
  fig.title = "B - A: " + o.b + " - " + o.a + (any ? "" : " (no difference)");
  fig.xlabel = plot::axis_label("t", "s");
  fig.ylabel = "B - A";
  for (const auto& [d, f] : lines) {
    if (any && f->max_abs == 0) break;
    if (drawn == kMaxPlotted) {
      ++left;
      continue;
    }
    plot::Series s;
    s.label = d->topic + " " + f->field;
    for (std::size_t i = 0; i < f->t_ns.size(); ++i) {
      s.x.push_back(static_cast<double>(f->t_ns[i]) * 1e-9);
      s.y.push_back(std::isfinite(f->diff[i]) ? f->diff[i] : std::nan(""));
    }
    fig.series.push_back(std::move(s));
    ++drawn;
  }
  if (fig.series.empty()) {
    std::fprintf(stderr, "compare: nothing paired to plot; %s not written\n", o.plot.c_str());
    return;
  }
  plot::render(fig, o.plot);
  std::fprintf(stderr, "compare: wrote %s (%zu lines%s)\n", o.plot.c_str(), drawn,
               left ? (", " + std::to_string(left) + " more differing fields not drawn").c_str() : "");
}

}  // namespace

CLI::App* add_compare_command(CLI::App& app, CompareCommandOptions& o) {
  auto* c = app.add_subcommand("compare", "compare two recordings field by field: largest and RMS difference, first "
                                          "divergence beyond tolerance, missing samples; exit 1 when they differ");
  c->footer(
      "A and B are recording folders (servoflow run --record, servoflow replay --record, servoflow record) or MCAP "
      "files. Samples pair by time stamp (the k-th sample at a stamp with the other's k-th); differences are B - A. "
      "A field is beyond tolerance where |B - A| > ABS + REL * |A|; without a --tol every difference counts (0). "
      "FIELD is position.0, position (every channel), /topic:FIELD, or *; the most specific rule wins. Exit 0: "
      "within tolerance and nothing missing; 1: a tolerance exceeded, samples, fields or topics missing on a side, or "
      "unreadable input; 2: usage.");
  c->add_option("a", o.a, "reference recording (folder or .mcap)")->required()->check(CLI::ExistingPath);
  c->add_option("b", o.b, "recording compared with it")->required()->check(CLI::ExistingPath);
  c->add_option("--topics,-t", o.topics, "compare only these topics (default: every topic of either)");
  c->add_option("--tol", o.tolerances, "FIELD=ABS[,REL]: tolerance of a field (repeatable), e.g. position=1e-9,1e-9")
      ->allow_extra_args(false);
  c->add_option("--plot", o.plot, "draw B - A of the differing fields (the largest 12) to this .png or .svg")
      ->check(in_existing_folder());
  c->add_flag("--subset", o.subset,
              "A holds a subset of B's samples (a decimated golden recording): B's samples between A's are not missing");
  c->add_flag("--quiet,-q", o.quiet, "print only the topics and fields that differ, and the verdict");
  return c;
}

int run_compare(const CompareCommandOptions& o) {
  CompareOptions co;
  co.topics = o.topics;
  co.subset = o.subset;
  co.keep_series = !o.plot.empty();
  if (!o.plot.empty()) {
    const std::string ext = o.plot.size() > 4 ? o.plot.substr(o.plot.size() - 4) : "";
    if (ext != ".png" && ext != ".svg") {
      std::fprintf(stderr, "error: --plot %s: expected a .png or .svg file name\n", o.plot.c_str());
      return kExitUsage;
    }
  }
  try {
    for (const auto& t : o.tolerances) co.tolerances.push_back(parse_tolerance(t));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  }
  try {
    const RecordingSource a = open_recording(o.a), b = open_recording(o.b);
    if (!a.graph.empty() && !b.graph.empty() && a.graph != b.graph)
      std::fprintf(stderr, "compare: note: A is a recording of graph '%s', B of '%s'\n", a.graph.c_str(), b.graph.c_str());
    const Comparison c = compare_recordings(a, b, co);
    std::printf("compare: A = %s, B = %s (B - A at equal time stamps)\n", o.a.c_str(), o.b.c_str());
    std::size_t fields = 0, paired = 0, differing = 0;
    double largest = 0;
    for (const auto& d : c.topics) {
      print_topic(d, o.quiet);
      fields += d.fields.size();
      paired += d.paired;
      differing += d.failed() ? 1 : 0;
      for (const auto& f : d.fields) largest = std::max(largest, f.max_abs);
    }
    if (!o.plot.empty()) plot_differences(c, o);
    if (!c.failed()) {
      std::printf("compare: within tolerance: %zu topics, %zu fields, %zu samples paired, largest difference %s\n",
                  c.topics.size(), fields, paired, number(largest).c_str());
      return kExitOk;
    }
    const std::string first = first_divergence(c);
    std::printf("compare: DIFFERENT: %zu of %zu topics%s\n", differing, c.topics.size(),
                first.empty() ? "" : ("; first divergence: " + first).c_str());
    return kExitError;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitError;
  }
}

}  // namespace servoflow::tools
