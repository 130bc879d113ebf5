#pragma once
// `servoflow replay RECORDING GRAPH --replace NODE ...`: the graph runs in lockstep with the
// replaced nodes' outputs published from the recording at their recorded stamps and seq
// (runtime/src/replay_feed.hpp); the rest of the graph computes as usual. Without --domain it
// publishes nothing on DDS, so a replay cannot collide with a graph running on the same host.

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace servoflow::tools {

struct ReplayCommandOptions {
  std::string recording, graph;
  std::vector<std::string> replace, variants, overlays, sets, record_topics;
  std::string record_dir;
  int domain = -1;
  bool progress = true;
};

CLI::App* add_replay_command(CLI::App& app, ReplayCommandOptions& options);
int run_replay(const ReplayCommandOptions& options, const std::string& command_line);

}  // namespace servoflow::tools
