#pragma once
// MCAP recording (`--format mcap`): one DIR/run.mcap per run, every topic a channel with a
// ros2msg schema and CDR messages (docs/recording.md says why), log and publish time both the
// sample's stamp, so a lockstep run gives the same file every time. The run's description goes
// first, as metadata "servoflow.run", so a killed run keeps it.
//
// Durability follows the CSV recorder's policy: with timed_chunks, every 50 ms of wall time (and
// whenever a chunk reaches its size) the open chunk is handed to the writer's thread, so a SIGKILL
// loses at most that much; the file then has no summary, and readers scan it up to its last
// complete chunk. Without (lockstep), chunks close at their size only: equal runs, equal bytes.

#include <memory>
#include <string>
#include <vector>

#include "mcap_writer.hpp"
#include "record_flusher.hpp"
#include "ros2_cdr.hpp"
#include "topic_sink.hpp"

namespace servoflow {

class McapRecorder : public TopicSink, private FlushedSink {
 public:
  McapRecorder(std::string dir, const RecordingMetadata& metadata, bool timed_chunks, FlushPolicy policy = {});
  ~McapRecorder() override;
  McapRecorder(const McapRecorder&) = delete;
  McapRecorder& operator=(const McapRecorder&) = delete;

  int add_topic(const RecordedTopic& t) override;
  void append(int stream, const SlotBase& slot) override;
  void service() override { flusher_.service(); }
  void close() override;
  std::string error() const override { return error_; }
  const std::string& dir() const override { return dir_; }
  const std::string& path() const { return path_; }

 private:
  struct Stream {
    std::uint16_t channel = 0;
    Ros2Encoder encoder;
    std::string source, unit;
    std::vector<std::string> names;
    explicit Stream(MessageType t) : encoder(t) {}
  };
  // The flusher is the wall-clock timer: its hand-over closes the open chunk; the MCAP writer's
  // own thread writes it.
  void hand_over() override;
  void write_spares() override {}
  std::size_t largest_buffer() const override { return 0; }
  void fail(const std::exception& e);

  std::string dir_, path_;
  McapWriter writer_;
  std::vector<std::uint16_t> schema_of_type_;  // by MessageType, 0 = not yet added
  std::vector<std::unique_ptr<Stream>> streams_;
  std::string error_;
  bool timed_chunks_;
  RecordFlusher flusher_;
  bool closed_ = false;
};

}  // namespace servoflow
