#pragma once
// `servoflow replay`: the replaced nodes of a graph stay in it, built (their declared ports type
// the topics they write, so the wiring is checked as for any run) but never activated or stepped.
// At each of their ticks the executor publishes, in their place in the schedule, the recorded
// samples of their output topics whose stamp is that tick, with the recorded stamp and seq. Done
// in the executor, not by a playback block, because a block cannot set a sample's stamp or seq
// (the executor stamps every output with the tick) and would need its port types spelled out as
// parameters; here they come from the replaced node itself, and no hardware it drives is opened.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "graph_builder.hpp"
#include "servoflow/recording.hpp"
#include "servoflow/runner.hpp"

namespace servoflow {

class ReplayFeed {
 public:
  struct Topic {
    std::string name;
    MessageType type = MessageType::joint_state;
    TopicRecording rec;
    std::size_t next = 0;        // next row to publish
    std::vector<double> row;     // reused
  };

  // Checks the recording against the built graph and loads every topic the replaced nodes write
  // (that some node reads or the recording has). Throws std::runtime_error with a message that
  // names the recording, the topic and what was expected. May shorten g's clock.duration to the
  // recording's last fed sample. `notes` are what the run should say (fed topics, open loops).
  static std::unique_ptr<ReplayFeed> load(BuiltGraph& g, const RunOptions& opt, std::vector<std::string>& notes);

  bool replaced(int node) const;
  // The fed topic of a replaced node's output port, nullptr when that port is not fed.
  Topic* topic(int node, std::size_t output);
  // Whether `topic` has a recorded row at stamp t not yet published; fills the slot from it
  // (values, stamp, seq) and advances.
  static bool next_at(Topic& topic, std::int64_t t, SlotBase& slot);

 private:
  std::vector<int> nodes_;                         // replaced node indices
  std::vector<std::vector<int>> outputs_;          // per replaced node, per output: index in topics_ or -1
  std::vector<std::unique_ptr<Topic>> topics_;
};

}  // namespace servoflow
