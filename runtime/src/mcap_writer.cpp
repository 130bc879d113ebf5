#include "mcap_writer.hpp"

#include <fcntl.h>
#include <sys/uio.h>
#include <unistd.h>
#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <tuple>

#include "mcap_records.hpp"

namespace servoflow {

namespace mcap {

std::size_t begin_record(ByteBuffer& b, Op op) {
  std::size_t start = b.size();
  put_u8(b, static_cast<std::uint8_t>(op));
  put_u64(b, 0);  // length, patched by end_record
  return start;
}

void end_record(ByteBuffer& b, std::size_t start) {
  std::uint64_t len = b.size() - start - 9;
  std::memcpy(b.data() + start + 1, &len, 8);
}

void put_string(ByteBuffer& b, std::string_view s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b.append(s.data(), s.size());
}

void put_map(ByteBuffer& b, const McapMap& m) {
  std::size_t at = b.size();
  put_u32(b, 0);
  for (const auto& [k, v] : m) {
    put_string(b, k);
    put_string(b, v);
  }
  std::uint32_t len = static_cast<std::uint32_t>(b.size() - at - 4);
  std::memcpy(b.data() + at, &len, 4);
}

}  // namespace mcap

using namespace mcap;

std::uint32_t mcap_crc32(std::uint32_t crc, const void* data, std::size_t size) {
  // zlib's (braided, several bytes per step): 2-3x the speed of a slicing-by-8 table here.
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  while (size > 0) {
    auto n = static_cast<uInt>(std::min<std::size_t>(size, 1u << 30));
    c = ::crc32(c, p, n);
    p += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

McapWriter::McapWriter() = default;

McapWriter::~McapWriter() {
  try {
    close();
  } catch (...) {
  }
  if (thread_.joinable()) {  // close() failed half-way
    hand_over(nullptr);
    thread_.join();
  }
  if (fd_ >= 0) ::close(fd_);
  if (zstd_) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_));
}

void McapWriter::check_open() const {
  if (fd_ < 0) throw McapError("MCAP writer: no file is open");
}

std::unique_ptr<McapWriter::Job> McapWriter::new_job() {
  std::unique_ptr<Job> j;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!free_.empty()) {  // the last one freed: the warmest in cache
      j = std::move(free_.back());
      free_.pop_back();
    }
  }
  if (!j) j = std::make_unique<Job>();
  j->kind = Job::chunk;
  j->records.clear();
  j->index.resize(channels_.size());
  for (auto& i : j->index) i.clear();
  j->messages = j->start_ns = j->end_ns = 0;
  return j;
}

void McapWriter::open(const std::string& path, const McapWriterOptions& options) {
  if (fd_ >= 0) close();
  opt_ = options;
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw McapError("cannot write " + path + ": " + std::strerror(errno));
  offset_ = 0;
  data_crc_ = 0;
  schemas_.clear();
  channels_.clear();
  chunk_index_.clear();
  chunk_info_.clear();
  metadata_.clear();
  attachments_.clear();
  message_count_ = start_ns_ = end_ns_ = waits_ = 0;
  error_ = nullptr;
  if (opt_.compression == McapCompression::zstd && !zstd_) zstd_ = ZSTD_createCCtx();
  open_ = new_job();
  head_.clear();
  head_.append(kMagic, sizeof kMagic);
  std::size_t r = begin_record(head_, Op::header);
  put_string(head_, opt_.profile);
  put_string(head_, opt_.library);
  end_record(head_, r);
  write_file(head_);
  if (opt_.background) thread_ = std::thread([this] { worker(); });
}

