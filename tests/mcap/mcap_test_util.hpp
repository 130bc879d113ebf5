#pragma once
// A deterministic stream of servoflow samples on four topics (one per message type, different
// sizes and rates, a few non-finite and extreme values), written to MCAP the way a recorder
// would, and helpers to run the Node.js reader and compare numbers exactly.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "mcap_writer.hpp"
#include "recorder.hpp"
#include "ros2_cdr.hpp"

namespace servoflow::test {

struct TopicSpec {
  std::string topic;
  MessageType type;
  int size, aux;
  std::int64_t period_ns;
  std::string unit, source;
};

inline std::vector<TopicSpec> test_topics() {
  return {{"/arm/joint_state", MessageType::joint_state, 3, 0, 1000000, "rad", "plant"},
          {"/arm/task_state", MessageType::task_state, 6, 0, 2000000, "m", "kinematics"},
          {"/arm/torque", MessageType::actuator_command, 2, 0, 1000000, "N*m", "controller"},
          {"/arm/sensors", MessageType::sensor_frame, 2, 4, 500000, "1", "a_rather_long_board_node_name"}};
}

// One sample as written: its topic, header and the values in the CSV recording's order.
struct Sample {
  int topic;
  std::uint64_t seq;
  std::int64_t stamp_ns;
  std::uint64_t publish_ns;
  std::vector<double> values;
};

inline std::unique_ptr<SlotBase> new_slot(MessageType type, int size, int aux) {
  std::unique_ptr<SlotBase> s;
  switch (type) {
    case MessageType::joint_state: { auto p = std::make_unique<Slot<JointState>>(); resize_message(p->value, size, aux); s = std::move(p); break; }
    case MessageType::task_state: { auto p = std::make_unique<Slot<TaskState>>(); resize_message(p->value, size, aux); s = std::move(p); break; }
    case MessageType::actuator_command: { auto p = std::make_unique<Slot<ActuatorCommand>>(); resize_message(p->value, size, aux); s = std::move(p); break; }
    case MessageType::sensor_frame: { auto p = std::make_unique<Slot<SensorFrame>>(); resize_message(p->value, size, aux); s = std::move(p); break; }
  }
  return s;
}

// Fills every field of a slot from rng; sample k of a topic gets a few special values.
inline void fill(MessageType type, SlotBase& slot, std::mt19937_64& rng, std::uint64_t k) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  auto special = [&](double v, int i) {
    if (k == 3 && i == 0) return std::numeric_limits<double>::quiet_NaN();
    if (k == 4 && i == 0) return -std::numeric_limits<double>::infinity();
    if (k == 5 && i == 0) return -0.0;
    if (k == 6 && i == 0) return 4.9e-324;
    if (k == 7 && i == 0) return 1.7976931348623157e308;
    return v;
  };
  auto set = [&](auto& vec) {
    for (int i = 0; i < vec.size(); ++i) vec[i] = special(u(rng), i);
  };
  switch (type) {
    case MessageType::joint_state: {
      auto& m = static_cast<Slot<JointState>&>(slot).value;
      set(m.position); set(m.velocity); set(m.acceleration); set(m.effort);
      break;
    }
    case MessageType::task_state: {
      auto& m = static_cast<Slot<TaskState>&>(slot).value;
      set(m.pose); set(m.twist); set(m.acceleration);
      break;
    }
    case MessageType::actuator_command: set(static_cast<Slot<ActuatorCommand>&>(slot).value.value); break;
    case MessageType::sensor_frame: {
      auto& m = static_cast<Slot<SensorFrame>&>(slot).value;
      for (int i = 0; i < m.encoder_counts.size(); ++i)
        m.encoder_counts[i] = static_cast<std::int32_t>(rng() % 4000000000ULL) - 2000000000;
      if (k == 2) m.encoder_counts[0] = std::numeric_limits<std::int32_t>::min();
      set(m.load_cells);
      break;
    }
  }
}

struct Written {
  std::vector<TopicSpec> topics;
  std::vector<Sample> samples;  // in write order
  std::vector<std::uint16_t> channel;  // per topic
  std::vector<McapChunkInfo> chunks;
  std::uint16_t std_channel = 0;  // /arm/joint_state again, as sensor_msgs/msg/JointState
};

