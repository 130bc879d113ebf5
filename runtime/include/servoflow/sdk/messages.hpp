#pragma once
// The message types a block sees on its ports. They mirror runtime/idl/servoflow_msgs.idl
// field for field; the runtime converts them to and from the DDS types, so block code never
// includes DDS headers. Vectors have a fixed maximum size and live inline: copying or resizing
// them within that size never allocates.
//
// SERVOFLOW_MESSAGE_TYPES is the one list of types: the runtime's per-type code (slots, copies,
// finiteness checks, recording, observers, DDS writers and readers) is written once over it and
// over each type's for_each_field. Adding a type: its struct here with for_each_field, one entry
// in the list, its IDL, its DDS conversion (to_wire/from_wire in runtime/src/transport.cpp) and
// its ROS 2 schema and CDR field order for recordings (runtime/src/ros2_cdr.cpp).

#include <Eigen/Core>
#include <cstdint>
#include <stdexcept>
#include <type_traits>

namespace servoflow {

constexpr int kMaxChannels = 16;  // per port; matches the IDL's sequence bounds
constexpr int kMaxTaskDofs = 6;   // x, y, z, psi, theta, phi

using ChannelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxChannels, 1>;
using CountVector = Eigen::Matrix<std::int32_t, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxChannels, 1>;
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxTaskDofs, 1>;

// How long a field is: the port's channel count, or its auxiliary size (SensorFrame's load cells).
enum class FieldSize { channels, aux };

// Joint space: one entry per joint, drum or motor.
struct JointState {
  ChannelVector position;
  ChannelVector velocity;
  ChannelVector acceleration;
  ChannelVector effort;

  static constexpr bool kHasAux = false;
  // f(name, vector, size) for every field, in wire order; M is JointState or const JointState.
  template <class M, class F> static void fields(M& m, F&& f) {
    f("position", m.position, FieldSize::channels);
    f("velocity", m.velocity, FieldSize::channels);
    f("acceleration", m.acceleration, FieldSize::channels);
    f("effort", m.effort, FieldSize::channels);
  }
};

// Task space: pose (x, y, z, psi, theta, phi) and its first and second time derivatives.
struct TaskState {
  TaskVector pose;
  TaskVector twist;
  TaskVector acceleration;

  static constexpr bool kHasAux = false;
  template <class M, class F> static void fields(M& m, F&& f) {
    f("pose", m.pose, FieldSize::channels);
    f("twist", m.twist, FieldSize::channels);
    f("acceleration", m.acceleration, FieldSize::channels);
  }
};

// Per-channel actuator values; the unit (V, %, N*m, ...) is the port's declared unit.
struct ActuatorCommand {
  ChannelVector value;

  static constexpr bool kHasAux = false;
  template <class M, class F> static void fields(M& m, F&& f) { f("value", m.value, FieldSize::channels); }
};

// Raw sensor readings as a board reports them.
struct SensorFrame {
  CountVector encoder_counts;
  ChannelVector load_cells;

  static constexpr bool kHasAux = true;
  template <class M, class F> static void fields(M& m, F&& f) {
    f("encoder_counts", m.encoder_counts, FieldSize::channels);
    f("load_cells", m.load_cells, FieldSize::aux);
  }
};

// Every message type, once: X(C++ type, MessageType enumerator).
#define SERVOFLOW_MESSAGE_TYPES(X)     \
  X(JointState, joint_state)           \
  X(TaskState, task_state)             \
  X(ActuatorCommand, actuator_command) \
  X(SensorFrame, sensor_frame)

enum class MessageType {
#define SERVOFLOW_MESSAGE_ENUMERATOR_(T, e) e,
  SERVOFLOW_MESSAGE_TYPES(SERVOFLOW_MESSAGE_ENUMERATOR_)
#undef SERVOFLOW_MESSAGE_ENUMERATOR_
};

// Every enumerator, in list order (for loops over the types).
constexpr MessageType kMessageTypes[] = {
#define SERVOFLOW_MESSAGE_ENUMERATOR_(T, e) MessageType::e,
    SERVOFLOW_MESSAGE_TYPES(SERVOFLOW_MESSAGE_ENUMERATOR_)
#undef SERVOFLOW_MESSAGE_ENUMERATOR_
};

template <class T> struct MessageTraits;
#define SERVOFLOW_MESSAGE_TRAITS_(T, e)                           \
  template <> struct MessageTraits<T> {                           \
    static constexpr MessageType type = MessageType::e;           \
    static constexpr const char* name = #T;                       \
    static constexpr bool has_aux = T::kHasAux;                   \
  };
SERVOFLOW_MESSAGE_TYPES(SERVOFLOW_MESSAGE_TRAITS_)
#undef SERVOFLOW_MESSAGE_TRAITS_

// Every field of a message (const or not): f(name, vector, FieldSize).
template <class M, class F> void for_each_field(M& m, F&& f) {
  std::remove_const_t<M>::fields(m, f);
}

template <class T> struct MessageTag {
  using type = T;
};

// Calls f(MessageTag<T>{}) with the C++ type of `t`; returns what f returns.
template <class F> decltype(auto) visit_message_type(MessageType t, F&& f) {
  switch (t) {
#define SERVOFLOW_MESSAGE_CASE_(T, e) \
  case MessageType::e: return f(MessageTag<T>{});
    SERVOFLOW_MESSAGE_TYPES(SERVOFLOW_MESSAGE_CASE_)
#undef SERVOFLOW_MESSAGE_CASE_
  }
  throw std::invalid_argument("not a servoflow message type");
}

inline const char* message_type_name(MessageType t) {
  return visit_message_type(t, [](auto tag) { return MessageTraits<typename decltype(tag)::type>::name; });
}

// Whether messages of type t have an auxiliary-sized field (SensorFrame's load cells).
inline bool message_has_aux(MessageType t) {
  return visit_message_type(t, [](auto tag) { return MessageTraits<typename decltype(tag)::type>::has_aux; });
}

// Sizes every vector of a message to the port's channel count (auxiliary fields to aux) and
// zeroes it. Never allocates (the vectors are fixed-capacity).
template <class M> void resize_message(M& m, int channels, int aux) {
  for_each_field(m, [&](const char*, auto& v, FieldSize s) { v.setZero(s == FieldSize::aux ? aux : channels); });
}

}  // namespace servoflow
