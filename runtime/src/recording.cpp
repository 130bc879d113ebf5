#include "servoflow/recording.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "diagnostics.hpp"
#include "mcap_reader.hpp"
#include "topic_sink.hpp"

namespace fs = std::filesystem;

namespace servoflow {

namespace {

// "12.000100000" -> 12000100000 exactly; other spellings (1e-3, a user's own CSV) through strtod.
bool parse_stamp(const char* b, const char* e, std::int64_t& ns) {
  const char* p = b;
  bool negative = false;
  if (p < e && (*p == '-' || *p == '+')) negative = *p++ == '-';
  std::int64_t whole = 0;
  const char* digits = p;
  while (p < e && *p >= '0' && *p <= '9') whole = whole * 10 + (*p++ - '0');
  std::int64_t frac = 0;
  int frac_digits = 0;
  bool exact = p > digits;
  if (p < e && *p == '.') {
    ++p;
    while (p < e && *p >= '0' && *p <= '9') {
      if (frac_digits < 9) {
        frac = frac * 10 + (*p - '0');
        ++frac_digits;
      } else if (*p != '0') {
        exact = false;  // finer than 1 ns
      }
      ++p;
    }
  }
  if (exact && p == e) {
    while (frac_digits++ < 9) frac *= 10;
    ns = whole * 1000000000 + frac;
    if (negative) ns = -ns;
    return true;
  }
  std::string text(b, e);
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  ns = static_cast<std::int64_t>(std::llround(v * 1e9));
  return true;
}

bool parse_double(const char* b, const char* e, double& v) {
  auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc() && r.ptr == e) return true;
  // from_chars rejects a leading '+'; accept it as strtod would.
  if (b < e && *b == '+') return parse_double(b + 1, e, v);
  return false;
}

}  // namespace

int TopicRecording::field_index(const std::string& field) const {
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (fields[i] == field) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& TopicRecording::column(const std::string& field) const {
  int i = field_index(field);
  if (i < 0)
    throw RecordingError(file + ": topic " + topic + " has no field '" + field + "'; " + valid_list(field, fields));
  return values[static_cast<std::size_t>(i)];
}

TopicRecording TopicRecording::read(const std::string& csv_file, const std::string& topic) {
  std::ifstream in(csv_file, std::ios::binary);
  if (!in) throw RecordingError("cannot read " + csv_file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  TopicRecording r;
  r.file = csv_file;
  r.topic = topic.empty() ? topic_from_file_name(fs::path(csv_file).filename().string()) : topic;

  std::size_t pos = 0;
  auto next_line = [&](const char*& b, const char*& e) {
    if (pos >= text.size()) return false;
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) nl = text.size();
    b = text.data() + pos;
    e = text.data() + nl;
    if (e > b && e[-1] == '\r') --e;
    pos = nl + 1;
    return true;
  };
  const char *b = nullptr, *e = nullptr;
  if (!next_line(b, e)) throw RecordingError(csv_file + ": empty file (expected a header t,seq,...)");
  std::vector<std::string> header;
  {
    std::string h(b, e);
    std::stringstream s(h);
    for (std::string f; std::getline(s, f, ',');) header.push_back(f);
  }
  if (header.size() < 2 || header[0] != "t")
    throw RecordingError(csv_file + ":1: expected a header starting with t (a servoflow recording)");
  // Columns after t: seq (when present) is kept out of fields.
  std::size_t first = (header.size() > 1 && header[1] == "seq") ? 2 : 1;
  r.fields.assign(header.begin() + static_cast<long>(first), header.end());
  r.values.assign(r.fields.size(), {});
  int line_no = 1;
  while (next_line(b, e)) {
    ++line_no;
    if (b == e) continue;
    std::size_t col = 0;
    const char* p = b;
    while (true) {
      const char* c = std::find(p, e, ',');
      if (col == 0) {
        std::int64_t ns = 0;
        if (!parse_stamp(p, c, ns))
          throw RecordingError(csv_file + ":" + std::to_string(line_no) + ": t is not a number: '" + std::string(p, c) + "'");
        r.t_ns.push_back(ns);
      } else if (col == 1 && first == 2) {
        std::uint64_t n = 0;
        auto res = std::from_chars(p, c, n);
        if (res.ec != std::errc() || res.ptr != c)
          throw RecordingError(csv_file + ":" + std::to_string(line_no) + ": seq is not a whole number: '" +
                               std::string(p, c) + "'");
        r.seq.push_back(n);
      } else if (col >= first) {
        if (col - first >= r.fields.size()) break;
        double v = 0;
        if (!parse_double(p, c, v))
          throw RecordingError(csv_file + ":" + std::to_string(line_no) + ": column " + header[col] +
                               " is not a number: '" + std::string(p, c) + "'");
        r.values[col - first].push_back(v);
      }
      ++col;
      if (c == e) break;
      p = c + 1;
    }
    if (col != header.size())
      throw RecordingError(csv_file + ":" + std::to_string(line_no) + ": " + std::to_string(col) + " columns, the header has " +
                           std::to_string(header.size()));
  }
  return r;
}

std::string stamp_text(std::int64_t ns) {
  char buf[48];
  const std::int64_t a = ns < 0 ? -ns : ns;
  std::snprintf(buf, sizeof buf, "%s%lld.%09lld", ns < 0 ? "-" : "", static_cast<long long>(a / 1000000000),
                static_cast<long long>(a % 1000000000));
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string topic_file_name(const std::string& topic) {
  std::string name;
  std::size_t start = topic.find_first_not_of('/');
  if (start == std::string::npos) return ".csv";
  for (char c : topic.substr(start)) name += (c == '/') ? '.' : c;
  return name + ".csv";
}

std::string topic_from_file_name(const std::string& file_name) {
  std::string stem = file_name;
  if (stem.size() > 4 && stem.compare(stem.size() - 4, 4, ".csv") == 0) stem.resize(stem.size() - 4);
  std::string topic = "/";
  for (char c : stem) topic += (c == '.') ? '/' : c;
  return topic;
}

namespace {

// A folder recorded with --format mcap holds run.mcap; any other folder holding exactly one .mcap
// is read the same way, as compare and replay read it (open_recording). "" if neither.
fs::path mcap_file_in(const std::string& dir) {
  const fs::path run = fs::path(dir) / mcap_recording_file();
  if (fs::is_regular_file(run)) return run;
  std::error_code ec;
  fs::path only;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file() || e.path().extension() != ".mcap") continue;
    if (!only.empty()) return {};
    only = e.path();
  }
  return only;
}

std::vector<std::string> csv_topics(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".csv")
      out.push_back(topic_from_file_name(entry.path().filename().string()));
  return out;
}

}  // namespace