void McapWriter::write_file(const ByteBuffer& a, const std::uint8_t* b, std::size_t b_size, const ByteBuffer* c) {
  iovec iov[3] = {{const_cast<std::uint8_t*>(a.data()), a.size()},
                  {const_cast<std::uint8_t*>(b), b_size},
                  {c ? const_cast<std::uint8_t*>(c->data()) : nullptr, c ? c->size() : 0}};
  if (opt_.data_crc)
    for (const iovec& v : iov) data_crc_ = mcap_crc32(data_crc_, v.iov_base, v.iov_len);
  int first = 0;
  while (first < 3) {
    ssize_t n = ::writev(fd_, iov + first, 3 - first);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw McapError("cannot write " + path_ + ": " + std::strerror(errno));
    }
    offset_ += static_cast<std::uint64_t>(n);
    auto left = static_cast<std::size_t>(n);
    while (first < 3 && left >= iov[first].iov_len) left -= iov[first++].iov_len;
    if (first < 3) {
      iov[first].iov_base = static_cast<std::uint8_t*>(iov[first].iov_base) + left;
      iov[first].iov_len -= left;
    }
  }
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  check_open();
  schemas_.push_back({name, encoding, data});
  auto id = static_cast<std::uint16_t>(schemas_.size());
  put_schema(open_->records, id, name, encoding, data);
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                                      const McapMap& metadata) {
  check_open();
  if (schema_id > schemas_.size()) throw McapError("MCAP writer: channel " + topic + " names unknown schema " + std::to_string(schema_id));
  channels_.push_back({schema_id, topic, message_encoding, metadata, 0});
  auto id = static_cast<std::uint16_t>(channels_.size());
  open_->index.resize(channels_.size());
  open_->index.back().reserve(1024);
  put_channel(open_->records, id, schema_id, topic, message_encoding, metadata);
  return id;
}

ByteBuffer& McapWriter::begin_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                                      std::uint64_t publish_time) {
  if (channel == 0 || channel > channels_.size()) throw McapError("MCAP writer: unknown channel " + std::to_string(channel));
  Job& j = *open_;
  message_start_ = j.records.size();
  std::uint8_t* p = j.records.extend(kMessageHeaderSize);
  p[0] = static_cast<std::uint8_t>(Op::message);
  std::memcpy(p + 9, &channel, 2);
  std::memcpy(p + 11, &sequence, 4);
  std::memcpy(p + 15, &log_time, 8);
  std::memcpy(p + 23, &publish_time, 8);
  j.index[channel - 1u].emplace_back(log_time, message_start_);
  ++channels_[channel - 1u].messages;
  if (j.messages++ == 0) {
    j.start_ns = j.end_ns = log_time;
  } else {
    j.start_ns = std::min(j.start_ns, log_time);
    j.end_ns = std::max(j.end_ns, log_time);
  }
  if (message_count_++ == 0) start_ns_ = end_ns_ = log_time;
  start_ns_ = std::min(start_ns_, log_time);
  end_ns_ = std::max(end_ns_, log_time);
  return j.records;
}

void McapWriter::end_message() {
  Job& j = *open_;
  std::uint64_t len = j.records.size() - message_start_ - 9;
  std::memcpy(j.records.data() + message_start_ + 1, &len, 8);
  if (j.records.size() >= opt_.chunk_size || (opt_.chunk_span_ns > 0 && j.end_ns - j.start_ns >= opt_.chunk_span_ns))
    close_chunk();
}

void McapWriter::write_message(std::uint16_t channel, std::uint32_t sequence, std::uint64_t log_time,
                               std::uint64_t publish_time, const void* data, std::size_t size) {
  begin_message(channel, sequence, log_time, publish_time).append(data, size);
  end_message();
}

void McapWriter::close_chunk() {
  if (open_->records.empty()) return;
  check_open();
  if (!thread_.joinable()) {  // written here: the same buffer again, still in cache
    run_job(*open_);
    open_->records.clear();
    for (auto& i : open_->index) i.clear();
    open_->messages = open_->start_ns = open_->end_ns = 0;
    return;
  }
  std::unique_ptr<Job> next = new_job();
  std::swap(next, open_);
  hand_over(std::move(next));
}

void McapWriter::rethrow() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

void McapWriter::hand_over(std::unique_ptr<Job> job) {
  if (!thread_.joinable()) {
    run_job(*job);
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(job));
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  if (job && queue_.size() >= static_cast<std::size_t>(std::max(1, opt_.max_pending))) {
    ++waits_;
    done_.wait(lock, [&] { return queue_.size() < static_cast<std::size_t>(std::max(1, opt_.max_pending)) || error_; });
  }
  if (error_ && job) std::rethrow_exception(error_);
  queue_.push_back(std::move(job));  // nullptr: stop
  work_.notify_one();
}

void McapWriter::worker() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    work_.wait(lock, [&] { return !queue_.empty(); });
    std::unique_ptr<Job> job = std::move(queue_.front());
    queue_.pop_front();
    if (!job) break;
    busy_ = true;
    lock.unlock();
    try {
      if (!error_) run_job(*job);
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      lock.unlock();
    }
    lock.lock();
    busy_ = false;
    free_.push_back(std::move(job));
    done_.notify_all();
  }
}

