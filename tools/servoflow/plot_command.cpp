// `servoflow plot`: draws recordings with the same code as the experiment runner's plots.

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "plot.hpp"
#include "servoflow/recording.hpp"
#include "servoflow/runner.hpp"

namespace fs = std::filesystem;

namespace servoflow::plot {

int plot_recordings(const PlotOptions& o) {
  try {
    std::vector<RunRecording> runs;
    for (const auto& d : o.dirs) {
      if (!fs::is_directory(d)) {
        std::fprintf(stderr, "error: %s is not a recording folder (servoflow run --record DIR)\n", d.c_str());
        return kExitError;
      }
      std::string label = fs::path(d).lexically_normal().filename().string();
      if (label.empty()) label = fs::path(d).lexically_normal().parent_path().filename().string();
      runs.push_back({label, d});
    }
    std::string x_field, y_field;
    if (!o.xy.empty()) {
      auto comma = o.xy.find(',');
      if (comma == std::string::npos || comma == 0 || comma + 1 == o.xy.size()) {
        std::fprintf(stderr, "error: --xy expects x_field,y_field (e.g. pose.0,pose.2), found '%s'\n", o.xy.c_str());
        return kExitUsage;
      }
      x_field = o.xy.substr(0, comma);
      y_field = o.xy.substr(comma + 1);
    }
    std::vector<std::string> topics = o.topics;
    if (topics.empty()) {
      for (const auto& t : recorded_topics(runs.front().dir)) {
        if (!o.xy.empty()) {  // only topics that have both columns
          TopicRecording r = read_topic(runs.front().dir, t);
          if (r.field_index(x_field) < 0 || r.field_index(y_field) < 0) continue;
        }
        topics.push_back(t);
      }
      if (topics.empty()) {
        std::fprintf(stderr, "error: %s holds no recorded topic%s\n", runs.front().dir.c_str(),
                     o.xy.empty() ? "" : (" with fields " + x_field + " and " + y_field).c_str());
        return kExitError;
      }
    }

    Figure fig;
    fig.title = o.title;
    std::vector<std::string> unused = o.fields;
    for (const auto& topic : topics) {
      PlotSpec p;
      p.name = topic;
      p.topic = topic;
      p.unit = o.unit;
      p.ylabel = o.ylabel;
      p.window.from = o.from;
      p.window.to = o.to;
      if (!o.xy.empty()) {
        p.kind = PlotKind::xy;
        p.x_field = x_field;
        p.y_field = y_field;
        p.reference = o.reference;
      } else {
        p.kind = o.error_reference.empty() ? PlotKind::time : PlotKind::error;
        p.reference = o.error_reference.empty() ? o.reference : o.error_reference;
        TopicRecording first = read_topic(runs.front().dir, topic);
        if (o.fields.empty()) {
          p.fields = first.fields;
        } else if (topics.size() == 1) {
          p.fields = o.fields;  // a misspelt field is reported with the valid ones
        } else {
          for (const auto& f : o.fields)
            if (first.field_index(f) >= 0) p.fields.push_back(f);
        }
        for (const auto& f : p.fields) unused.erase(std::remove(unused.begin(), unused.end(), f), unused.end());
        if (p.fields.empty()) continue;
        p.reference_fields = p.fields;
      }
      Figure part;
      part.title = "-";  // set below
      build_series(p, runs, part);
      if (topics.size() > 1)
        for (auto& s : part.series) s.label = topic + " " + s.label;
      if (fig.xlabel.empty()) fig.xlabel = part.xlabel;
      if (topics.size() == 1 && fig.ylabel.empty()) fig.ylabel = part.ylabel;
      fig.equal_axes = part.equal_axes;
      for (auto& s : part.series) fig.series.push_back(std::move(s));
    }
    if (!unused.empty() && topics.size() > 1) {
      std::string list;
      for (const auto& f : unused) list += (list.empty() ? "" : ", ") + f;
      std::fprintf(stderr, "error: no topic among those plotted has the field(s) %s\n", list.c_str());
      return kExitError;
    }
    if (fig.ylabel.empty()) fig.ylabel = axis_label(o.ylabel.empty() ? "value" : o.ylabel, o.unit);
    if (fig.title.empty()) {
      for (std::size_t i = 0; i < topics.size(); ++i) fig.title += (i ? ", " : "") + topics[i];
      if (!o.error_reference.empty()) fig.title = o.error_reference + " - " + fig.title;
    }
    render(fig, o.out);
    std::fprintf(stderr, "plot: wrote %s (%zu lines)\n", o.out.c_str(), fig.series.size());
    return kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitError;
  }
}

}  // namespace servoflow::plot