// Writes duration_ns of the stream; stops after max_messages (then the writer is left open for
// the caller, e.g. to be killed) when that is > 0.
inline Written write_stream(McapWriter& w, const std::string& path, const McapWriterOptions& opt, std::int64_t duration_ns,
                            bool with_std_channel = true, std::size_t max_messages = 0) {
  Written out;
  out.topics = test_topics();
  w.open(path, opt);
  w.write_metadata("servoflow.run", {{"graph", "graph: arm\nnodes: {}\n"}, {"command_line", "servoflow run arm.yaml --record out"},
                                     {"git_revision", "0123abc-dirty"}});
  std::vector<std::unique_ptr<SlotBase>> slots;
  std::vector<std::vector<std::string>> names;
  std::vector<Ros2Encoder> encoders;  // what a recorder uses; its bytes equal encode_ros2's (test_ros2_cdr)
  for (const auto& t : out.topics) {
    std::uint16_t s = w.add_schema(ros2_type_name(t.type), "ros2msg", ros2msg_definition(t.type));
    out.channel.push_back(w.add_channel(s, t.topic, "cdr", {{"unit", t.unit}, {"source", t.source}}));
    slots.push_back(new_slot(t.type, t.size, t.aux));
    names.push_back(default_channel_names(t.size));
    encoders.emplace_back(t.type);
  }
  if (with_std_channel) {
    std::uint16_t s = w.add_schema("sensor_msgs/msg/JointState", "ros2msg", ros2msg_sensor_msgs_joint_state());
    out.std_channel = w.add_channel(s, "/arm/joint_state_std", "cdr");
  }
  std::mt19937_64 rng(20240615);
  std::vector<std::uint64_t> seq(out.topics.size(), 0);
  for (std::int64_t t = 0; t <= duration_ns; t += 500000) {
    for (std::size_t i = 0; i < out.topics.size(); ++i) {
      const TopicSpec& spec = out.topics[i];
      if (t % spec.period_ns != 0) continue;
      if (max_messages && out.samples.size() == max_messages) return out;
      SlotBase& slot = *slots[i];
      slot.seq = ++seq[i];
      slot.stamp_ns = t;
      fill(spec.type, slot, rng, slot.seq);
      Sample s{static_cast<int>(i), slot.seq, t, static_cast<std::uint64_t>(t) + 1000 + slot.seq, {}};
      field_values(spec.type, slot, s.values);
      Ros2SampleInfo info{slot.seq, t, spec.source, spec.unit, &names[i]};
      encoders[i].encode(slot, info, w.begin_message(out.channel[i], static_cast<std::uint32_t>(slot.seq),
                                                     static_cast<std::uint64_t>(t), s.publish_ns));
      w.end_message();
      out.samples.push_back(std::move(s));
      if (with_std_channel && i == 0) {
        encode_ros2(spec.type, slot, info, w.begin_message(out.std_channel, static_cast<std::uint32_t>(slot.seq),
                                                           static_cast<std::uint64_t>(t), static_cast<std::uint64_t>(t)));
        w.end_message();
      }
    }
  }
  w.close();
  out.chunks = w.chunks();
  return out;
}

inline std::string output_dir(const std::string& name) {
  std::string dir = std::string(SERVOFLOW_TEST_OUTPUT_DIR) + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Runs read_mcap.cjs; returns its JSON parsed (yaml-cpp reads JSON), or fails the test.
inline YAML::Node node_read(const std::string& mode, const std::string& file) {
  std::string cmd = std::string("NODE_PATH='") + SERVOFLOW_MCAP_NODE_PATH + "' '" + SERVOFLOW_NODE + "' '" +
                    SERVOFLOW_MCAP_SCRIPT + "' " + mode + " '" + file + "' 2>&1";
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed: " + cmd);
  std::string out;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  int rc = ::pclose(p);
  if (rc != 0) throw std::runtime_error("node reader failed (" + std::to_string(rc) + "): " + out.substr(0, 2000));
  return YAML::Load(out);
}

// A JSON number as the script prints it (non-finite ones as strings), read back exactly.
inline double number(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (s == "NaN") return std::numeric_limits<double>::quiet_NaN();
  if (s == "Infinity") return std::numeric_limits<double>::infinity();
  if (s == "-Infinity") return -std::numeric_limits<double>::infinity();
  return std::strtod(s.c_str(), nullptr);
}

// Equal as IEEE values: NaN equals NaN, -0 differs from +0.
inline bool same(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return a == b && std::signbit(a) == std::signbit(b);
}

inline std::vector<double> doubles(const YAML::Node& a) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(number(x));
  return v;
}

// The decoded message's values in the CSV recording's order.
inline std::vector<double> flatten(MessageType type, const YAML::Node& m) {
  std::vector<double> out;
  auto add = [&](const char* f) {
    for (double x : doubles(m[f])) out.push_back(x);
  };
  switch (type) {
    case MessageType::joint_state: for (const char* f : {"position", "velocity", "acceleration", "effort"}) add(f); break;
    case MessageType::task_state: for (const char* f : {"pose", "twist", "acceleration"}) add(f); break;
    case MessageType::actuator_command: add("value"); break;
    case MessageType::sensor_frame: add("encoder_counts"); add("load_cells"); break;
  }
  return out;
}

inline std::uint64_t u64(const YAML::Node& n) { return std::stoull(n.Scalar()); }

}  // namespace servoflow::test
