#include "board/protocol.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "board/crc16.hpp"

namespace servoflow::board {
namespace {

// Little-endian field writer over a payload buffer whose size was checked by the caller.
class Writer {
 public:
  explicit Writer(std::uint8_t* p) : p_(p) {}
  void u8(std::uint8_t v) { *p_++ = v; }
  void u16(std::uint16_t v) {
    u8(static_cast<std::uint8_t>(v));
    u8(static_cast<std::uint8_t>(v >> 8));
  }
  void u32(std::uint32_t v) {
    u16(static_cast<std::uint16_t>(v));
    u16(static_cast<std::uint16_t>(v >> 16));
  }
  void u64(std::uint64_t v) {
    u32(static_cast<std::uint32_t>(v));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    u32(bits);
  }
  void bytes(const void* src, std::size_t n) {
    std::memcpy(p_, src, n);
    p_ += n;
  }

 private:
  std::uint8_t* p_;
};

class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t u8() { return *p_++; }
  std::uint16_t u16() {
    std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | (static_cast<std::uint16_t>(u8()) << 8));
  }
  std::uint32_t u32() {
    std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16);
  }
  std::uint64_t u64() {
    std::uint64_t lo = u32();
    return lo | (static_cast<std::uint64_t>(u32()) << 32);
  }
  std::int16_t i16() { return static_cast<std::int16_t>(u16()); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }
  float f32() {
    std::uint32_t bits = u32();
    float v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  const std::uint8_t* here() const { return p_; }

 private:
  const std::uint8_t* p_;
};

// Writes header and CRC around a payload already written at out + kHeaderSize.
std::size_t finish_frame(std::uint8_t* out, MsgType type, std::size_t payload) {
  out[0] = kSync0;
  out[1] = kSync1;
  out[2] = static_cast<std::uint8_t>(payload);
  out[3] = static_cast<std::uint8_t>(~payload);
  out[4] = static_cast<std::uint8_t>(type);
  const std::uint16_t crc = crc16_ccitt_false(out + 2, 3 + payload);
  out[kHeaderSize + payload] = static_cast<std::uint8_t>(crc);
  out[kHeaderSize + payload + 1] = static_cast<std::uint8_t>(crc >> 8);
  return payload + kFrameOverhead;
}

bool fits(std::size_t payload, std::size_t capacity) { return payload <= kMaxPayload && payload + kFrameOverhead <= capacity; }

DecodeStatus check(const FrameView& f, MsgType type, std::size_t min_size) {
  if (f.type != static_cast<std::uint8_t>(type)) return DecodeStatus::wrong_type;
  if (f.size < min_size || f.payload == nullptr) return DecodeStatus::bad_length;
  return DecodeStatus::ok;
}

bool duty_ok(std::int16_t d) { return d >= -kDutyFullScale && d <= kDutyFullScale; }

}  // namespace

const char* msg_type_name(std::uint8_t type) noexcept {
  switch (static_cast<MsgType>(type)) {
    case MsgType::config: return "CONFIG";
    case MsgType::command: return "COMMAND";
    case MsgType::ping: return "PING";
    case MsgType::config_ack: return "CONFIG_ACK";
    case MsgType::feedback: return "FEEDBACK";
    case MsgType::heartbeat: return "HEARTBEAT";
    case MsgType::error: return "ERROR";
  }
  return "unknown";
}

const char* error_code_name(std::uint8_t code) noexcept {
  switch (static_cast<ErrorCode>(code)) {
    case ErrorCode::bad_version: return "bad_version";
    case ErrorCode::bad_config: return "bad_config";
    case ErrorCode::not_configured: return "not_configured";
    case ErrorCode::bad_channel_count: return "bad_channel_count";
    case ErrorCode::duty_out_of_range: return "duty_out_of_range";
    case ErrorCode::bad_length: return "bad_length";
    case ErrorCode::unknown_type: return "unknown_type";
    case ErrorCode::link_budget: return "link_budget";
  }
  return "unknown";
}

const char* decode_status_name(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::wrong_type: return "wrong type";
    case DecodeStatus::bad_length: return "wrong payload length";
    case DecodeStatus::bad_field: return "field out of range";
  }
  return "?";
}

std::int16_t duty_to_wire(double fraction) noexcept {
  if (std::isnan(fraction)) return 0;
  const double scaled = std::round(fraction * kDutyFullScale);
  if (scaled >= kDutyFullScale) return kDutyFullScale;
  if (scaled <= -kDutyFullScale) return -kDutyFullScale;
  return static_cast<std::int16_t>(scaled);
}

// --- CONFIG -----------------------------------------------------------------------------------

std::size_t encode(const ConfigMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  if (m.load_cells > kMaxLoadCells || m.channels > kMaxBoardChannels) return 0;
  const std::size_t n = config_payload_size(m.load_cells);
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u8(m.version);
  w.u8(m.channels);
  w.u8(m.load_cells);
  w.u8(0);
  w.u16(m.feedback_hz);
  w.u16(m.watchdog_ms);
  w.f32(m.overload);
  w.u32(m.config_id);
  for (int i = 0; i < m.load_cells; ++i) {
    w.i32(m.load_cell_offset[static_cast<std::size_t>(i)]);
    w.f32(m.load_cell_scale[static_cast<std::size_t>(i)]);
  }
  return finish_frame(out, MsgType::config, n);
}

