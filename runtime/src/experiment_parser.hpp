#pragma once
// The experiment file's YAML checks shared by its parsers (experiment_loader.cpp: runs, metrics,
// plots; experiment_study_loader.cpp: sweep and monte_carlo): each problem is collected with its
// file:line:col, as the graph loader does, so a user fixes a file in one pass.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "diagnostics.hpp"
#include "graph_spec.hpp"
#include "servoflow/experiment.hpp"

namespace servoflow::experiment_yaml {

inline bool contains(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

inline ExperimentWhere where_of(const std::string& file, const YAML::Node& n) {
  SourceLocation l = location_of(file, n);
  return {l.line, l.column};
}

// A name that is also a file or folder name and a CSV column: no separators, quotes or spaces.
inline bool safe_name(const std::string& s) {
  if (s.empty() || s[0] == '.' || s[0] == '-') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
  });
}

class ExperimentParser {
 public:
  ExperimentParser(std::string file, Diagnostics& d) : file_(std::move(file)), diag_(d) {}
  const std::string& file() const { return file_; }

  void error(const YAML::Node& at, const std::string& key, const std::string& message) {
    diag_.error(location_of(file_, at), "", key, message);
  }

  std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing";
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    return "a map";
  }

  bool string(const YAML::Node& n, const std::string& key, std::string& out) {
    if (!n.IsScalar() || n.Scalar().empty()) {
      error(n, key, "expected a non-empty string, found " + describe(n));
      return false;
    }
    out = n.Scalar();
    return true;
  }

  bool number(const YAML::Node& n, const std::string& key, double& out) {
    if (n.IsScalar()) {
      try {
        out = n.as<double>();
        if (std::isfinite(out)) return true;
      } catch (const YAML::Exception&) {
      }
    }
    error(n, key, "expected a number, found " + describe(n));
    return false;
  }

  // A list of strings; a single string is a list of one.
  bool strings(const YAML::Node& n, const std::string& key, std::vector<std::string>& out) {
    out.clear();
    if (n.IsScalar() && !n.Scalar().empty()) {
      out.push_back(n.Scalar());
      return true;
    }
    if (!n.IsSequence()) {
      error(n, key, "expected a list of strings, found " + describe(n));
      return false;
    }
    bool ok = true;
    for (const auto& item : n) {
      std::string s;
      if (string(item, key, s)) out.push_back(s);
      else ok = false;
    }
    return ok;
  }

  void check_keys(const YAML::Node& map, const std::string& ctx, const std::vector<std::string>& valid,
                  const std::string& what) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      std::string key = it->first.Scalar();
      if (!contains(valid, key)) error(it->first, ctx + key, "unknown key in " + what + "; " + valid_list(key, valid));
    }
  }

 protected:
  std::string file_;
  Diagnostics& diag_;
};

// experiment_study_loader.cpp: the sections `sweep:`, `monte_carlo:`, `recordings:` into x.study
// and x.recordings; box and scatter plots (s.kind set, s.name parsed); their cross references
// (metrics, study keys, runs) once everything is parsed.
void parse_study(ExperimentParser& p, const YAML::Node& root, ExperimentSpec& x);
void parse_study_plot(ExperimentParser& p, const YAML::Node& n, const std::string& ctx, PlotSpec& s);
void check_study_plots(ExperimentParser& p, const YAML::Node& plots, const ExperimentSpec& x);

}  // namespace servoflow::experiment_yaml
