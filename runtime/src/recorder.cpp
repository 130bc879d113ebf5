#include "recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

namespace servoflow {

namespace {

template <class V> void push_all(std::vector<double>& out, const V& v) {
  for (int i = 0; i < v.size(); ++i) out.push_back(static_cast<double>(v[i]));
}
void names(std::vector<std::string>& out, const char* field, int n) {
  for (int i = 0; i < n; ++i) out.push_back(std::string(field) + "." + std::to_string(i));
}

}  // namespace

void append_number(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void field_names(MessageType type, int size, int aux, std::vector<std::string>& out) {
  visit_message_type(type, [&](auto tag) {
    typename decltype(tag)::type m;
    for_each_field(m, [&](const char* field, const auto&, FieldSize kind) {
      names(out, field, kind == FieldSize::aux ? aux : size);
    });
  });
}

void field_values(MessageType type, const SlotBase& slot, std::vector<double>& out) {
  out.clear();
  visit_message_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    for_each_field(static_cast<const Slot<T>&>(slot).value, [&](const char*, const auto& v, FieldSize) { push_all(out, v); });
  });
}

void set_field_values(MessageType type, SlotBase& slot, const std::vector<double>& values) {
  visit_message_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    std::size_t k = 0;
    for_each_field(static_cast<Slot<T>&>(slot).value, [&](const char*, auto& v, FieldSize) {
      using Scalar = typename std::decay_t<decltype(v)>::Scalar;
      for (int i = 0; i < v.size() && k < values.size(); ++i) v[i] = static_cast<Scalar>(values[k++]);
    });
  });
}

Recorder::Recorder(std::string dir, FlushPolicy policy) : dir_(std::move(dir)), flusher_(*this, policy) {
  std::filesystem::create_directories(dir_);
  flusher_.start();
}

Recorder::~Recorder() { close(); }

std::string Recorder::file_name(const std::string& topic) {
  std::string name;
  for (char c : topic.substr(topic.find_first_not_of('/'))) name += (c == '/') ? '.' : c;
  return name + ".csv";
}

int Recorder::add_topic(const std::string& topic, MessageType type, int size, int aux) {
  auto s = std::make_unique<Stream>();
  s->type = type;
  s->path = (std::filesystem::path(dir_) / file_name(topic)).string();
  s->fd = ::open(s->path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (s->fd < 0) throw std::runtime_error("cannot write " + s->path + ": " + std::strerror(errno));
  std::string h = "t,seq";
  std::vector<std::string> fields;
  field_names(type, size, aux, fields);
  for (const auto& f : fields) h += "," + f;
  std::lock_guard<std::mutex> lock(streams_mutex_);
  write_all(*s, h + "\n");  // before any row: a file killed early still says what it holds
  streams_.push_back(std::move(s));
  return static_cast<int>(streams_.size() - 1);
}

void Recorder::append(int stream, const SlotBase& slot) {
  Stream& s = *streams_[static_cast<std::size_t>(stream)];
  std::string& out = s.active;
  char buf[40];
  // t in seconds from integer ns: exact decimal, no rounding differences between runs.
  std::int64_t ns = slot.stamp_ns;
  int len = std::snprintf(buf, sizeof buf, "%s%lld.%09lld", ns < 0 ? "-" : "", static_cast<long long>(std::llabs(ns) / 1000000000),
                          static_cast<long long>(std::llabs(ns) % 1000000000));
  out.append(buf, static_cast<std::size_t>(len));
  auto r = std::to_chars(buf, buf + sizeof buf, slot.seq);
  out += ',';
  out.append(buf, r.ptr);
  field_values(s.type, slot, s.values);
  for (double v : s.values) {
    out += ',';
    append_number(out, v);
  }
  out += '\n';
}

void Recorder::hand_over() {
  for (auto& s : streams_) {
    if (s->active.empty()) continue;
    if (s->spare.empty()) {
      s->spare.swap(s->active);  // keeps both capacities: no allocation once warmed up
    } else {
      s->spare += s->active;
      s->active.clear();
    }
  }
}

void Recorder::write_spares() {
  std::lock_guard<std::mutex> lock(streams_mutex_);
  for (auto& s : streams_) {
    if (s->spare.empty()) continue;
    write_all(*s, s->spare);
    s->spare.clear();
  }
}

std::size_t Recorder::largest_buffer() const {
  std::size_t m = 0;
  for (const auto& s : streams_) m = std::max(m, s->active.size());
  return m;
}

// Whole buffers of whole lines, retried on short writes, so a file never ends inside a row
// unless the kernel itself cuts a multi-page write (a SIGKILL landing inside this call).
void Recorder::write_all(Stream& s, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size() && s.fd >= 0) {
    const ssize_t n = ::write(s.fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      if (error_.empty()) error_ = s.path + ": " + (n < 0 ? std::strerror(errno) : "short write");
      return;
    }
  }
}

std::string Recorder::error() const {
  std::lock_guard<std::mutex> lock(streams_mutex_);
  return error_;
}

void Recorder::close() {
  if (closed_) return;
  closed_ = true;
  flusher_.finish();
  std::lock_guard<std::mutex> lock(streams_mutex_);
  for (auto& s : streams_)
    if (s->fd >= 0) {
      ::close(s->fd);
      s->fd = -1;
    }
}

}  // namespace servoflow
