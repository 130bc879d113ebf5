#pragma once
// An MCAP writer (https://mcap.dev/spec, major version 0), the project's own: no MCAP library is
// packaged for Debian 12. Messages go into chunks (optionally zstd-compressed) with a message
// index per channel; close() writes the summary (schemas, channels, statistics, chunk, metadata
// and attachment indexes, summary offsets) so a viewer opens a large file without reading it.
//
// Durability: a chunk is written to the file (one writev) once it closes, on its size threshold,
// on its log-time span, or on flush(). A process killed with SIGKILL leaves a file without
// summary and footer that a streaming reader (or McapReader) reads up to its last complete chunk;
// what was still in the open chunk (and, with `background`, in chunks not yet written) is lost.
//
// Cost: the hot path (begin_message/end_message, write_message) appends to the open chunk and to
// a per-channel index; once those buffers have grown to a chunk's size it never allocates. With
// `background`, CRCs, compression and the file writes of closed chunks run on a writer thread, and
// the caller's thread only hands the chunk over (it waits when max_pending chunks are queued).
// The public calls are for one thread.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <string>
#include <utility>
#include <vector>

#include "byte_buffer.hpp"

namespace servoflow {

class McapError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class McapCompression { none, zstd };

struct McapWriterOptions {
  std::size_t chunk_size = 256 << 10;         // uncompressed bytes at which a chunk closes (256 KiB stay in L2)
  std::uint64_t chunk_span_ns = 0;            // >0: a chunk also closes when its log times span this much
  McapCompression compression = McapCompression::none;
  int zstd_level = 1;
  bool chunk_crc = true;                      // CRC32 of every chunk's records (readers check it)
  bool data_crc = true;                       // CRC32 of the whole data section (in Data End)
  std::string profile = "ros2";               // the MCAP profile named in the header
  std::string library = "servoflow";          // writer identification in the header
  bool background = false;                    // CRCs, compression and writes on a writer thread
  int max_pending = 2;                        // background: closed chunks queued before the caller waits
};

using McapMap = std::vector<std::pair<std::string, std::string>>;  // written in this order

// What the writer wrote, for tests and for the recorder's report.
struct McapChunkInfo {
  std::uint64_t offset = 0, length = 0;  // of the chunk record, in the file
  std::uint64_t start_ns = 0, end_ns = 0;
  std::uint64_t messages = 0;
  std::uint64_t uncompressed = 0, compressed = 0;
};

class McapWriter {
 public:
  McapWriter();
  ~McapWriter();  // close(), errors swallowed: call close() to see them
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Creates (truncates) path and writes the magic and header. Throws McapError.
  void open(const std::string& path, const McapWriterOptions& options = {});
  bool is_open() const { return fd_ >= 0; }

  // Ids start at 1. A schema or channel record goes into the open chunk (and the summary).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const McapMap& metadata = {});

  // A message whose payload the caller appends to the returned buffer (e.g. encode_ros2), then
  // end_message(). Nothing else may be called in between.
  ByteBuffer& begin_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                            std::uint64_t publish_time);
  void end_message();
  void write_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                     const void* data, std::size_t size);

  // Written to the file at once (outside chunks), indexed in the summary.
  void write_metadata(const std::string& name, const McapMap& entries);
  void write_attachment(const std::string& name, const std::string& media_type, std::uint64_t log_time,
                        std::uint64_t create_time, const std::string& data);

  // Closes the open chunk (if it holds anything) and writes it; with `background`, waits until the
  // writer thread has written everything handed to it. For a recorder's time-based policy.
  void flush();
  // The same without waiting for the writer thread: the chunk is on its way to the file. For a
  // loop that must not block on the disk (a recorder's wall-clock flush).
  void flush_async();
  // Last chunk, Data End, summary, footer, magic; closes the file. Idempotent.
  void close();

  // Valid after flush() or close() (the writer thread appends to them).
  const std::vector<McapChunkInfo>& chunks() const { return chunk_info_; }
  std::uint64_t bytes_written() const { return offset_; }
  std::uint64_t message_count() const { return message_count_; }
  std::uint64_t waits() const { return waits_; }  // background: hand-overs that found the queue full

 private:
  struct Channel {
    std::uint16_t schema_id;
    std::string topic, encoding;
    McapMap metadata;
    std::uint64_t messages = 0;
  };
  struct Schema {
    std::string name, encoding, data;
  };
  struct Indexed {  // a metadata or attachment record
    std::uint64_t offset, length;
    std::string name, media_type;
    std::uint64_t log_time = 0, create_time = 0, data_size = 0;
  };
  // A closed chunk (records and per-channel index) or, kind != chunk, a record written as it is.
  struct Job {
    enum Kind { chunk, metadata, attachment, stop } kind = chunk;
    ByteBuffer records;
    std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> index;  // [channel - 1]: (log_time, offset)
    std::uint64_t start_ns = 0, end_ns = 0, messages = 0;
    Indexed entry{};  // metadata and attachment jobs
  };
  struct ChunkIndex {
    McapChunkInfo info;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> message_index_offsets;
    std::uint64_t message_index_length = 0;
  };

  void write_file(const ByteBuffer& a, const std::uint8_t* b = nullptr, std::size_t b_size = 0, const ByteBuffer* c = nullptr);
  void close_chunk();
  void hand_over(std::unique_ptr<Job> job);  // to the writer thread, or written here
  void run_job(Job& job);
  void write_chunk(Job& job);
  void worker();
  void wait_idle();
  void rethrow();
  std::unique_ptr<Job> new_job();
  void check_open() const;
  void write_summary();

  McapWriterOptions opt_;
  std::string path_;
  int fd_ = -1;
  std::uint64_t offset_ = 0;  // bytes written to the file
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::unique_ptr<Job> open_;  // the chunk being filled
  std::size_t message_start_ = 0;
  std::uint64_t message_count_ = 0, start_ns_ = 0, end_ns_ = 0;
  ByteBuffer compressed_, head_, tail_;  // the writing side's buffers
  std::vector<ChunkIndex> chunk_index_;
  std::vector<McapChunkInfo> chunk_info_;
  std::vector<Indexed> metadata_, attachments_;
  void* zstd_ = nullptr;  // ZSTD_CCtx
  // background
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable work_, done_;
  std::deque<std::unique_ptr<Job>> queue_, free_;
  bool busy_ = false;
  std::exception_ptr error_;
  std::uint64_t waits_ = 0;
};

// CRC-32 (ISO-HDLC, zlib's crc32), continuing from crc: MCAP's checksum.
std::uint32_t mcap_crc32(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace servoflow
