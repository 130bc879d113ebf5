#pragma once
// What a recording format implements. `run --record` (the executor) and `servoflow record` write
// through it, so CSV and MCAP receive the same samples in the same order. All calls come from the
// owner's thread; formats that write in the background say so in their own header.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "servoflow/sdk/messages.hpp"
#include "servoflow/sdk/ports.hpp"

namespace servoflow {

struct RecordedTopic {
  std::string topic;
  MessageType type = MessageType::joint_state;
  int size = 0, aux_size = 0;
  std::string source;  // the writer node ("" when unknown, e.g. seen from outside the graph)
  std::string unit;    // the port's unit ("" when unknown)
};

enum class RecordFormat { csv, mcap };

// "csv" | "mcap"; throws std::invalid_argument naming the valid values.
RecordFormat parse_record_format(const std::string& name);
const char* record_format_name(RecordFormat format);
// The file an MCAP recording folder holds.
inline const char* mcap_recording_file() { return "run.mcap"; }

class TopicSink {
 public:
  virtual ~TopicSink() = default;
  // Returns the stream index append() takes. Throws std::runtime_error if it cannot be written.
  virtual int add_topic(const RecordedTopic& topic) = 0;
  virtual void append(int stream, const SlotBase& slot) = 0;
  // Once per tick (or batch of appends): lets the format hand buffers to its writer thread.
  virtual void service() = 0;
  // Writes everything recorded; idempotent. Also what SIGINT/SIGTERM lead to.
  virtual void close() = 0;
  // The first write error ("" if none).
  virtual std::string error() const = 0;
  virtual const std::string& dir() const = 0;
};

// The run's description, kept in the recording (MCAP metadata "servoflow.run"; CSV keeps it in
// run.yaml beside the files, written by the caller).
using RecordingMetadata = std::vector<std::pair<std::string, std::string>>;

// timed_chunks (MCAP): also close chunks on the 50 ms wall-clock timer, bounding what a SIGKILL
// loses. Off for lockstep runs, whose chunks then close at a size only, so equal runs give
// byte-identical files; a lockstep run fills a chunk in a few milliseconds anyway.
std::unique_ptr<TopicSink> make_topic_sink(RecordFormat format, const std::string& dir,
                                           const RecordingMetadata& metadata = {}, bool timed_chunks = true);

}  // namespace servoflow
