// The CDR encoder against a hand-computed message and against eProsima Fast CDR (the serializer
// under ROS 2's rmw_fastrtps) writing the same fields; the decoder round trip and its errors.

#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <random>

#include "mcap_test_util.hpp"

using namespace servoflow;
using namespace servoflow::test;

namespace {

std::vector<std::uint8_t> encode(MessageType type, const SlotBase& slot, const Ros2SampleInfo& info) {
  ByteBuffer b;
  encode_ros2(type, slot, info, b);
  return {b.data(), b.data() + b.size()};
}

template <class V> std::vector<typename V::Scalar> vec(const V& v) { return {v.data(), v.data() + v.size()}; }

// The same message serialised field by field with Fast CDR.
std::vector<std::uint8_t> fast_cdr(MessageType type, const SlotBase& slot, const Ros2SampleInfo& info) {
  std::vector<char> buf(4096);
  eprosima::fastcdr::FastBuffer fb(buf.data(), buf.size());
  eprosima::fastcdr::Cdr cdr(fb, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  std::int64_t sec = info.stamp_ns / 1000000000, nsec = info.stamp_ns % 1000000000;
  if (nsec < 0) { nsec += 1000000000; sec -= 1; }
  cdr << static_cast<std::int32_t>(sec) << static_cast<std::uint32_t>(nsec) << std::string();
  switch (type) {
    case MessageType::joint_state: {
      const auto& m = static_cast<const Slot<JointState>&>(slot).value;
      cdr << (info.names ? *info.names : std::vector<std::string>()) << vec(m.position) << vec(m.velocity) << vec(m.effort)
          << vec(m.acceleration);
      break;
    }
    case MessageType::task_state: {
      const auto& m = static_cast<const Slot<TaskState>&>(slot).value;
      cdr << vec(m.pose) << vec(m.twist) << vec(m.acceleration);
      break;
    }
    case MessageType::actuator_command:
      cdr << std::string(info.unit) << vec(static_cast<const Slot<ActuatorCommand>&>(slot).value.value);
      break;
    case MessageType::sensor_frame: {
      const auto& m = static_cast<const Slot<SensorFrame>&>(slot).value;
      cdr << vec(m.encoder_counts) << vec(m.load_cells);
      break;
    }
  }
  cdr << static_cast<std::uint64_t>(info.seq) << std::string(info.source);
  auto n = cdr.getSerializedDataLength();
  return {buf.begin(), buf.begin() + static_cast<long>(n)};
}

}  // namespace

TEST(Ros2Cdr, ActuatorCommandBytesByHand) {
  Slot<ActuatorCommand> s;
  s.value.value.resize(1);
  s.value.value[0] = 1.5;
  Ros2SampleInfo info{7, 1500000000, "d", "V", nullptr};
  std::vector<std::uint8_t> want = {
      0x00, 0x01, 0x00, 0x00,                          // encapsulation: CDR little-endian
      0x01, 0x00, 0x00, 0x00, 0x00, 0x65, 0xCD, 0x1D,  // stamp: sec 1, nanosec 500000000
      0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // frame_id "" (length 1, NUL), pad to 4
      0x02, 0x00, 0x00, 0x00, 'V', 0x00, 0x00, 0x00,   // unit "V", pad to 4
      0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // value: 1 entry, pad to 8
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F,  // 1.5
      0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // seq
      0x02, 0x00, 0x00, 0x00, 'd', 0x00};              // source "d"
  EXPECT_EQ(encode(MessageType::actuator_command, s, info), want);
}

TEST(Ros2Cdr, EveryTypeMatchesFastCdrByteForByte) {
  std::mt19937_64 rng(7);
  for (const auto& spec : test_topics())
    for (int size : {0, 1, spec.size, kMaxChannels}) {
      if (spec.type == MessageType::task_state && size > kMaxTaskDofs) continue;
      for (int aux : {0, 3}) {
        auto slot = new_slot(spec.type, size, spec.type == MessageType::sensor_frame ? aux : 0);
        fill(spec.type, *slot, rng, 1);
        auto names = default_channel_names(size);
        for (std::int64_t stamp : {std::int64_t{0}, std::int64_t{123456789012}, std::int64_t{-1500000001}}) {
          for (std::string source : {"", "p", "plant_with_a_long_name"}) {
            Ros2SampleInfo info{42, stamp, source, spec.unit, &names};
            SCOPED_TRACE(spec.topic + " size " + std::to_string(size) + " aux " + std::to_string(aux) + " stamp " +
                         std::to_string(stamp) + " source '" + source + "'");
            EXPECT_EQ(encode(spec.type, *slot, info), fast_cdr(spec.type, *slot, info));
          }
        }
      }
    }
}

TEST(Ros2Cdr, DecodeRoundTripsEveryField) {
  std::mt19937_64 rng(11);
  for (const auto& spec : test_topics()) {
    auto slot = new_slot(spec.type, spec.size, spec.aux);
    for (std::uint64_t k = 1; k <= 8; ++k) {  // includes NaN, -inf, -0, denormals
      fill(spec.type, *slot, rng, k);
      auto names = default_channel_names(spec.size);
      Ros2SampleInfo info{k * 1000, -7 + static_cast<std::int64_t>(k) * 999999937, spec.source, spec.unit, &names};
      auto bytes = encode(spec.type, *slot, info);
      auto back = new_slot(spec.type, 1, 1);
      Ros2Decoded d = decode_ros2(spec.type, bytes.data(), bytes.size(), *back);
      EXPECT_EQ(back->seq, info.seq);
      EXPECT_EQ(back->stamp_ns, info.stamp_ns);
      EXPECT_EQ(d.source, spec.source);
      if (spec.type == MessageType::actuator_command) {
        EXPECT_EQ(d.unit, spec.unit);
      }
      if (spec.type == MessageType::joint_state) {
        EXPECT_EQ(d.names, spec.size);
      }
      std::vector<double> a, b;
      field_values(spec.type, *slot, a);
      field_values(spec.type, *back, b);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_TRUE(same(a[i], b[i])) << spec.topic << " " << i;
    }
  }
}

TEST(Ros2Cdr, DecodeRejectsWhatItCannotHold) {
  Slot<JointState> js;
  resize_message(js.value, 2, 0);
  auto names = default_channel_names(2);
  Ros2SampleInfo info{1, 5, "n", "", &names};
  ByteBuffer b;
  encode_ros2(MessageType::joint_state, js, info, b);
  Slot<JointState> out;
  for (std::size_t cut : {std::size_t{0}, std::size_t{3}, std::size_t{10}, b.size() - 1}) {
    SCOPED_TRACE(cut);
    EXPECT_THROW(decode_ros2(MessageType::joint_state, b.data(), cut, out), CdrError);
  }
  std::vector<std::uint8_t> big_endian(b.data(), b.data() + b.size());
  big_endian[1] = 0x00;  // CDR_BE
  try {
    decode_ros2(MessageType::joint_state, big_endian.data(), big_endian.size(), out);
    FAIL() << "big-endian accepted";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("not little-endian plain CDR"), std::string::npos) << e.what();
  }
  // 17 channels: more than a servoflow message holds.
  ByteBuffer m;
  CdrWriter w(m);
  w.encapsulation();
  w.stamp(0);
  w.string("");
  w.string("V");
  std::vector<double> v(17, 1.0);
  w.f64_sequence(v.data(), 17);
  Slot<ActuatorCommand> ac;
  try {
    decode_ros2(MessageType::actuator_command, m.data(), m.size(), ac);
    FAIL() << "17 channels accepted";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("value has 17 entries, at most 16"), std::string::npos) << e.what();
  }
  // A JointState whose velocity is shorter than its position.
  ByteBuffer j;
  CdrWriter jw(j);
  jw.encapsulation();
  jw.stamp(0);
  jw.string("");
  jw.u32(0);
  jw.f64_sequence(v.data(), 2);
  jw.f64_sequence(v.data(), 1);
  try {
    decode_ros2(MessageType::joint_state, j.data(), j.size(), js);
    FAIL() << "ragged JointState accepted";
  } catch (const CdrError& e) {
    EXPECT_NE(std::string(e.what()).find("velocity has 1 entries, the message's other fields 2"), std::string::npos) << e.what();
  }
}