DecodeStatus decode(const FrameView& f, ConfigMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::config, 16); s != DecodeStatus::ok) return s;
  Reader r(f.payload);
  ConfigMsg c;
  c.version = r.u8();
  c.channels = r.u8();
  c.load_cells = r.u8();
  r.u8();
  c.feedback_hz = r.u16();
  c.watchdog_ms = r.u16();
  c.overload = r.f32();
  c.config_id = r.u32();
  // Counts above the protocol's maxima cannot be encoded either; the board checks its own limits.
  if (c.load_cells > kMaxLoadCells || c.channels > kMaxBoardChannels) return DecodeStatus::bad_field;
  if (f.size != config_payload_size(c.load_cells)) return DecodeStatus::bad_length;
  for (int i = 0; i < c.load_cells; ++i) {
    c.load_cell_offset[static_cast<std::size_t>(i)] = r.i32();
    c.load_cell_scale[static_cast<std::size_t>(i)] = r.f32();
  }
  m = c;  // range checks of the values (channels, rates) are the board's: it answers with ERROR
  return DecodeStatus::ok;
}

// --- CONFIG_ACK -------------------------------------------------------------------------------

std::size_t encode(const ConfigAckMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  if (m.board_channels > kMaxBoardChannels || m.version < kMinProtocolVersion) return 0;
  const std::size_t n = config_ack_payload_size(m.version, m.board_channels);
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u8(m.version);
  w.u8(m.board_channels);
  w.u8(m.board_load_cells);
  w.u8(0);
  w.u32(m.config_id);
  w.u16(m.feedback_hz);
  w.u16(m.watchdog_ms);
  w.u32(m.firmware_id);
  if (m.version >= 2)
    for (int i = 0; i < m.board_channels; ++i) w.u32(m.counts_per_rev[static_cast<std::size_t>(i)]);
  return finish_frame(out, MsgType::config_ack, n);
}

DecodeStatus decode(const FrameView& f, ConfigAckMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::config_ack, config_ack_payload_size()); s != DecodeStatus::ok) return s;
  const std::uint8_t version = f.payload[0], channels = f.payload[1];
  // A board answers in the layout of the CONFIG's version, so never above the host's own.
  if (version < kMinProtocolVersion || version > kProtocolVersion || channels > kMaxBoardChannels)
    return DecodeStatus::bad_field;
  if (f.size != config_ack_payload_size(version, channels)) return DecodeStatus::bad_length;
  Reader r(f.payload);
  ConfigAckMsg a;
  a.version = r.u8();
  a.board_channels = r.u8();
  a.board_load_cells = r.u8();
  r.u8();
  a.config_id = r.u32();
  a.feedback_hz = r.u16();
  a.watchdog_ms = r.u16();
  a.firmware_id = r.u32();
  if (a.version >= 2)
    for (int i = 0; i < a.board_channels; ++i) a.counts_per_rev[static_cast<std::size_t>(i)] = r.u32();
  m = a;
  return DecodeStatus::ok;
}

// --- COMMAND ----------------------------------------------------------------------------------

std::size_t encode(const CommandMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  if (m.channels > kMaxBoardChannels) return 0;
  const std::size_t n = command_payload_size(m.channels);
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u32(m.seq);
  w.u8(m.channels);
  for (int i = 0; i < m.channels; ++i) w.i16(m.duty[static_cast<std::size_t>(i)]);
  return finish_frame(out, MsgType::command, n);
}

DecodeStatus decode(const FrameView& f, CommandMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::command, 5); s != DecodeStatus::ok) return s;
  Reader r(f.payload);
  CommandMsg c;
  c.seq = r.u32();
  c.channels = r.u8();
  if (c.channels > kMaxBoardChannels) return DecodeStatus::bad_field;
  if (f.size != command_payload_size(c.channels)) return DecodeStatus::bad_length;
  for (int i = 0; i < c.channels; ++i) c.duty[static_cast<std::size_t>(i)] = r.i16();
  m = c;  // duty range is checked by the board (ERROR duty_out_of_range names the channel)
  return DecodeStatus::ok;
}

// --- FEEDBACK ---------------------------------------------------------------------------------

std::size_t encode(const FeedbackMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  if (m.channels > kMaxBoardChannels || m.load_cells > kMaxLoadCells) return 0;
  const std::size_t n = feedback_payload_size(m.channels, m.load_cells);
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u64(m.time_us);
  w.u32(m.last_command_seq);
  w.u16(m.status);
  w.u8(m.channels);
  w.u8(m.load_cells);
  w.u16(m.counter);
  for (int i = 0; i < m.channels; ++i) w.i32(m.encoder[static_cast<std::size_t>(i)]);
  for (int i = 0; i < m.channels; ++i) w.i16(m.applied[static_cast<std::size_t>(i)]);
  for (int i = 0; i < m.load_cells; ++i) w.i32(m.load_cell[static_cast<std::size_t>(i)]);
  return finish_frame(out, MsgType::feedback, n);
}

