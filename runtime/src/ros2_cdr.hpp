#pragma once
// ROS 2's wire encoding of servoflow's messages: little-endian plain CDR (XCDR1, encapsulation
// CDR_LE), as rmw_fastrtps, rosbag2 and Foxglove write and read it. Shared by the MCAP writer and
// reader, and meant for the ROS 2-named DDS publication and the Foxglove bridge.
//
// Encoding rules (OMG CDR): a 4-byte encapsulation header {0x00, 0x01, 0x00, 0x00}; every
// primitive aligned to its own size (8 for float64/uint64), measured from the end of that header;
// a string is a uint32 length counting a terminating NUL, the bytes, the NUL; a sequence is a
// uint32 count and its elements (no padding before an empty one); builtin_interfaces/Time is
// int32 sec, uint32 nanosec.
//
// The message definitions (ros2msg, servoflow_msgs/msg/<Type>) keep every field of a servoflow
// message, so a recording reads back exactly. JointState's first fields are those of
// sensor_msgs/msg/JointState in the same order, so its bytes begin with a valid one of those.
// docs/recording.md says why these types and what the viewers show.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "byte_buffer.hpp"
#include "servoflow/messages.hpp"
#include "servoflow/ports.hpp"

namespace servoflow {

class CdrError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Appends CDR to a ByteBuffer; alignment is relative to the byte after the encapsulation header,
// so a message can be encoded at any offset of a larger buffer (an MCAP chunk).
class CdrWriter {
 public:
  explicit CdrWriter(ByteBuffer& out) : out_(out), start_(out.size()), origin_(out.size()) {}
  void encapsulation();  // writes the header and moves the alignment origin past it
  void u32(std::uint32_t v) { put(&v, 4); }
  void i32(std::int32_t v) { put(&v, 4); }
  void u64(std::uint64_t v) { put(&v, 8); }
  void f64(double v) { put(&v, 8); }
  void string(std::string_view s);
  // The sequences return where their elements start, from the start of the message.
  std::size_t f64_sequence(const double* v, int n);
  std::size_t i32_sequence(const std::int32_t* v, int n);
  void stamp(std::int64_t ns);  // builtin_interfaces/Time
  std::size_t position() const { return out_.size() - start_; }  // from the start of the message

 private:
  void align(std::size_t a) {  // a is a power of two: a mask, not a division, on the hot path
    std::size_t pad = (origin_ - out_.size()) & (a - 1);
    if (pad) std::memset(out_.extend(pad), 0, pad);
  }
  void put(const void* v, std::size_t n) {
    align(n);
    std::memcpy(out_.extend(n), v, n);
  }
  ByteBuffer& out_;
  std::size_t start_, origin_;
};

// Reads CDR written as above; every read is bounds-checked and throws CdrError.
class CdrReader {
 public:
  CdrReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  void encapsulation();  // checks for CDR_LE and moves the origin past the header
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::int32_t i32() { return get<std::int32_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  double f64() { return get<double>(); }
  std::string_view string();
  // A sequence's count, checked against capacity (what the servoflow message can hold).
  int sequence_count(int capacity, const char* field);
  void f64_array(double* out, int n);
  void i32_array(std::int32_t* out, int n);
  std::int64_t stamp();
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }

 private:
  template <class T> T get() {
    align(sizeof(T));
    need(sizeof(T));
    T v;
    std::memcpy(&v, data_ + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  void align(std::size_t a) {
    std::size_t pad = (origin_ - pos_) & (a - 1);
    need(pad);
    pos_ += pad;
  }
  void need(std::size_t n) const;
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t origin_ = 0;
  std::size_t pos_ = 0;
};

// What every sample of a topic carries besides its values.
struct Ros2SampleInfo {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::string_view source;                              // the writer node
  std::string_view unit;                                // ActuatorCommand only
  const std::vector<std::string>* names = nullptr;      // JointState only: channel names (none if null)
};

// "servoflow_msgs/msg/JointState", ...
const char* ros2_type_name(MessageType type);
// The ros2msg schema text: the type's .msg, then each dependency after a line of 80 '=' and
// "MSG: <type>", as rosbag2 stores it in MCAP.
const std::string& ros2msg_definition(MessageType type);
// sensor_msgs/msg/JointState's definition, for decoders that want the standard type.
const std::string& ros2msg_sensor_msgs_joint_state();
// Names "0", "1", ... for a JointState's name field when a port has none.
std::vector<std::string> default_channel_names(int n);

// Appends one message (encapsulation header included) to out, field by field.
void encode_ros2(MessageType type, const SlotBase& slot, const Ros2SampleInfo& info, ByteBuffer& out);

// Where a message's changing parts sit in its bytes (from the encapsulation header on).
struct Ros2Layout {
  std::size_t stamp = 0, seq = 0;
  int arrays = 0;
  std::size_t at[4] = {};
  int count[4] = {};
  int element[4] = {};  // bytes per entry
};

// The same bytes as encode_ros2, for one topic's stream, at the cost of a copy: the first message
// is encoded field by field and kept; the next ones copy it and patch the stamp, the values and
// seq, as long as their sizes, source, unit and names are the same (else field by field again).
// The text is compared only when it comes from other objects than last time: change a source,
// unit or names vector in place and pass it again, and the old text is sent. No allocation once
// out has grown.
class Ros2Encoder {
 public:
  explicit Ros2Encoder(MessageType type) : type_(type) {}
  void encode(const SlotBase& slot, const Ros2SampleInfo& info, ByteBuffer& out);
  MessageType type() const { return type_; }

 private:
  bool same_shape(const Ros2Layout& now, const Ros2SampleInfo& info) const;
  MessageType type_;
  bool have_ = false;
  ByteBuffer bytes_;
  Ros2Layout layout_;
  std::string source_, unit_;
  std::vector<std::string> names_;
  const char* last_source_ = nullptr;
  const char* last_unit_ = nullptr;
  const std::vector<std::string>* last_names_ = nullptr;
};

// Decodes a message written by encode_ros2 into slot (a Slot of type's message, seq and stamp_ns
// set). Source and unit are returned as views into data. Throws CdrError for anything else
// (truncated, too many channels, a field of another length than the message's other fields).
struct Ros2Decoded {
  std::string_view source;
  std::string_view unit;
  int names = 0;  // JointState: how many names it carried
};
Ros2Decoded decode_ros2(MessageType type, const std::uint8_t* data, std::size_t size, SlotBase& slot);

}  // namespace servoflow
