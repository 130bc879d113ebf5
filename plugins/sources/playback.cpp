// sources.playback: one topic of a CSV recording (a `servoflow run --record DIR` folder) published
// sample by sample at its recorded stamps: each tick publishes the latest sample stamped at or
// before the tick's time (a zero-order hold; 0 before the first sample, the last one after the
// end). On an ActuatorCommand the channels are the columns `columns` (default value.0 ...); on a
// JointState each channel i takes position.i, velocity.i, acceleration.i and effort.i where the
// recording has them (0 where not). Of rows sharing a stamp the first is played: the later ones
// are re-publications within that instant, such as a driver's safe state when the run stops.
//
// The CSV is parsed here rather than through the runtime's read_topic (servoflow/recording.hpp):
// plugins link only the header-only SDK (-Wl,--no-undefined, no libservoflow), so a block stays
// loadable by any host of the plugin ABI. A run.mcap folder is refused with that reason.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

namespace fs = std::filesystem;

// "/motor/command" -> "motor.command.csv", the recorder's file name.
std::string csv_name(const std::string& topic) {
  std::string name;
  for (char c : topic.substr(std::min(topic.find_first_not_of('/'), topic.size()))) name += c == '/' ? '.' : c;
  return name + ".csv";
}

// "12.000100000" -> 12000100000 ns exactly (the recorder's form); other spellings via strtod.
bool parse_stamp(const std::string& s, std::int64_t& ns) {
  std::size_t dot = s.find('.');
  const std::string whole = s.substr(0, dot), frac = dot == std::string::npos ? "" : s.substr(dot + 1);
  const bool plain = !whole.empty() && frac.size() <= 9 &&
                     std::all_of(whole.begin(), whole.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
                     std::all_of(frac.begin(), frac.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (plain) {
    ns = std::stoll(whole) * 1000000000 + (frac.empty() ? 0 : std::stoll((frac + "000000000").substr(0, 9)));
    return true;
  }
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v)) return false;
  ns = std::llround(v * 1e9);
  return true;
}