std::vector<std::string> recorded_topics(const std::string& dir) {
  std::vector<std::string> out = csv_topics(dir);
  if (const fs::path mcap = mcap_file_in(dir); !mcap.empty()) {
    for (auto& t : McapReader(mcap.string()).topics())
      if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(std::move(t));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TopicRecording read_topic(const std::string& dir, const std::string& topic) {
  fs::path file = fs::path(dir) / topic_file_name(topic);
  if (fs::exists(file)) return TopicRecording::read(file.string(), topic);
  const fs::path mcap = mcap_file_in(dir);
  if (!mcap.empty()) return McapReader(mcap.string()).read_topic(topic);  // names the recorded topics if absent
  if (!fs::is_directory(dir)) throw RecordingError("no recording folder " + dir);
  throw RecordingError(dir + ": topic " + topic + " was not recorded (no " + file.filename().string() +
                       " and no .mcap); " + valid_list(topic, recorded_topics(dir)));
}

ErrorSeries tracking_error(const TopicRecording& measured, const std::string& measured_field,
                           const TopicRecording& reference, const std::string& reference_field) {
  const std::vector<double>& m = measured.column(measured_field);
  const std::vector<double>& r = reference.column(reference_field);
  ErrorSeries out;
  out.t_ns.reserve(reference.rows());
  out.error.reserve(reference.rows());
  // Both are in time order (the recorder appends as time advances): one merge pass.
  std::size_t j = 0;
  bool have = false;
  for (std::size_t i = 0; i < reference.rows(); ++i) {
    const std::int64_t t = reference.t_ns[i];
    while (j < measured.rows() && measured.t_ns[j] <= t) {
      ++j;
      have = true;
    }
    if (!have) continue;
    out.t_ns.push_back(t);
    out.error.push_back(r[i] - m[j - 1]);
  }
  return out;
}

}  // namespace servoflow
