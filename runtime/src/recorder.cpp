#include "recorder.hpp"

#include <charconv>
#include <filesystem>
#include <stdexcept>

namespace servoflow {

namespace {

constexpr std::size_t kFlushBytes = 1 << 16;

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

Recorder::Recorder(std::string dir) : dir_(std::move(dir)) { std::filesystem::create_directories(dir_); }

Recorder::~Recorder() { close(); }

std::string Recorder::file_name(const std::string& topic) {
  std::string name;
  for (char c : topic.substr(topic.find_first_not_of('/'))) name += (c == '/') ? '.' : c;
  return name + ".csv";
}

int Recorder::add_topic(const std::string& topic, MessageType type, int size, int aux) {
  Stream s;
  s.type = type;
  std::string path = (std::filesystem::path(dir_) / file_name(topic)).string();
  s.file = std::fopen(path.c_str(), "w");
  if (!s.file) throw std::runtime_error("cannot write " + path);
  std::string h = "t,seq";
  std::vector<std::string> fields;
  field_names(type, size, aux, fields);
  for (const auto& f : fields) h += "," + f;
  s.buffer = h + "\n";
  streams_.push_back(std::move(s));
  return static_cast<int>(streams_.size() - 1);
}

void Recorder::append(int stream, const SlotBase& slot) {
  Stream& s = streams_[static_cast<std::size_t>(stream)];
  std::string& out = s.buffer;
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
  if (out.size() > kFlushBytes) {
    std::fwrite(out.data(), 1, out.size(), s.file);
    out.clear();
  }
}

void Recorder::flush() {
  for (auto& s : streams_) {
    if (!s.file) continue;
    std::fwrite(s.buffer.data(), 1, s.buffer.size(), s.file);
    s.buffer.clear();
    std::fflush(s.file);
  }
}

void Recorder::close() {
  flush();
  for (auto& s : streams_)
    if (s.file) {
      std::fclose(s.file);
      s.file = nullptr;
    }
}

}  // namespace servoflow
