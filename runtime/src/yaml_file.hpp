#pragma once
// Reading a YAML file a user named (a graph, an include, an experiment, a robot file). Whatever
// the path is (a directory, a fifo, a device, an empty, binary, huge or deeply nested file), the
// answer is a document or one clear sentence naming the file, never an abort or a hang.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

#include "diagnostics.hpp"

namespace servoflow {

// Larger files are refused before they are read: no graph or robot file comes near it.
constexpr std::uintmax_t kMaxYamlFileBytes = 16u << 20;

// Parses `path` into `doc`. On failure returns false and adds one error to `diag`: at the file's
// own line and column for YAML syntax, else at `from` (where the file was named; {path, 0, 0}
// for the file given on the command line). An empty document is an error too ("empty file"),
// since every caller needs a map.
bool load_yaml_file(const std::string& path, const SourceLocation& from, YAML::Node& doc, Diagnostics& diag);

}  // namespace servoflow