void McapWriter::wait_idle() {
  if (!thread_.joinable()) return;
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return (queue_.empty() && !busy_) || error_; });
}

void McapWriter::run_job(Job& job) {
  if (job.kind == Job::chunk) return write_chunk(job);
  job.entry.offset = offset_;
  job.entry.length = job.records.size();
  write_file(job.records);
  (job.kind == Job::metadata ? metadata_ : attachments_).push_back(job.entry);
}

void McapWriter::write_chunk(Job& job) {
  const ByteBuffer& chunk = job.records;
  const std::uint32_t crc = opt_.chunk_crc ? mcap_crc32(0, chunk.data(), chunk.size()) : 0;
  const std::uint8_t* records = chunk.data();
  std::size_t records_size = chunk.size();
  const char* compression = "";
  if (opt_.compression == McapCompression::zstd) {
    compressed_.resize(ZSTD_compressBound(chunk.size()));
    std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_), compressed_.data(), compressed_.size(), chunk.data(),
                                      chunk.size(), opt_.zstd_level);
    if (ZSTD_isError(n)) throw McapError("MCAP writer: zstd: " + std::string(ZSTD_getErrorName(n)));
    records = compressed_.data();
    records_size = n;
    compression = "zstd";
  }
  ChunkIndex ci;
  ci.info = {offset_, 0, job.start_ns, job.end_ns, job.messages, chunk.size(), records_size};
  head_.clear();
  put_u8(head_, static_cast<std::uint8_t>(Op::chunk));
  const std::size_t comp_len = std::strlen(compression);
  put_u64(head_, 8 + 8 + 8 + 4 + 4 + comp_len + 8 + records_size);
  put_u64(head_, job.start_ns);
  put_u64(head_, job.end_ns);
  put_u64(head_, chunk.size());
  put_u32(head_, crc);
  put_string(head_, compression);
  put_u64(head_, records_size);
  ci.info.length = head_.size() + records_size;

  tail_.clear();
  for (std::size_t i = 0; i < job.index.size(); ++i) {
    const auto& index = job.index[i];
    if (index.empty()) continue;
    ci.message_index_offsets.emplace_back(static_cast<std::uint16_t>(i + 1), offset_ + ci.info.length + tail_.size());
    std::size_t r = begin_record(tail_, Op::message_index);
    put_u16(tail_, static_cast<std::uint16_t>(i + 1));
    put_u32(tail_, static_cast<std::uint32_t>(index.size() * 16));
    tail_.append(index.data(), index.size() * 16);  // (u64, u64) pairs, little-endian
    end_record(tail_, r);
  }
  ci.message_index_length = tail_.size();
  write_file(head_, records, records_size, &tail_);
  chunk_info_.push_back(ci.info);
  chunk_index_.push_back(std::move(ci));
}

void McapWriter::flush() {
  check_open();
  close_chunk();
  wait_idle();
  rethrow();
}

void McapWriter::flush_async() {
  check_open();
  close_chunk();
  rethrow();
}

void McapWriter::write_metadata(const std::string& name, const McapMap& entries) {
  check_open();
  std::unique_ptr<Job> j = new_job();
  j->kind = Job::metadata;
  std::size_t r = begin_record(j->records, Op::metadata);
  put_string(j->records, name);
  put_map(j->records, entries);
  end_record(j->records, r);
  j->entry = {0, 0, name, "", 0, 0, 0};
  hand_over(std::move(j));
}

void McapWriter::write_attachment(const std::string& name, const std::string& media_type, std::uint64_t log_time,
                                  std::uint64_t create_time, const std::string& data) {
  check_open();
  std::unique_ptr<Job> j = new_job();
  j->kind = Job::attachment;
  ByteBuffer& b = j->records;
  std::size_t r = begin_record(b, Op::attachment);
  put_u64(b, log_time);
  put_u64(b, create_time);
  put_string(b, name);
  put_string(b, media_type);
  put_u64(b, data.size());
  b.append(data.data(), data.size());
  put_u32(b, mcap_crc32(0, b.data() + r + 9, b.size() - r - 9));
  end_record(b, r);
  j->entry = {0, 0, name, media_type, log_time, create_time, data.size()};
  hand_over(std::move(j));
}

