#include "mcap_recorder.hpp"

#include "recorder.hpp"

#include <filesystem>
#include <stdexcept>

namespace servoflow {

RecordFormat parse_record_format(const std::string& name) {
  if (name == "csv") return RecordFormat::csv;
  if (name == "mcap") return RecordFormat::mcap;
  throw std::invalid_argument("unknown recording format '" + name + "'; valid: csv, mcap");
}

const char* record_format_name(RecordFormat format) { return format == RecordFormat::mcap ? "mcap" : "csv"; }

McapRecorder::McapRecorder(std::string dir, const RecordingMetadata& metadata, bool timed_chunks, FlushPolicy policy)
    : dir_(std::move(dir)), timed_chunks_(timed_chunks), flusher_(*this, policy) {
  std::filesystem::create_directories(dir_);
  path_ = (std::filesystem::path(dir_) / mcap_recording_file()).string();
  McapWriterOptions o;
  o.background = true;  // CRCs and file writes off the loop's thread
  writer_.open(path_, o);
  if (!metadata.empty()) writer_.write_metadata("servoflow.run", metadata);
  schema_of_type_.assign(std::size(kMessageTypes), 0);
  if (timed_chunks_) flusher_.start();
}

McapRecorder::~McapRecorder() { close(); }

int McapRecorder::add_topic(const RecordedTopic& t) {
  std::uint16_t& schema = schema_of_type_[static_cast<std::size_t>(t.type)];
  if (schema == 0) schema = writer_.add_schema(ros2_type_name(t.type), "ros2msg", ros2msg_definition(t.type));
  McapMap meta;
  if (!t.unit.empty()) meta.emplace_back("unit", t.unit);
  if (!t.source.empty()) meta.emplace_back("source", t.source);
  auto s = std::make_unique<Stream>(t.type);
  s->channel = writer_.add_channel(schema, t.topic, "cdr", meta);
  s->source = t.source;
  s->unit = t.unit;
  if (t.type == MessageType::joint_state) s->names = default_channel_names(t.size);
  streams_.push_back(std::move(s));
  return static_cast<int>(streams_.size() - 1);
}

void McapRecorder::append(int stream, const SlotBase& slot) {
  if (!error_.empty()) return;
  Stream& s = *streams_[static_cast<std::size_t>(stream)];
  if (slot.stamp_ns < 0) {  // MCAP times are unsigned; servoflow's clocks start at 0
    error_ = path_ + ": a sample of channel " + std::to_string(s.channel) + " has a negative stamp";
    return;
  }
  const auto t = static_cast<std::uint64_t>(slot.stamp_ns);
  try {
    Ros2SampleInfo info{slot.seq, slot.stamp_ns, s.source, s.unit, s.names.empty() ? nullptr : &s.names};
    s.encoder.encode(slot, info, writer_.begin_message(s.channel, static_cast<std::uint32_t>(slot.seq), t, t));
    writer_.end_message();
  } catch (const std::exception& e) {
    fail(e);
  }
}

void McapRecorder::hand_over() {
  if (closed_ || !error_.empty()) return;
  try {
    writer_.flush_async();
  } catch (const std::exception& e) {
    fail(e);
  }
}

void McapRecorder::fail(const std::exception& e) {
  if (error_.empty()) error_ = e.what();
}

void McapRecorder::close() {
  if (closed_) return;
  flusher_.finish();  // its last hand-over closes the open chunk (a no-op when the timer never ran)
  closed_ = true;
  try {
    writer_.close();
  } catch (const std::exception& e) {
    fail(e);
  }
}

std::unique_ptr<TopicSink> make_topic_sink(RecordFormat format, const std::string& dir, const RecordingMetadata& metadata,
                                           bool timed_chunks) {
  if (format == RecordFormat::mcap) return std::make_unique<McapRecorder>(dir, metadata, timed_chunks);
  return std::make_unique<Recorder>(dir);
}

}  // namespace servoflow
