#include "mcap_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <queue>

#include "diagnostics.hpp"
#include "mcap_records.hpp"
#include "recorder.hpp"
#include "ros2_cdr.hpp"

namespace servoflow {

using namespace mcap;

namespace {

// Bounds-checked little-endian fields of one record; `base` is its offset in the file (or in a
// chunk's records) for error messages.
class Fields {
 public:
  Fields(const std::uint8_t* p, std::size_t n, std::uint64_t base) : p_(p), n_(n), base_(base) {}
  bool ok(std::size_t k) const { return k <= n_ - at_; }
  template <class T> T get() {
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  std::string string() {
    auto len = get<std::uint32_t>();
    return std::string(reinterpret_cast<const char*>(take(len)), len);
  }
  McapMap map() {
    auto len = get<std::uint32_t>();
    Fields m(take(len), len, base_ + at_ - len);
    McapMap out;
    while (m.at_ < m.n_) {
      std::string k = m.string();
      out.emplace_back(std::move(k), m.string());
    }
    return out;
  }
  const std::uint8_t* take(std::size_t k) {
    if (!ok(k)) throw RecordingError("byte " + std::to_string(base_ + at_) + ": record ends " + std::to_string(n_ - at_) +
                                     " bytes on, " + std::to_string(k) + " needed");
    const std::uint8_t* q = p_ + at_;
    at_ += k;
    return q;
  }
  std::size_t left() const { return n_ - at_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_, at_ = 0;
  std::uint64_t base_;
};

// One record in a byte range: opcode, content. False when the range ends before the record does.
struct RecordView {
  Op op;
  const std::uint8_t* body;
  std::uint64_t length;  // of the content
};
bool next_record(const std::uint8_t* p, std::uint64_t n, std::uint64_t& at, RecordView& r) {
  if (n - at < 9) return false;
  std::uint64_t len;
  std::memcpy(&len, p + at + 1, 8);
  if (len > n - at - 9) return false;
  r = {static_cast<Op>(p[at]), p + at + 9, len};
  at += 9 + len;
  return true;
}

McapSchemaRecord parse_schema(Fields f) {
  McapSchemaRecord s;
  s.id = f.get<std::uint16_t>();
  s.name = f.string();
  s.encoding = f.string();
  s.data = f.string();
  return s;
}

McapChannelRecord parse_channel(Fields f) {
  McapChannelRecord c;
  c.id = f.get<std::uint16_t>();
  c.schema_id = f.get<std::uint16_t>();
  c.topic = f.string();
  c.message_encoding = f.string();
  c.metadata = f.map();
  return c;
}

McapMetadataRecord parse_metadata(Fields f) {
  McapMetadataRecord m;
  m.name = f.string();
  m.entries = f.map();
  return m;
}

std::unique_ptr<SlotBase> make_slot(MessageType type) {
  return visit_message_type(type, [](auto tag) -> std::unique_ptr<SlotBase> {
    return std::make_unique<Slot<typename decltype(tag)::type>>();
  });
}

// The channel count (the first channel-sized field's length) and the auxiliary size of a slot.
void sizes_of(MessageType type, const SlotBase& slot, int& size, int& aux) {
  size = -1;
  aux = 0;
  visit_message_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    for_each_field(static_cast<const Slot<T>&>(slot).value, [&](const char*, const auto& v, FieldSize s) {
      if (s == FieldSize::aux) aux = static_cast<int>(v.size());
      else if (size < 0) size = static_cast<int>(v.size());
    });
  });
}

}  // namespace

bool message_type_of_ros2(const std::string& schema_name, MessageType& type) {
  for (MessageType t : {MessageType::joint_state, MessageType::task_state, MessageType::actuator_command, MessageType::sensor_frame})
    if (schema_name == ros2_type_name(t)) {
      type = t;
      return true;
    }
  return false;
}

McapReader::McapReader(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw RecordingError("cannot read " + path + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) fail(0, std::strerror(errno));
  size_ = static_cast<std::uint64_t>(st.st_size);
  auto head = read_at(0, std::min<std::uint64_t>(size_, 8));
  if (head.size() < 8 || std::memcmp(head.data(), kMagic, 8) != 0) fail(0, "not an MCAP file (no MCAP magic at its start)");
  std::uint64_t tail = 8 + kFooterSize + 8;
  if (size_ >= tail) {
    auto end = read_at(size_ - kFooterSize - 8, kFooterSize + 8);
    if (std::memcmp(end.data() + kFooterSize, kMagic, 8) == 0 && end[0] == static_cast<std::uint8_t>(Op::footer)) {
      Fields f(end.data() + 9, kFooterSize - 9, size_ - kFooterSize - 8 + 9);
      auto summary_start = f.get<std::uint64_t>();
      f.get<std::uint64_t>();  // summary offsets: not needed, the summary is read whole
      auto crc = f.get<std::uint32_t>();
      if (summary_start != 0) {
        if (summary_start < 8 || summary_start > size_ - kFooterSize - 8) fail(size_ - kFooterSize - 8, "footer: summary start out of the file");
        read_summary(summary_start, size_ - kFooterSize - 8, crc);
      }
    }
  }
  if (!has_summary_) scan();
}

McapReader::~McapReader() {
  if (fd_ >= 0) ::close(fd_);
}

void McapReader::fail(std::uint64_t offset, const std::string& what) const {
  throw RecordingError(path_ + ": byte " + std::to_string(offset) + ": " + what);
}

std::vector<std::uint8_t> McapReader::read_at(std::uint64_t offset, std::uint64_t size) const {
  if (offset > size_ || size > size_ - offset) fail(offset, "record reaches past the end of the file (" + std::to_string(size_) + " bytes)");
  std::vector<std::uint8_t> out(size);
  std::size_t done = 0;
  while (done < size) {
    ssize_t n = ::pread(fd_, out.data() + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(offset + done, n < 0 ? std::strerror(errno) : "unexpected end of file");
    done += static_cast<std::size_t>(n);
  }
  return out;
}

void McapReader::add_schema(McapSchemaRecord s) {
  if (s.id == 0 || schema(s.id)) return;  // id 0 is invalid; repeats are identical by the spec
  schemas_.push_back(std::move(s));
}

void McapReader::add_channel(McapChannelRecord c) {
  for (const auto& e : channels_)
    if (e.id == c.id) return;
  channels_.push_back(std::move(c));
}

void McapReader::read_summary(std::uint64_t start, std::uint64_t end, std::uint32_t crc) {
  // The summary CRC runs over the summary, its offsets and the footer up to its CRC field.
  auto bytes = read_at(start, end - start + kFooterSize - 4);
  if (crc != 0 && mcap_crc32(0, bytes.data(), bytes.size()) != crc) fail(start, "summary CRC mismatch (the file is damaged)");
  std::uint64_t at = 0, n = end - start;
  RecordView r;
  while (at < n) {
    std::uint64_t rec_at = start + at;
    if (!next_record(bytes.data(), n, at, r)) fail(rec_at, "summary record cut short");
    Fields f(r.body, r.length, rec_at + 9);
    try {
      if (r.op == Op::schema) add_schema(parse_schema(f));
      else if (r.op == Op::channel) add_channel(parse_channel(f));
      else if (r.op == Op::chunk_index) {
        Chunk c{};
        c.start_ns = f.get<std::uint64_t>();
        c.end_ns = f.get<std::uint64_t>();
        c.offset = f.get<std::uint64_t>();
        c.length = f.get<std::uint64_t>();
        chunks_.push_back(c);
      } else if (r.op == Op::metadata_index) {
        auto off = f.get<std::uint64_t>();
        metadata_at_.emplace_back(off, f.get<std::uint64_t>());
      }
    } catch (const RecordingError& e) {
      throw RecordingError(path_ + ": " + e.what());
    }
  }
  auto h = read_at(8, std::min<std::uint64_t>(size_ - 8, 9));
  std::uint64_t hlen;
  std::memcpy(&hlen, h.data() + 1, 8);
  if (h[0] != static_cast<std::uint8_t>(Op::header) || hlen > size_) fail(8, "expected the header record after the magic");
  auto body = read_at(17, hlen);
  Fields f(body.data(), body.size(), 17);
  profile_ = f.string();
  library_ = f.string();
  has_summary_ = true;
}

void McapReader::scan() {
  auto bytes = read_at(0, size_);
  std::uint64_t at = 8;
  RecordView r;
  bool first = true;
  while (true) {
    std::uint64_t rec_at = at;
    if (!next_record(bytes.data(), size_, at, r)) break;  // cut short: what is complete is kept
    Fields f(r.body, r.length, rec_at + 9);
    try {
      if (first && r.op != Op::header) fail(rec_at, "expected the header record after the magic");
      first = false;
      if (r.op == Op::header) {
        profile_ = f.string();
        library_ = f.string();
      } else if (r.op == Op::schema) add_schema(parse_schema(f));
      else if (r.op == Op::channel) add_channel(parse_channel(f));
      else if (r.op == Op::metadata) scanned_metadata_.push_back(parse_metadata(f));
      else if (r.op == Op::chunk) {
        Chunk c{rec_at, at - rec_at, f.get<std::uint64_t>(), f.get<std::uint64_t>()};
        chunks_.push_back(c);
        auto records = chunk_records(c);  // schemas and channels live in chunks
        std::uint64_t k = 0;
        RecordView in;
        while (next_record(records.data(), records.size(), k, in)) {
          Fields g(in.body, in.length, k - in.length);
          if (in.op == Op::schema) add_schema(parse_schema(g));
          else if (in.op == Op::channel) add_channel(parse_channel(g));
        }
      } else if (r.op == Op::data_end || r.op == Op::footer) break;
    } catch (const RecordingError& e) {
      if (std::strncmp(e.what(), path_.c_str(), path_.size()) == 0) throw;
      throw RecordingError(path_ + ": " + e.what());
    }
  }
  if (first) fail(8, "no complete header record");
}

std::vector<std::uint8_t> McapReader::chunk_records(const Chunk& c) const {
  auto rec = read_at(c.offset, c.length);
  if (rec.size() < 9 || rec[0] != static_cast<std::uint8_t>(Op::chunk)) fail(c.offset, "chunk index points at no chunk record");
  Fields f(rec.data() + 9, rec.size() - 9, c.offset + 9);
  try {
    f.get<std::uint64_t>();
    f.get<std::uint64_t>();
    auto uncompressed = f.get<std::uint64_t>();
    auto crc = f.get<std::uint32_t>();
    std::string compression = f.string();
    auto size = f.get<std::uint64_t>();
    const std::uint8_t* data = f.take(size);
    std::vector<std::uint8_t> out;
    if (compression.empty()) {
      if (size != uncompressed) fail(c.offset, "uncompressed chunk of " + std::to_string(size) + " bytes claims " + std::to_string(uncompressed));
      out.assign(data, data + size);
    } else if (compression == "zstd") {
      out.resize(uncompressed);
      std::size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
      if (ZSTD_isError(n) || n != uncompressed)
        fail(c.offset, std::string("zstd chunk does not decompress to its size: ") + (ZSTD_isError(n) ? ZSTD_getErrorName(n) : "size"));
    } else {
      fail(c.offset, "chunk compression '" + compression + "' is not supported (valid: none, zstd)");
    }
    if (crc != 0 && mcap_crc32(0, out.data(), out.size()) != crc) fail(c.offset, "chunk CRC mismatch (the file is damaged)");
    return out;
  } catch (const RecordingError& e) {
    if (std::strncmp(e.what(), path_.c_str(), path_.size()) == 0) throw;
    throw RecordingError(path_ + ": " + e.what());
  }
}

const McapChannelRecord* McapReader::channel(const std::string& topic) const {
  for (const auto& c : channels_)
    if (c.topic == topic) return &c;
  return nullptr;
}

const McapSchemaRecord* McapReader::schema(std::uint16_t id) const {
  for (const auto& s : schemas_)
    if (s.id == id) return &s;
  return nullptr;
}

std::vector<std::string> McapReader::topics() const {
  std::vector<std::string> out;
  for (const auto& c : channels_) out.push_back(c.topic);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<McapMetadataRecord> McapReader::metadata() const {
  if (!has_summary_) return scanned_metadata_;
  std::vector<McapMetadataRecord> out;
  for (const auto& [off, len] : metadata_at_) {
    auto rec = read_at(off, len);
    if (rec.size() < 9 || rec[0] != static_cast<std::uint8_t>(Op::metadata)) fail(off, "metadata index points at no metadata record");
    try {
      out.push_back(parse_metadata(Fields(rec.data() + 9, rec.size() - 9, off + 9)));
    } catch (const RecordingError& e) {
      throw RecordingError(path_ + ": " + e.what());
    }
  }
  return out;
}

void McapReader::for_each_message(const std::vector<std::uint16_t>& ids,
                                  const std::function<void(const McapMessageView&)>& visit) const {
  std::vector<const Chunk*> order;
  for (const auto& c : chunks_) order.push_back(&c);
  std::stable_sort(order.begin(), order.end(), [](const Chunk* a, const Chunk* b) {
    return a->start_ns != b->start_ns ? a->start_ns < b->start_ns : a->offset < b->offset;
  });
  struct Loaded {
    std::vector<std::uint8_t> records;
    std::size_t pending = 0;
  };
  struct Pending {
    std::uint64_t log_time, order;
    std::size_t slot, offset;
    bool operator>(const Pending& o) const { return log_time != o.log_time ? log_time > o.log_time : order > o.order; }
  };
  std::vector<Loaded> loaded;
  std::priority_queue<Pending, std::vector<Pending>, std::greater<Pending>> heap;
  std::uint64_t counter = 0;
  std::size_t next = 0;
  auto wanted = [&](std::uint16_t ch) { return ids.empty() || std::find(ids.begin(), ids.end(), ch) != ids.end(); };
  while (true) {
    // A chunk may hold messages older than what is queued: load every chunk that starts before it.
    while (next < order.size() && (heap.empty() || order[next]->start_ns <= heap.top().log_time)) {
      Loaded l{chunk_records(*order[next]), 0};
      std::uint64_t k = 0;
      RecordView r;
      while (next_record(l.records.data(), l.records.size(), k, r)) {
        if (r.op != Op::message || r.length < kMessageHeaderSize - 9) continue;
        std::uint16_t ch;
        std::uint64_t t;
        std::memcpy(&ch, r.body, 2);
        std::memcpy(&t, r.body + 6, 8);
        if (!wanted(ch)) continue;
        heap.push({t, counter++, loaded.size(), static_cast<std::size_t>(r.body - l.records.data())});
        ++l.pending;
      }
      loaded.push_back(std::move(l));
      ++next;
    }
    if (heap.empty()) break;
    Pending p = heap.top();
    heap.pop();
    Loaded& l = loaded[p.slot];
    const std::uint8_t* b = l.records.data() + p.offset;
    std::uint64_t len;
    std::memcpy(&len, b - 8, 8);
    McapMessageView m{};
    std::memcpy(&m.channel, b, 2);
    std::memcpy(&m.sequence, b + 2, 4);
    std::memcpy(&m.log_time, b + 6, 8);
    std::memcpy(&m.publish_time, b + 14, 8);
    m.data = b + 22;
    m.size = len - 22;
    visit(m);
    if (--l.pending == 0) std::vector<std::uint8_t>().swap(l.records);
  }
}

std::vector<TopicRecording> McapReader::read_topics(const std::vector<std::string>& topics) const {
  struct Decoder {
    MessageType type;
    std::unique_ptr<SlotBase> slot;
    int size = -1, aux = -1;
    std::vector<double> row;
  };
  std::vector<TopicRecording> out(topics.size());
  std::vector<Decoder> dec(topics.size());
  std::vector<std::uint16_t> ids;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const McapChannelRecord* c = channel(topics[i]);
    if (!c) throw RecordingError(path_ + ": topic " + topics[i] + " was not recorded; " + valid_list(topics[i], this->topics()));
    const McapSchemaRecord* s = schema(c->schema_id);
    if (!s || !message_type_of_ros2(s->name, dec[i].type) || c->message_encoding != "cdr")
      throw RecordingError(path_ + ": topic " + topics[i] + " has schema '" + (s ? s->name : std::string("none")) + "' in '" +
                           c->message_encoding + "'; servoflow reads its own types (servoflow_msgs/msg/*, cdr)");
    dec[i].slot = make_slot(dec[i].type);
    out[i].topic = topics[i];
    out[i].file = path_;
    ids.push_back(c->id);
  }
  std::uint64_t count = 0;
  for_each_message(ids, [&](const McapMessageView& m) {
    ++count;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (ids[i] != m.channel) continue;
      Decoder& d = dec[i];
      TopicRecording& r = out[i];
      try {
        decode_ros2(d.type, m.data, m.size, *d.slot);
      } catch (const CdrError& e) {
        throw RecordingError(path_ + ": topic " + r.topic + ", message " + std::to_string(r.rows() + 1) + ": " + e.what());
      }
      int size = 0, aux = 0;
      sizes_of(d.type, *d.slot, size, aux);
      if (d.size < 0) {
        d.size = size;
        d.aux = aux;
        field_names(d.type, size, aux, r.fields);
        r.values.assign(r.fields.size(), {});
      } else if (size != d.size || aux != d.aux) {
        throw RecordingError(path_ + ": topic " + r.topic + ", message " + std::to_string(r.rows() + 1) + " has " +
                             std::to_string(size) + "+" + std::to_string(aux) + " channels, the first had " +
                             std::to_string(d.size) + "+" + std::to_string(d.aux));
      }
      field_values(d.type, *d.slot, d.row);
      r.t_ns.push_back(d.slot->stamp_ns);
      r.seq.push_back(d.slot->seq);
      for (std::size_t k = 0; k < d.row.size(); ++k) r.values[k].push_back(d.row[k]);
    }
  });
  return out;
}

}  // namespace servoflow
