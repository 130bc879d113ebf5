#pragma once
// The board protocol's messages and their wire encoding (docs/board-protocol.md is the spec; this
// file is its reference implementation).
//
// Frame: A5 5A LEN ~LEN TYPE PAYLOAD[LEN] CRC16(LE), CRC-16/CCITT-FALSE over LEN..PAYLOAD.
// All multi-byte fields little-endian; floats IEEE-754 binary32. Every message has a fixed layout
// given its channel and load-cell counts, so every length is checked exactly.
//
// encode(msg, out, capacity) writes one complete frame and returns its size, or 0 when the
// message is invalid (counts above the maxima, text too long) or does not fit. decode(frame, msg)
// checks type, exact length and field ranges. Neither allocates nor throws.

#include <array>
#include <cstddef>
#include <cstdint>

namespace servoflow::board {

constexpr std::uint8_t kSync0 = 0xA5;
constexpr std::uint8_t kSync1 = 0x5A;
constexpr std::size_t kHeaderSize = 5;    // sync0 sync1 len ~len type
constexpr std::size_t kCrcSize = 2;
constexpr std::size_t kFrameOverhead = kHeaderSize + kCrcSize;
constexpr std::size_t kMaxPayload = 240;  // a larger LEN is rejected before any payload is read
constexpr std::size_t kMaxFrameSize = kMaxPayload + kFrameOverhead;
// Version 2 adds the encoder resolution of every channel to CONFIG_ACK. A version-2 board accepts
// version-1 CONFIGs and answers them in the version-1 layout; a host falls back to version 1 when
// a board refuses version 2 (bad_version).
constexpr std::uint8_t kProtocolVersion = 2;
constexpr std::uint8_t kMinProtocolVersion = 1;
constexpr int kMaxBoardChannels = 16;
constexpr int kMaxLoadCells = 16;
constexpr int kDutyFullScale = 10000;     // duty unit: 1/10000 of full PWM (0.01 %)
constexpr std::size_t kMaxErrorText = 64;
constexpr int kBitsPerByte = 10;          // 8N1: start + 8 data + stop

enum class MsgType : std::uint8_t {
  config = 0x01,      // host -> board
  command = 0x02,
  ping = 0x03,
  config_ack = 0x81,  // board -> host
  feedback = 0x82,
  heartbeat = 0x83,
  error = 0x84,
};
const char* msg_type_name(std::uint8_t type) noexcept;

// FEEDBACK / HEARTBEAT status flags.
namespace status {
constexpr std::uint16_t kConfigured = 1u << 0;       // a CONFIG was accepted
constexpr std::uint16_t kWatchdogTripped = 1u << 1;  // outputs zero: no valid COMMAND within the timeout
constexpr std::uint16_t kOverload = 1u << 2;         // outputs zero: a load cell exceeded the limit (latched)
constexpr std::uint16_t kCommandRejected = 1u << 3;  // the last COMMAND was rejected (an ERROR says why)
constexpr std::uint16_t kRxErrors = 1u << 4;         // bytes or frames discarded since the last FEEDBACK
constexpr std::uint16_t kTxOverflow = 1u << 5;       // outgoing frames dropped since the last FEEDBACK
}  // namespace status

enum class ErrorCode : std::uint8_t {
  bad_version = 1,
  bad_config = 2,
  not_configured = 3,
  bad_channel_count = 4,
  duty_out_of_range = 5,
  bad_length = 6,
  unknown_type = 7,
  link_budget = 8,
};
const char* error_code_name(std::uint8_t code) noexcept;

// A complete, CRC-checked frame inside a parser's buffer (valid until the parser is used again).
struct FrameView {
  std::uint8_t type = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;  // payload bytes
};

struct ConfigMsg {
  std::uint8_t version = kProtocolVersion;
  std::uint8_t channels = 1;      // 1..16
  std::uint8_t load_cells = 0;    // 0..16
  std::uint16_t feedback_hz = 1000;  // 0 = one FEEDBACK in reply to each valid COMMAND
  std::uint16_t watchdog_ms = 50;    // 1..10000
  float overload = 0.0f;          // load-cell limit in calibrated units; 0 = off
  std::uint32_t config_id = 0;    // echoed by CONFIG_ACK
  std::array<std::int32_t, kMaxLoadCells> load_cell_offset{};  // raw counts at zero load
  std::array<float, kMaxLoadCells> load_cell_scale{};          // calibrated units per count
};

struct ConfigAckMsg {
  std::uint8_t version = kProtocolVersion;  // the layout: 1 = no resolutions, 2 = with them
  std::uint8_t board_channels = 0;    // what the board has
  std::uint8_t board_load_cells = 0;
  std::uint32_t config_id = 0;
  std::uint16_t feedback_hz = 0;      // as applied
  std::uint16_t watchdog_ms = 0;
  std::uint32_t firmware_id = 0;
  // Version 2: quadrature counts per revolution of each of the board's channels (0 = unknown).
  std::array<std::uint32_t, kMaxBoardChannels> counts_per_rev{};
};

struct CommandMsg {
  std::uint32_t seq = 0;
  std::uint8_t channels = 0;
  std::array<std::int16_t, kMaxBoardChannels> duty{};  // -10000..10000
};

struct FeedbackMsg {
  std::uint64_t time_us = 0;           // board clock since power-up
  std::uint32_t last_command_seq = 0;  // seq of the last valid COMMAND (0 = none since CONFIG)
  std::uint16_t status = 0;
  std::uint8_t channels = 0;
  std::uint8_t load_cells = 0;
  std::uint16_t counter = 0;           // +1 per FEEDBACK sent (wraps): gaps = lost frames
  std::array<std::int32_t, kMaxBoardChannels> encoder{};
  std::array<std::int16_t, kMaxBoardChannels> applied{};  // duty driven now (0 after a trip)
  std::array<std::int32_t, kMaxLoadCells> load_cell{};    // raw ADC counts
};

struct PingMsg {
  std::uint32_t token = 0;
};

struct HeartbeatMsg {
  std::uint32_t token = 0;  // the PING's, 0 when unsolicited
  std::uint64_t time_us = 0;
  std::uint16_t status = 0;
  std::uint32_t rx_frames = 0;
  std::uint32_t rx_crc_errors = 0;
  std::uint32_t rx_header_errors = 0;
  std::uint32_t rx_discarded_bytes = 0;
  std::uint32_t watchdog_trips = 0;
  std::uint32_t commands_rejected = 0;
};

struct ErrorMsg {
  std::uint8_t code = 0;
  std::uint8_t about_type = 0;  // type of the offending frame, 0 if none
  std::uint32_t detail = 0;     // e.g. the rejected COMMAND's seq
  std::uint8_t text_size = 0;
  std::array<char, kMaxErrorText + 1> text{};  // NUL-terminated copy of the ASCII text
};

// Payload sizes (the frame adds kFrameOverhead).
constexpr std::size_t config_payload_size(int load_cells) { return 16 + 8 * static_cast<std::size_t>(load_cells); }
constexpr std::size_t config_ack_payload_size(int version = 1, int board_channels = 0) {
  return version >= 2 ? 16 + 4 * static_cast<std::size_t>(board_channels) : 16;
}
constexpr std::size_t command_payload_size(int channels) { return 5 + 2 * static_cast<std::size_t>(channels); }
constexpr std::size_t feedback_payload_size(int channels, int load_cells) {
  return 18 + 6 * static_cast<std::size_t>(channels) + 4 * static_cast<std::size_t>(load_cells);
}
constexpr std::size_t ping_payload_size() { return 4; }
constexpr std::size_t heartbeat_payload_size() { return 40; }
static_assert(feedback_payload_size(kMaxBoardChannels, kMaxLoadCells) <= kMaxPayload);
static_assert(config_payload_size(kMaxLoadCells) <= kMaxPayload);

std::size_t encode(const ConfigMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encode(const ConfigAckMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encode(const CommandMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encode(const FeedbackMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encode(const PingMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encode(const HeartbeatMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;
std::size_t encode(const ErrorMsg& m, std::uint8_t* out, std::size_t capacity) noexcept;

enum class DecodeStatus { ok, wrong_type, bad_length, bad_field };
const char* decode_status_name(DecodeStatus s) noexcept;

DecodeStatus decode(const FrameView& f, ConfigMsg& m) noexcept;
DecodeStatus decode(const FrameView& f, ConfigAckMsg& m) noexcept;
DecodeStatus decode(const FrameView& f, CommandMsg& m) noexcept;
DecodeStatus decode(const FrameView& f, FeedbackMsg& m) noexcept;
DecodeStatus decode(const FrameView& f, PingMsg& m) noexcept;
DecodeStatus decode(const FrameView& f, HeartbeatMsg& m) noexcept;
DecodeStatus decode(const FrameView& f, ErrorMsg& m) noexcept;

// An ERROR with printf-style text (truncated to kMaxErrorText).
ErrorMsg make_error(ErrorCode code, std::uint8_t about_type, std::uint32_t detail, const char* format, ...) noexcept
    __attribute__((format(printf, 4, 5)));

// Fraction of a line's capacity that a periodic stream of `frame_size`-byte frames at `rate_hz`
// uses at `baud` with 8N1 framing (1.0 = saturated).
constexpr double line_load(double rate_hz, std::size_t frame_size, int baud) {
  return baud > 0 ? rate_hz * static_cast<double>(frame_size) * kBitsPerByte / baud : 1e300;
}
// Time one frame of `size` bytes occupies the line, in µs.
constexpr double wire_time_us(std::size_t size, int baud) {
  return baud > 0 ? 1e6 * static_cast<double>(size) * kBitsPerByte / baud : 0.0;
}

// Duty as a fraction of full PWM (-1..1) <-> wire units, rounded to nearest. Values outside
// [-1, 1] saturate; NaN gives 0.
std::int16_t duty_to_wire(double fraction) noexcept;
constexpr double duty_from_wire(std::int16_t duty) { return static_cast<double>(duty) / kDutyFullScale; }

}  // namespace servoflow::board
