#pragma once
// A recording in whichever format it was written: a folder of CSVs (`servoflow run --record DIR`,
// `servoflow record`), an .mcap file, or a folder holding one .mcap file and no CSVs. `servoflow
// compare` and `servoflow replay` read through it, so they take either; topics come back as
// TopicRecording (the CSV reader's columns, t_ns and seq). Not part of the plugin SDK.

#include <string>
#include <vector>

#include "servoflow/recording.hpp"

namespace servoflow {

struct RecordingSource {
  std::string path;                 // as given
  std::string format;               // "csv" or "mcap"
  std::string file;                 // the .mcap file, or the CSV folder
  std::vector<std::string> topics;  // sorted
  // What run.yaml (CSV) or the MCAP metadata entries `graph` and `graph_file` say about the run;
  // "" when the recording does not say (a `servoflow record` folder).
  std::string graph;                // the graph's name (its `graph:` key)
  std::string graph_file;

  bool has(const std::string& topic) const;
  // In the order asked; throws RecordingError naming the recorded topics for a missing one.
  std::vector<TopicRecording> read(const std::vector<std::string>& topics) const;
  TopicRecording read(const std::string& topic) const;
};

// Throws RecordingError: no such path, a folder with neither CSVs nor one .mcap, several .mcap.
RecordingSource open_recording(const std::string& path);

}  // namespace servoflow