void McapWriter::close() {
  if (fd_ < 0) return;
  close_chunk();
  if (thread_.joinable()) {
    hand_over(nullptr);
    thread_.join();
  }
  rethrow();
  head_.clear();
  std::size_t r = begin_record(head_, Op::data_end);
  put_u32(head_, opt_.data_crc ? data_crc_ : 0);
  end_record(head_, r);
  write_file(head_);
  write_summary();
  int rc = ::close(fd_);
  fd_ = -1;
  if (rc != 0) throw McapError("cannot write " + path_ + ": " + std::strerror(errno));
}

void McapWriter::write_summary() {
  const std::uint64_t summary_start = offset_;
  ByteBuffer& s = head_;
  s.clear();
  std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups;  // opcode, start, length
  auto group = [&](Op op, auto&& body) {
    std::size_t at = s.size();
    body();
    if (s.size() > at) groups.emplace_back(op, summary_start + at, s.size() - at);
  };
  group(Op::schema, [&] {
    for (std::size_t i = 0; i < schemas_.size(); ++i)
      put_schema(s, static_cast<std::uint16_t>(i + 1), schemas_[i].name, schemas_[i].encoding, schemas_[i].data);
  });
  group(Op::channel, [&] {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const Channel& c = channels_[i];
      put_channel(s, static_cast<std::uint16_t>(i + 1), c.schema_id, c.topic, c.encoding, c.metadata);
    }
  });
  group(Op::statistics, [&] {
    std::size_t rec = begin_record(s, Op::statistics);
    put_u64(s, message_count_);
    put_u16(s, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(s, static_cast<std::uint32_t>(channels_.size()));
    put_u32(s, static_cast<std::uint32_t>(attachments_.size()));
    put_u32(s, static_cast<std::uint32_t>(metadata_.size()));
    put_u32(s, static_cast<std::uint32_t>(chunk_index_.size()));
    put_u64(s, start_ns_);
    put_u64(s, end_ns_);
    put_u32(s, static_cast<std::uint32_t>(channels_.size() * 10));
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      put_u16(s, static_cast<std::uint16_t>(i + 1));
      put_u64(s, channels_[i].messages);
    }
    end_record(s, rec);
  });
  group(Op::chunk_index, [&] {
    for (const ChunkIndex& ci : chunk_index_) {
      std::size_t rec = begin_record(s, Op::chunk_index);
      put_u64(s, ci.info.start_ns);
      put_u64(s, ci.info.end_ns);
      put_u64(s, ci.info.offset);
      put_u64(s, ci.info.length);
      put_u32(s, static_cast<std::uint32_t>(ci.message_index_offsets.size() * 10));
      for (const auto& [ch, off] : ci.message_index_offsets) {
        put_u16(s, ch);
        put_u64(s, off);
      }
      put_u64(s, ci.message_index_length);
      put_string(s, opt_.compression == McapCompression::zstd ? "zstd" : "");
      put_u64(s, ci.info.compressed);
      put_u64(s, ci.info.uncompressed);
      end_record(s, rec);
    }
  });
  group(Op::attachment_index, [&] {
    for (const Indexed& a : attachments_) {
      std::size_t rec = begin_record(s, Op::attachment_index);
      put_u64(s, a.offset);
      put_u64(s, a.length);
      put_u64(s, a.log_time);
      put_u64(s, a.create_time);
      put_u64(s, a.data_size);
      put_string(s, a.name);
      put_string(s, a.media_type);
      end_record(s, rec);
    }
  });
  group(Op::metadata_index, [&] {
    for (const Indexed& m : metadata_) {
      std::size_t rec = begin_record(s, Op::metadata_index);
      put_u64(s, m.offset);
      put_u64(s, m.length);
      put_string(s, m.name);
      end_record(s, rec);
    }
  });
  const std::uint64_t offsets_start = summary_start + s.size();
  for (const auto& [op, start, length] : groups) {
    std::size_t rec = begin_record(s, Op::summary_offset);
    put_u8(s, static_cast<std::uint8_t>(op));
    put_u64(s, start);
    put_u64(s, length);
    end_record(s, rec);
  }
  put_u8(s, static_cast<std::uint8_t>(Op::footer));
  put_u64(s, kFooterSize - 9);
  put_u64(s, summary_start);
  put_u64(s, groups.empty() ? 0 : offsets_start);
  // The summary CRC covers the summary, the offsets and the footer up to this field.
  put_u32(s, mcap_crc32(0, s.data(), s.size()));
  s.append(kMagic, sizeof kMagic);
  bool crc = opt_.data_crc;
  opt_.data_crc = false;  // the data section ended at Data End
  write_file(s);
  opt_.data_crc = crc;
}

}  // namespace servoflow
