#pragma once
// Reading MCAP files: the summary of a complete file (schemas, channels, statistics, chunk and
// metadata indexes, found from the footer without reading the data), or, for a file without one
// (cut short by SIGKILL, or written without a summary), a scan of the data section up to its last
// complete record. Messages come in log-time order across chunks (ties in file order).
//
// read_topics() decodes servoflow's own schemas (servoflow_msgs/msg/*, CDR) into the columns the
// CSV recording has (position.0, value.1, ...; t from the header stamp), as a TopicRecording, so
// plot, experiment metrics and fit read either format. Errors are RecordingError naming the file
// and the byte offset.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mcap_writer.hpp"
#include "servoflow/messages.hpp"
#include "servoflow/recording.hpp"

namespace servoflow {

struct McapSchemaRecord {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct McapChannelRecord {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  McapMap metadata;
};

struct McapMetadataRecord {
  std::string name;
  McapMap entries;
};

struct McapMessageView {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  const std::uint8_t* data;  // valid during the callback only
  std::size_t size;
};

class McapReader {
 public:
  explicit McapReader(const std::string& path);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  const std::string& path() const { return path_; }
  bool has_summary() const { return has_summary_; }  // false: scanned (e.g. cut short)
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::vector<McapSchemaRecord>& schemas() const { return schemas_; }
  const std::vector<McapChannelRecord>& channels() const { return channels_; }
  const McapChannelRecord* channel(const std::string& topic) const;  // nullptr if absent
  const McapSchemaRecord* schema(std::uint16_t id) const;
  std::vector<std::string> topics() const;  // sorted
  std::vector<McapMetadataRecord> metadata() const;
  std::size_t chunk_count() const { return chunks_.size(); }

  // Messages of the given channel ids (every channel if empty), in log-time order.
  void for_each_message(const std::vector<std::uint16_t>& channel_ids,
                        const std::function<void(const McapMessageView&)>& visit) const;

  // servoflow topics decoded into CSV-recording columns, in the order asked; one pass over the file.
  std::vector<TopicRecording> read_topics(const std::vector<std::string>& topics) const;
  TopicRecording read_topic(const std::string& topic) const { return std::move(read_topics({topic}).front()); }

 private:
  struct Chunk {
    std::uint64_t offset, length, start_ns, end_ns;
  };
  void read_summary(std::uint64_t summary_start, std::uint64_t summary_end, std::uint32_t crc);
  void scan();
  void add_schema(McapSchemaRecord s);
  void add_channel(McapChannelRecord c);
  std::vector<std::uint8_t> read_at(std::uint64_t offset, std::uint64_t size) const;
  std::vector<std::uint8_t> chunk_records(const Chunk& c) const;  // decompressed, CRC checked
  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const;

  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  bool has_summary_ = false;
  std::string profile_, library_;
  std::vector<McapSchemaRecord> schemas_;
  std::vector<McapChannelRecord> channels_;
  std::vector<Chunk> chunks_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> metadata_at_;  // offset, length
  std::vector<McapMetadataRecord> scanned_metadata_;
};

// The servoflow message type of a schema name (servoflow_msgs/msg/JointState, ...); false if none.
bool message_type_of_ros2(const std::string& schema_name, MessageType& type);

}  // namespace servoflow
