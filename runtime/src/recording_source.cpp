#include "servoflow/recording_source.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>

#include "diagnostics.hpp"
#include "mcap_reader.hpp"

namespace fs = std::filesystem;

namespace servoflow {

namespace {

// run.yaml's graph_file and the `graph:` key of its resolved graph.
void read_run_yaml(const YAML::Node& root, RecordingSource& r) {
  if (!root.IsMap()) return;
  if (root["graph_file"] && root["graph_file"].IsScalar()) r.graph_file = root["graph_file"].as<std::string>();
  const YAML::Node resolved = root["resolved"];
  if (resolved && resolved.IsMap() && resolved["graph"] && resolved["graph"].IsScalar())
    r.graph = resolved["graph"].as<std::string>();
}

}  // namespace

bool RecordingSource::has(const std::string& topic) const {
  return std::binary_search(topics.begin(), topics.end(), topic);
}

std::vector<TopicRecording> RecordingSource::read(const std::vector<std::string>& wanted) const {
  if (format == "mcap") return McapReader(file).read_topics(wanted);
  std::vector<TopicRecording> out;
  for (const auto& t : wanted) out.push_back(read_topic(file, t));
  return out;
}

TopicRecording RecordingSource::read(const std::string& topic) const { return std::move(read(std::vector<std::string>{topic}).front()); }

RecordingSource open_recording(const std::string& path) {
  RecordingSource r;
  r.path = path;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw RecordingError("no recording " + path + " (expected a folder of CSVs or an .mcap file)");
  fs::path mcap;
  if (fs::is_directory(path, ec)) {
    std::vector<fs::path> mcaps;
    bool csv = false;
    for (const auto& e : fs::directory_iterator(path, ec)) {
      if (!e.is_regular_file()) continue;
      csv = csv || e.path().extension() == ".csv";
      if (e.path().extension() == ".mcap") mcaps.push_back(e.path());
    }
    if (csv) {
      r.format = "csv";
      r.file = path;
      r.topics = recorded_topics(path);
      const fs::path run_yaml = fs::path(path) / "run.yaml";
      if (fs::exists(run_yaml, ec)) {
        try {
          read_run_yaml(YAML::LoadFile(run_yaml.string()), r);
        } catch (const YAML::Exception& e) {
          throw RecordingError(run_yaml.string() + ": not readable YAML: " + e.what());
        }
      }
      return r;
    }
    if (mcaps.size() != 1)
      throw RecordingError(path + ": " +
                           (mcaps.empty() ? std::string("no recording in this folder (no *.csv, no *.mcap)")
                                          : std::to_string(mcaps.size()) + " .mcap files; give the file itself"));
    mcap = mcaps.front();
  } else {
    if (fs::path(path).extension() != ".mcap")
      throw RecordingError(path + ": not a recording (expected a folder of CSVs or an .mcap file)");
    mcap = path;
  }
  r.format = "mcap";
  r.file = mcap.string();
  McapReader reader(r.file);
  r.topics = reader.topics();
  // Metadata is free text: `graph` may be the name or the resolved graph's YAML (its `graph:`
  // key is the name), `run.yaml` the CSV recording's file. Unreadable YAML only means "unknown".
  for (const auto& m : reader.metadata())
    for (const auto& [k, v] : m.entries) {
      if (k == "graph_file") r.graph_file = v;
      if (k != "graph" && k != "run.yaml") continue;
      try {
        const YAML::Node n = YAML::Load(v);
        if (k == "run.yaml") read_run_yaml(n, r);
        else if (n.IsScalar()) r.graph = n.as<std::string>();
        else if (n.IsMap() && n["graph"] && n["graph"].IsScalar()) r.graph = n["graph"].as<std::string>();
      } catch (const YAML::Exception&) {
      }
    }
  return r;
}

}  // namespace servoflow