bool parse_number(const std::string& s, double& v) {
  const char* b = s.data() + (!s.empty() && s[0] == '+');
  auto r = std::from_chars(b, s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

class PlaybackBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("recording", &recording_, "folder of a CSV recording (servoflow run --record DIR)").required().non_empty().unit =
        "file";
    s.add("topic", &topic_, "the recorded topic to play, e.g. /motor/command").required().non_empty();
    s.add("channels", &channels_, "number of channels published").range(1, kMaxChannels);
    add_message_param(s, &message_);
    s.add("columns", &columns_, "actuator_command: the CSV columns of the channels, comma-separated (default value.0, value.1, ...)");
    s.add("unit", &unit_, "unit of the published signal (the recording does not store it)").non_empty();
  }

  void configure(ConfigureContext& ctx) override {
    read_csv();
    if (message_ == SignalMessage::kJointState) ctx.output("out", joint_out_, channels_, unit_, "played-back " + topic_);
    else ctx.output("out", command_out_, channels_, unit_, "played-back " + topic_);
  }

  void activate() override { next_ = 0; }

  Status step(const StepContext& ctx) override {
    const std::int64_t t_ns = std::llround(ctx.t * 1e9);
    while (next_ < stamps_.size() && stamps_[next_] <= t_ns) ++next_;
    const std::size_t fields = static_cast<std::size_t>(signal_fields(message_));
    const double* row = next_ == 0 ? nullptr : &samples_[(next_ - 1) * fields * static_cast<std::size_t>(channels_)];
    auto at = [&](std::size_t f, int i) { return row ? row[f * static_cast<std::size_t>(channels_) + static_cast<std::size_t>(i)] : 0.0; };
    if (message_ == SignalMessage::kJointState) {
      JointState& y = joint_out_.value();
      for (int i = 0; i < channels_; ++i) {
        y.position[i] = at(0, i);
        y.velocity[i] = at(1, i);
        y.acceleration[i] = at(2, i);
        y.effort[i] = at(3, i);
      }
    } else {
      ActuatorCommand& y = command_out_.value();
      for (int i = 0; i < channels_; ++i) y.value[i] = at(0, i);
    }
    return Status::ok();
  }

 private:
  // Reads the topic's CSV into stamps_ and samples_ (row-major: field, then channel); every
  // problem is a ConfigError naming the file, the line and what was expected.
  void read_csv() {
    const fs::path file = fs::path(recording_) / csv_name(topic_);
    if (!fs::is_directory(recording_)) throw ConfigError("recording '" + recording_ + "': no such folder");
    if (!fs::exists(file)) {
      if (fs::exists(fs::path(recording_) / "run.mcap"))
        throw ConfigError(recording_ + " holds run.mcap: sources.playback reads CSV recordings (record with --format csv); "
                          "plugins do not link the runtime's MCAP reader");
      std::vector<std::string> topics;
      for (const auto& e : fs::directory_iterator(recording_))
        if (e.path().extension() == ".csv") {
          std::string stem = e.path().stem().string(), t = "/";
          for (char c : stem) t += c == '.' ? '/' : c;
          topics.push_back(t);
        }
      std::sort(topics.begin(), topics.end());
      throw ConfigError(recording_ + ": topic " + topic_ + " was not recorded (no " + file.filename().string() +
                        "); recorded: " + (topics.empty() ? "none" : join(topics)));
    }
    std::ifstream in(file);
    std::string line;
    if (!std::getline(in, line)) throw ConfigError(file.string() + ": empty file (expected a header t,seq,...)");
    std::vector<std::string> header = split(line);
    if (header.empty() || header[0] != "t")
      throw ConfigError(file.string() + ":1: expected a header starting with t (a servoflow recording), found '" + line + "'");

    // The column of each (field, channel), -1 for a JointState field the recording lacks.
    const int fields = signal_fields(message_);
    std::vector<int> column(static_cast<std::size_t>(fields * channels_), -1);
    auto find = [&](const std::string& name) {
      auto it = std::find(header.begin(), header.end(), name);
      return it == header.end() ? -1 : static_cast<int>(it - header.begin());
    };
    const std::vector<std::string> valid(header.begin() + 1 + (header.size() > 1 && header[1] == "seq"), header.end());
    if (message_ == SignalMessage::kJointState) {
      const char* names[4] = {"position", "velocity", "acceleration", "effort"};
      for (int i = 0; i < channels_; ++i) {
        bool any = false;
        for (int f = 0; f < 4; ++f) {
          column[static_cast<std::size_t>(f * channels_ + i)] = find(std::string(names[f]) + "." + std::to_string(i));
          any = any || column[static_cast<std::size_t>(f * channels_ + i)] >= 0;
        }
        if (!any)
          throw ConfigError(file.string() + ": no field position." + std::to_string(i) + ", velocity." + std::to_string(i) +
                            ", acceleration." + std::to_string(i) + " or effort." + std::to_string(i) + " for channel " +
                            std::to_string(i) + " of a joint_state; the topic has: " + join(valid));
      }
    } else {
      std::vector<std::string> names = split(columns_);
      if (columns_.empty())
        for (int i = 0; i < channels_; ++i) names.push_back("value." + std::to_string(i));
      if (static_cast<int>(names.size()) != channels_)
        throw ConfigError("columns: " + std::to_string(names.size()) + " columns for " + std::to_string(channels_) +
                          " channels");
      for (int i = 0; i < channels_; ++i) {
        column[static_cast<std::size_t>(i)] = find(names[static_cast<std::size_t>(i)]);
        if (column[static_cast<std::size_t>(i)] < 1)
          throw ConfigError(file.string() + ": topic " + topic_ + " has no field '" + names[static_cast<std::size_t>(i)] +
                            "'; the topic has: " + join(valid));
      }
    }

    for (int line_no = 2; std::getline(in, line); ++line_no) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      const std::vector<std::string> cells = split(line);
      const std::string where = file.string() + ":" + std::to_string(line_no) + ": ";
      if (cells.size() != header.size())
        throw ConfigError(where + std::to_string(cells.size()) + " columns, the header has " + std::to_string(header.size()));
      std::int64_t ns = 0;
      if (!parse_stamp(cells[0], ns)) throw ConfigError(where + "t is not a number: '" + cells[0] + "'");
      if (!stamps_.empty() && ns < stamps_.back())
        throw ConfigError(where + "t = " + cells[0] + " s is before the previous row's: stamps must not decrease");
      if (!stamps_.empty() && ns == stamps_.back()) continue;  // a re-publication (a driver's safe state at the stop)
      stamps_.push_back(ns);
      for (int c : column) {
        double v = 0;
        if (c >= 0 && !parse_number(cells[static_cast<std::size_t>(c)], v))
          throw ConfigError(where + "column " + header[static_cast<std::size_t>(c)] + " is not a number: '" +
                            cells[static_cast<std::size_t>(c)] + "'");
        samples_.push_back(v);
      }
    }
    if (stamps_.empty()) throw ConfigError(file.string() + ": no samples after the header");
  }

  static std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string c; std::getline(in, c, ',');) {
      c.erase(0, c.find_first_not_of(' '));
      c.erase(c.find_last_not_of(' ') + 1);
      out.push_back(c);
    }
    return out;
  }

  std::string recording_, topic_, columns_, unit_ = "1";
  int channels_ = 1;
  SignalMessage message_ = SignalMessage::kActuatorCommand;
  std::vector<std::int64_t> stamps_;
  std::vector<double> samples_;  // per row: fields x channels
  std::size_t next_ = 0;         // rows stamped at or before the last tick
  Output<ActuatorCommand> command_out_;
  Output<JointState> joint_out_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::PlaybackBlock, "sources.playback",
                         "one topic of a CSV recording, published at its recorded stamps")
