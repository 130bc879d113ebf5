#include "ros2_cdr.hpp"

namespace servoflow {

namespace {

constexpr std::int64_t kNsPerSec = 1000000000;

const char* const kSeparator = "================================================================================\n";

const std::string kHeaderDeps = std::string(kSeparator) +
                                "MSG: std_msgs/Header\n"
                                "# Two-integer timestamp that is expressed as seconds and nanoseconds.\n"
                                "builtin_interfaces/Time stamp\n"
                                "# Transform frame with which this data is associated.\n"
                                "string frame_id\n" +
                                kSeparator +
                                "MSG: builtin_interfaces/Time\n"
                                "int32 sec\n"
                                "uint32 nanosec\n";

const std::string kTrailer =
    "uint64 seq     # the writer's sample counter, from 1\n"
    "string source  # the node that wrote the sample\n";

const std::string kJointState =
    "# servoflow JointState: one entry per joint, drum or motor. The fields up to effort are\n"
    "# sensor_msgs/msg/JointState's, in its order.\n"
    "std_msgs/Header header  # stamp: the sample's time on the run's clock; frame_id empty\n"
    "string[] name\n"
    "float64[] position\n"
    "float64[] velocity\n"
    "float64[] effort\n"
    "float64[] acceleration\n" +
    kTrailer + kHeaderDeps;

const std::string kTaskState =
    "# servoflow TaskState: pose (x, y, z [m], psi, theta, phi [rad]), its rates and second rates.\n"
    "std_msgs/Header header\n"
    "float64[] pose\n"
    "float64[] twist\n"
    "float64[] acceleration\n" +
    kTrailer + kHeaderDeps;

const std::string kActuatorCommand =
    "# servoflow ActuatorCommand: per-channel actuator values in the port's unit.\n"
    "std_msgs/Header header\n"
    "string unit  # V, 1 (duty), N*m, ...\n"
    "float64[] value\n" +
    kTrailer + kHeaderDeps;

const std::string kSensorFrame =
    "# servoflow SensorFrame: raw readings as a board reports them.\n"
    "std_msgs/Header header\n"
    "int32[] encoder_counts\n"
    "float64[] load_cells  # N\n" +
    kTrailer + kHeaderDeps;

const std::string kSensorMsgsJointState =
    "std_msgs/Header header\n"
    "string[] name\n"
    "float64[] position\n"
    "float64[] velocity\n"
    "float64[] effort\n" +
    kHeaderDeps;

void header(CdrWriter& w, const Ros2SampleInfo& info) {
  w.stamp(info.stamp_ns);
  w.string("");  // frame_id
}

template <class V> void read_vector(CdrReader& r, V& v, int n) {
  v.resize(n);
  if constexpr (std::is_same_v<typename V::Scalar, double>) r.f64_array(v.data(), n);
  else r.i32_array(v.data(), n);
}

// Reads a sequence that must have n entries (n < 0: the first one sets it).
template <class V> void read_same(CdrReader& r, V& v, int& n, int capacity, const char* field) {
  int count = r.sequence_count(capacity, field);
  if (n >= 0 && count != n)
    throw CdrError(std::string("CDR: field ") + field + " has " + std::to_string(count) + " entries, the message's other fields " +
                   std::to_string(n));
  n = count;
  read_vector(r, v, count);
}

}  // namespace

void CdrWriter::encapsulation() {
  static const std::uint8_t kHeader[4] = {0x00, 0x01, 0x00, 0x00};  // CDR_LE, no options
  out_.append(kHeader, 4);
  origin_ = out_.size();
}

void CdrWriter::string(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size() + 1));
  std::uint8_t* p = out_.extend(s.size() + 1);
  if (!s.empty()) std::memcpy(p, s.data(), s.size());
  p[s.size()] = 0;
}

std::size_t CdrWriter::f64_sequence(const double* v, int n) {
  u32(static_cast<std::uint32_t>(n));
  if (n == 0) return position();
  align(8);
  std::size_t at = position();
  out_.append(v, sizeof(double) * static_cast<std::size_t>(n));
  return at;
}

std::size_t CdrWriter::i32_sequence(const std::int32_t* v, int n) {
  u32(static_cast<std::uint32_t>(n));
  std::size_t at = position();
  if (n > 0) out_.append(v, sizeof(std::int32_t) * static_cast<std::size_t>(n));
  return at;
}

void CdrWriter::stamp(std::int64_t ns) {
  std::int64_t sec = ns / kNsPerSec, rem = ns % kNsPerSec;
  if (rem < 0) {
    rem += kNsPerSec;
    sec -= 1;
  }
  i32(static_cast<std::int32_t>(sec));
  u32(static_cast<std::uint32_t>(rem));
}

void CdrReader::encapsulation() {
  need(4);
  if (data_[0] != 0x00 || data_[1] != 0x01)
    throw CdrError("CDR: encapsulation " + std::to_string(data_[0]) + "," + std::to_string(data_[1]) +
                   " is not little-endian plain CDR (0,1)");
  pos_ = origin_ = 4;
}