TEST(Ros2Cdr, EncodingDoesNotAllocateOnceGrown) {
  Slot<JointState> js;
  resize_message(js.value, 16, 0);
  auto names = default_channel_names(16);
  Ros2SampleInfo info{1, 5, "plant", "", &names};
  ByteBuffer b;
  encode_ros2(MessageType::joint_state, js, info, b);
  const std::uint8_t* data = b.data();
  std::size_t cap = b.capacity();
  for (int i = 0; i < 100; ++i) {
    b.clear();
    encode_ros2(MessageType::joint_state, js, info, b);
  }
  EXPECT_EQ(b.data(), data);
  EXPECT_EQ(b.capacity(), cap);
}

// The copying encoder gives encode_ros2's bytes for every message, also when a message's sizes,
// source, unit or names change in the middle of a stream.
TEST(Ros2Cdr, CopyingEncoderGivesTheSameBytesAsFieldByField) {
  std::mt19937_64 rng(3);
  for (const auto& spec : test_topics()) {
    Ros2Encoder enc(spec.type);
    std::vector<std::string> names = default_channel_names(spec.size), other = {"shoulder", "elbow", "wrist"};
    auto slot = new_slot(spec.type, spec.size, spec.aux);
    auto shorter = new_slot(spec.type, 1, 1);
    for (std::uint64_t k = 1; k <= 60; ++k) {
      SlotBase& s = (k / 10) % 3 == 1 ? *shorter : *slot;
      fill(spec.type, s, rng, k);
      Ros2SampleInfo info{k * 7, static_cast<std::int64_t>(k) * 333333333 - 2000000000, k > 40 ? "renamed" : spec.source,
                          k > 50 ? "mV" : spec.unit, (k / 5) % 2 ? &other : &names};
      ByteBuffer a, b;
      b.append("pre", 3);  // the copy lands at any offset of a larger buffer (an MCAP chunk)
      encode_ros2(spec.type, s, info, a);
      enc.encode(s, info, b);
      ASSERT_EQ(b.size(), a.size() + 3) << spec.topic << " message " << k;
      EXPECT_EQ(std::memcmp(a.data(), b.data() + 3, a.size()), 0) << spec.topic << " message " << k;
    }
  }
}
