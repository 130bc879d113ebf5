#pragma once
// CSV recording of topics: one file per topic, a header row, first column t in seconds, then seq,
// then every field flattened (position.0, position.1, ...). Rows are formatted on the owner's
// thread into a buffer and written by a background thread at least every 50 ms
// (record_flusher.hpp: whole lines only, so a SIGKILL leaves every file complete up to its last
// hand-over); close() (also on SIGINT/SIGTERM) writes everything that was recorded. Numbers are
// printed in the shortest form that reads back exactly, so equal runs give byte-identical files.

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "record_flusher.hpp"
#include "topic_sink.hpp"
#include "servoflow/sdk/messages.hpp"
#include "servoflow/sdk/ports.hpp"

namespace servoflow {

// Flattened field names of a message ("position.0", ...) and its values in the same order; shared
// by the recorder, echo and record so every tool spells fields the same way.
void field_names(MessageType type, int size, int aux_size, std::vector<std::string>& out);
void field_values(MessageType type, const SlotBase& slot, std::vector<double>& out);  // reuses out's capacity
// The inverse (servoflow replay): values in field_values' order into a slot already sized.
void set_field_values(MessageType type, SlotBase& slot, const std::vector<double>& values);
// Shortest text that reads back as exactly the same double.
void append_number(std::string& out, double v);

class Recorder : public TopicSink, private FlushedSink {
 public:
  explicit Recorder(std::string dir, FlushPolicy policy = {});
  ~Recorder() override;
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Owner thread. Returns the stream index used by append(); the header row is on disk when it
  // returns. Throws std::runtime_error if the file cannot be made.
  int add_topic(const std::string& topic, MessageType type, int size, int aux_size);
  int add_topic(const RecordedTopic& t) override { return add_topic(t.topic, t.type, t.size, t.aux_size); }
  void append(int stream, const SlotBase& slot) override;
  // Owner thread, once per tick (or per batch of appends): hands rows to the writer when it asks.
  void service() override { flusher_.service(); }
  void close() override;
  // Why a write failed (disk full, ...), "" if none; the first error only.
  std::string error() const override;

  const std::string& dir() const override { return dir_; }
  static std::string file_name(const std::string& topic);  // "/motor/voltage" -> "motor.voltage.csv"

 private:
  struct Stream {
    int fd = -1;
    std::string path;
    MessageType type;
    std::string active;          // owner appends here
    std::string spare;           // handed over, written by the flusher
    std::vector<double> values;  // reused row buffer
  };
  void hand_over() override;
  void write_spares() override;
  std::size_t largest_buffer() const override;
  void write_all(Stream& s, const std::string& bytes);

  std::string dir_;
  mutable std::mutex streams_mutex_;  // the list (add_topic vs the flusher), not the buffers
  std::vector<std::unique_ptr<Stream>> streams_;
  std::string error_;
  RecordFlusher flusher_;
  bool closed_ = false;
};

}  // namespace servoflow