void CdrReader::need(std::size_t n) const {
  if (n > size_ - pos_)
    throw CdrError("CDR: message ends at byte " + std::to_string(size_) + ", " + std::to_string(n) + " more needed at byte " +
                   std::to_string(pos_));
}

std::string_view CdrReader::string() {
  std::uint32_t n = u32();
  if (n == 0) return {};  // some writers send 0 for an empty string
  need(n);
  const char* s = reinterpret_cast<const char*>(data_ + pos_);
  pos_ += n;
  if (s[n - 1] != '\0') throw CdrError("CDR: string at byte " + std::to_string(pos_ - n) + " has no terminating NUL");
  return std::string_view(s, n - 1);
}

int CdrReader::sequence_count(int capacity, const char* field) {
  std::uint32_t n = u32();
  if (n > static_cast<std::uint32_t>(capacity))
    throw CdrError(std::string("CDR: field ") + field + " has " + std::to_string(n) + " entries, at most " +
                   std::to_string(capacity) + " fit a servoflow message");
  return static_cast<int>(n);
}

void CdrReader::f64_array(double* out, int n) {
  if (n == 0) return;
  align(8);
  std::size_t bytes = sizeof(double) * static_cast<std::size_t>(n);
  need(bytes);
  std::memcpy(out, data_ + pos_, bytes);
  pos_ += bytes;
}

void CdrReader::i32_array(std::int32_t* out, int n) {
  if (n == 0) return;
  align(4);
  std::size_t bytes = sizeof(std::int32_t) * static_cast<std::size_t>(n);
  need(bytes);
  std::memcpy(out, data_ + pos_, bytes);
  pos_ += bytes;
}

std::int64_t CdrReader::stamp() {
  std::int64_t sec = i32();
  std::uint32_t nsec = u32();
  if (nsec >= kNsPerSec) throw CdrError("CDR: nanosec " + std::to_string(nsec) + " is not below 1e9");
  return sec * kNsPerSec + static_cast<std::int64_t>(nsec);
}

const char* ros2_type_name(MessageType type) {
  switch (type) {
    case MessageType::joint_state: return "servoflow_msgs/msg/JointState";
    case MessageType::task_state: return "servoflow_msgs/msg/TaskState";
    case MessageType::actuator_command: return "servoflow_msgs/msg/ActuatorCommand";
    case MessageType::sensor_frame: return "servoflow_msgs/msg/SensorFrame";
  }
  return "?";
}

const std::string& ros2msg_definition(MessageType type) {
  switch (type) {
    case MessageType::joint_state: return kJointState;
    case MessageType::task_state: return kTaskState;
    case MessageType::actuator_command: return kActuatorCommand;
    case MessageType::sensor_frame: return kSensorFrame;
  }
  return kJointState;
}

const std::string& ros2msg_sensor_msgs_joint_state() { return kSensorMsgsJointState; }

std::vector<std::string> default_channel_names(int n) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(std::to_string(i));
  return out;
}

namespace {

// The message's arrays in wire order, with their sizes (the layout without positions).
void arrays_of(MessageType type, const SlotBase& slot, const void* data[4], Ros2Layout& l) {
  auto add = [&](const auto& v) {
    data[l.arrays] = v.data();
    l.count[l.arrays] = static_cast<int>(v.size());
    l.element[l.arrays] = static_cast<int>(sizeof(v[0]));
    ++l.arrays;
  };
  l.arrays = 0;
  switch (type) {
    case MessageType::joint_state: {
      const JointState& m = static_cast<const Slot<JointState>&>(slot).value;
      add(m.position); add(m.velocity); add(m.effort); add(m.acceleration);  // sensor_msgs' order, then ours
      break;
    }
    case MessageType::task_state: {
      const TaskState& m = static_cast<const Slot<TaskState>&>(slot).value;
      add(m.pose); add(m.twist); add(m.acceleration);
      break;
    }
    case MessageType::actuator_command: add(static_cast<const Slot<ActuatorCommand>&>(slot).value.value); break;
    case MessageType::sensor_frame: {
      const SensorFrame& m = static_cast<const Slot<SensorFrame>&>(slot).value;
      add(m.encoder_counts); add(m.load_cells);
      break;
    }
  }
}

void encode_fields(MessageType type, const SlotBase& slot, const Ros2SampleInfo& info, ByteBuffer& out, Ros2Layout& l) {
  const void* data[4];
  arrays_of(type, slot, data, l);
  CdrWriter w(out);
  w.encapsulation();
  l.stamp = w.position();
  header(w, info);
  if (type == MessageType::joint_state) {
    int names = info.names ? static_cast<int>(info.names->size()) : 0;
    w.u32(static_cast<std::uint32_t>(names));
    for (int i = 0; i < names; ++i) w.string((*info.names)[static_cast<std::size_t>(i)]);
  }
  if (type == MessageType::actuator_command) w.string(info.unit);
  for (int i = 0; i < l.arrays; ++i)
    l.at[i] = l.element[i] == 8 ? w.f64_sequence(static_cast<const double*>(data[i]), l.count[i])
                                : w.i32_sequence(static_cast<const std::int32_t*>(data[i]), l.count[i]);
  w.u64(info.seq);
  l.seq = w.position() - 8;
  w.string(info.source);
}

}  // namespace