DecodeStatus decode(const FrameView& f, FeedbackMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::feedback, 18); s != DecodeStatus::ok) return s;
  Reader r(f.payload);
  FeedbackMsg b;
  b.time_us = r.u64();
  b.last_command_seq = r.u32();
  b.status = r.u16();
  b.channels = r.u8();
  b.load_cells = r.u8();
  b.counter = r.u16();
  if (b.channels > kMaxBoardChannels || b.load_cells > kMaxLoadCells) return DecodeStatus::bad_field;
  if (f.size != feedback_payload_size(b.channels, b.load_cells)) return DecodeStatus::bad_length;
  for (int i = 0; i < b.channels; ++i) b.encoder[static_cast<std::size_t>(i)] = r.i32();
  for (int i = 0; i < b.channels; ++i) {
    b.applied[static_cast<std::size_t>(i)] = r.i16();
    if (!duty_ok(b.applied[static_cast<std::size_t>(i)])) return DecodeStatus::bad_field;
  }
  for (int i = 0; i < b.load_cells; ++i) b.load_cell[static_cast<std::size_t>(i)] = r.i32();
  m = b;
  return DecodeStatus::ok;
}

// --- PING / HEARTBEAT -------------------------------------------------------------------------

std::size_t encode(const PingMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  const std::size_t n = ping_payload_size();
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u32(m.token);
  return finish_frame(out, MsgType::ping, n);
}

DecodeStatus decode(const FrameView& f, PingMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::ping, ping_payload_size()); s != DecodeStatus::ok) return s;
  if (f.size != ping_payload_size()) return DecodeStatus::bad_length;
  Reader r(f.payload);
  m.token = r.u32();
  return DecodeStatus::ok;
}

std::size_t encode(const HeartbeatMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  const std::size_t n = heartbeat_payload_size();
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u32(m.token);
  w.u64(m.time_us);
  w.u16(m.status);
  w.u16(0);
  w.u32(m.rx_frames);
  w.u32(m.rx_crc_errors);
  w.u32(m.rx_header_errors);
  w.u32(m.rx_discarded_bytes);
  w.u32(m.watchdog_trips);
  w.u32(m.commands_rejected);
  return finish_frame(out, MsgType::heartbeat, n);
}

DecodeStatus decode(const FrameView& f, HeartbeatMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::heartbeat, heartbeat_payload_size()); s != DecodeStatus::ok) return s;
  if (f.size != heartbeat_payload_size()) return DecodeStatus::bad_length;
  Reader r(f.payload);
  HeartbeatMsg h;
  h.token = r.u32();
  h.time_us = r.u64();
  h.status = r.u16();
  r.u16();
  h.rx_frames = r.u32();
  h.rx_crc_errors = r.u32();
  h.rx_header_errors = r.u32();
  h.rx_discarded_bytes = r.u32();
  h.watchdog_trips = r.u32();
  h.commands_rejected = r.u32();
  m = h;
  return DecodeStatus::ok;
}

// --- ERROR ------------------------------------------------------------------------------------

std::size_t encode(const ErrorMsg& m, std::uint8_t* out, std::size_t capacity) noexcept {
  if (m.text_size > kMaxErrorText) return 0;
  const std::size_t n = 8 + m.text_size;
  if (!fits(n, capacity)) return 0;
  Writer w(out + kHeaderSize);
  w.u8(m.code);
  w.u8(m.about_type);
  w.u16(0);
  w.u32(m.detail);
  w.bytes(m.text.data(), m.text_size);
  return finish_frame(out, MsgType::error, n);
}

DecodeStatus decode(const FrameView& f, ErrorMsg& m) noexcept {
  if (DecodeStatus s = check(f, MsgType::error, 8); s != DecodeStatus::ok) return s;
  if (f.size > 8 + kMaxErrorText) return DecodeStatus::bad_length;
  Reader r(f.payload);
  ErrorMsg e;
  e.code = r.u8();
  e.about_type = r.u8();
  r.u16();
  e.detail = r.u32();
  e.text_size = static_cast<std::uint8_t>(f.size - 8);
  for (std::size_t i = 0; i < e.text_size; ++i) {
    const char c = static_cast<char>(r.u8());
    e.text[i] = (c >= 0x20 && c < 0x7F) ? c : '?';  // printable ASCII only: it ends up in logs
  }
  e.text[e.text_size] = '\0';
  m = e;
  return DecodeStatus::ok;
}

ErrorMsg make_error(ErrorCode code, std::uint8_t about_type, std::uint32_t detail, const char* format, ...) noexcept {
  ErrorMsg e;
  e.code = static_cast<std::uint8_t>(code);
  e.about_type = about_type;
  e.detail = detail;
  va_list args;
  va_start(args, format);
  int n = std::vsnprintf(e.text.data(), e.text.size(), format, args);
  va_end(args);
  e.text_size = static_cast<std::uint8_t>(n < 0 ? 0 : (static_cast<std::size_t>(n) > kMaxErrorText ? kMaxErrorText : n));
  return e;
}

}  // namespace servoflow::board