void encode_ros2(MessageType type, const SlotBase& slot, const Ros2SampleInfo& info, ByteBuffer& out) {
  Ros2Layout layout;
  encode_fields(type, slot, info, out, layout);
}

bool Ros2Encoder::same_shape(const Ros2Layout& now, const Ros2SampleInfo& info) const {
  for (int i = 0; i < now.arrays; ++i)
    if (now.count[i] != layout_.count[i]) return false;
  // The same objects as last time (a recorder's per-topic strings): no need to compare the text.
  if (info.source.data() != last_source_ || info.unit.data() != last_unit_ || info.names != last_names_) {
    if (info.source != source_ || info.unit != unit_) return false;
  } else if (info.source.size() != source_.size() || info.unit.size() != unit_.size()) {
    return false;
  }
  if (type_ != MessageType::joint_state) return true;
  std::size_t n = info.names ? info.names->size() : 0;
  if (n != names_.size()) return false;
  for (std::size_t i = 0; i < n; ++i)
    if ((*info.names)[i] != names_[i]) return false;
  return true;
}

void Ros2Encoder::encode(const SlotBase& slot, const Ros2SampleInfo& info, ByteBuffer& out) {
  const void* data[4];
  Ros2Layout now;
  arrays_of(type_, slot, data, now);
  const bool same = have_ && same_shape(now, info);
  last_source_ = info.source.data();
  last_unit_ = info.unit.data();
  last_names_ = info.names;
  if (!same) {
    bytes_.clear();
    encode_fields(type_, slot, info, bytes_, layout_);
    source_.assign(info.source);
    unit_.assign(info.unit);
    if (info.names) names_ = *info.names;
    else names_.clear();
    have_ = true;
    out.append(bytes_.data(), bytes_.size());
    return;
  }
  std::uint8_t* p = out.extend(bytes_.size());
  std::memcpy(p, bytes_.data(), bytes_.size());
  std::int64_t sec = info.stamp_ns / kNsPerSec, rem = info.stamp_ns % kNsPerSec;
  if (rem < 0) {
    rem += kNsPerSec;
    sec -= 1;
  }
  auto sec32 = static_cast<std::int32_t>(sec);
  auto nsec = static_cast<std::uint32_t>(rem);
  std::memcpy(p + layout_.stamp, &sec32, 4);
  std::memcpy(p + layout_.stamp + 4, &nsec, 4);
  for (int i = 0; i < now.arrays; ++i) {
    auto bytes = static_cast<std::size_t>(now.count[i] * now.element[i]);
    if (bytes == 8) std::memcpy(p + layout_.at[i], data[i], 8);  // one channel: a store, not a call
    else std::memcpy(p + layout_.at[i], data[i], bytes);
  }
  std::memcpy(p + layout_.seq, &info.seq, 8);
}

Ros2Decoded decode_ros2(MessageType type, const std::uint8_t* data, std::size_t size, SlotBase& slot) {
  CdrReader r(data, size);
  r.encapsulation();
  slot.stamp_ns = r.stamp();
  r.string();  // frame_id
  Ros2Decoded d;
  switch (type) {
    case MessageType::joint_state: {
      JointState& m = static_cast<Slot<JointState>&>(slot).value;
      std::uint32_t names = r.u32();
      for (std::uint32_t i = 0; i < names; ++i) r.string();
      d.names = static_cast<int>(names);
      int n = -1;
      read_same(r, m.position, n, kMaxChannels, "position");
      read_same(r, m.velocity, n, kMaxChannels, "velocity");
      read_same(r, m.effort, n, kMaxChannels, "effort");
      read_same(r, m.acceleration, n, kMaxChannels, "acceleration");
      break;
    }
    case MessageType::task_state: {
      TaskState& m = static_cast<Slot<TaskState>&>(slot).value;
      int n = -1;
      read_same(r, m.pose, n, kMaxTaskDofs, "pose");
      read_same(r, m.twist, n, kMaxTaskDofs, "twist");
      read_same(r, m.acceleration, n, kMaxTaskDofs, "acceleration");
      break;
    }
    case MessageType::actuator_command: {
      ActuatorCommand& m = static_cast<Slot<ActuatorCommand>&>(slot).value;
      d.unit = r.string();
      int n = -1;
      read_same(r, m.value, n, kMaxChannels, "value");
      break;
    }
    case MessageType::sensor_frame: {
      SensorFrame& m = static_cast<Slot<SensorFrame>&>(slot).value;
      int n = -1, aux = -1;
      read_same(r, m.encoder_counts, n, kMaxChannels, "encoder_counts");
      read_same(r, m.load_cells, aux, kMaxChannels, "load_cells");
      break;
    }
  }
  slot.seq = r.u64();
  d.source = r.string();
  return d;
}

}  // namespace servoflow
