#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "board/frame_parser.hpp"
#include "board/protocol.hpp"

namespace servoflow::board {

// What the board has.
struct BoardCapabilities {
  int channels = 1;                 // H-bridge outputs with an encoder each, 1..16
  int load_cells = 0;               // 0..16
  int baud = 1000000;               // of its UART: CONFIGs whose FEEDBACK stream would not fit are refused
  double max_line_load = 0.8;       // largest fraction of the line a FEEDBACK stream may use
  std::uint32_t firmware_id = 0x00010000;
  std::uint64_t heartbeat_period_us = 1000000;  // unsolicited HEARTBEAT, configured or not
  int max_watchdog_ms = 10000;      // a longer CONFIG watchdog is clamped to this (ACK says so)
  int max_feedback_hz = 10000;      // a faster CONFIG rate is clamped to this (ACK says so)
  std::array<std::uint32_t, kMaxBoardChannels> counts_per_rev{};  // per channel, in the ACK (0 = unknown)
};

// Sensor values at one instant, as the board's counters and ADCs show them.
struct SensorSample {
  std::array<std::int32_t, kMaxBoardChannels> encoder{};
  std::array<std::int32_t, kMaxLoadCells> load_cell{};
};

// Something a board operator (or the emulator's log) wants to know.
struct FirmwareEvent {
  enum class Kind { configured, config_rejected, first_command, command_rejected, watchdog_tripped,
                    watchdog_cleared, overload };
  Kind kind = Kind::configured;
  std::uint64_t time_us = 0;
  std::uint32_t seq = 0;              // last valid COMMAND seq (watchdog) or the offending one
  std::uint64_t last_command_us = 0;  // watchdog: board time of the last valid COMMAND
  std::array<char, 256> text{};
};
const char* event_kind_name(FirmwareEvent::Kind k) noexcept;

// The board side of the protocol, transport- and clock-free: the reference behaviour a firmware
// implements, and what the emulator runs. Time is the board's clock in µs, passed in.
//
//   receive(bytes, now)   parse host bytes: CONFIG (validated; ACK or ERROR), COMMAND (applied, or
//                         rejected with ERROR: wrong channel count, duty out of range, not
//                         configured), PING (HEARTBEAT)
//   update(now)           the watchdog: when no valid COMMAND arrived for watchdog_ms since the last
//                         one (or the CONFIG), every output goes to 0 and kWatchdogTripped is set
//                         until the next valid COMMAND; and the unsolicited HEARTBEAT
//   feedback_due(now) / send_feedback(sample, now)   the FEEDBACK stream (periodic, or one per
//                         valid COMMAND when feedback_hz = 0); send_feedback also checks the
//                         overload limit (outputs 0, kOverload latched until the next CONFIG)
//   pop_frame()           outgoing frames, oldest first (a full queue drops and flags kTxOverflow)
//   next_deadline_us()    when update() or send_feedback() next has something to do
// No allocation, no exceptions.
class BoardFirmware {
 public:
  explicit BoardFirmware(const BoardCapabilities& caps);

  void receive(const std::uint8_t* data, std::size_t size, std::uint64_t now_us) noexcept;
  void update(std::uint64_t now_us) noexcept;
  bool feedback_due(std::uint64_t now_us) const noexcept;
  void send_feedback(const SensorSample& sample, std::uint64_t now_us) noexcept;
  std::uint64_t next_deadline_us() const noexcept;

  bool pop_frame(std::uint8_t* out, std::size_t capacity, std::size_t& size) noexcept;
  // The transport could not send a frame (line saturated): reported in the next FEEDBACK.
  void note_tx_dropped() noexcept { tx_overflow_ = true; ++tx_dropped_; }
  bool pop_event(FirmwareEvent& e) noexcept;

  // Duty each output drives now, in wire units (-10000..10000).
  const std::array<std::int16_t, kMaxBoardChannels>& outputs() const noexcept { return outputs_; }
  bool configured() const noexcept { return configured_; }
  const ConfigMsg& config() const noexcept { return config_; }
  std::uint16_t status() const noexcept;
  HeartbeatMsg counters(std::uint64_t now_us) const noexcept;
  const ParserStats& rx_stats() const noexcept { return parser_.stats(); }
  const BoardCapabilities& capabilities() const noexcept { return caps_; }
  std::uint64_t tx_dropped() const noexcept { return tx_dropped_; }
  std::uint64_t frames_queued() const noexcept { return frames_queued_; }

 private:
  void handle(const FrameView& f, std::uint64_t now_us) noexcept;
  void on_config(const FrameView& f, std::uint64_t now_us) noexcept;
  void on_command(const FrameView& f, std::uint64_t now_us) noexcept;
  void reject_command(const ErrorMsg& e, std::uint32_t seq, std::uint64_t now_us) noexcept;
  template <class Msg> void queue(const Msg& m) noexcept;
  void event(FirmwareEvent::Kind k, std::uint64_t now_us, std::uint32_t seq, const char* text) noexcept;
  void zero_outputs() noexcept { outputs_.fill(0); }

  static constexpr std::size_t kTxFrames = 64;
  static constexpr std::size_t kEvents = 32;

  BoardCapabilities caps_;
  FrameParser parser_;
  ConfigMsg config_;
  bool configured_ = false;
  bool tripped_ = false;
  bool overload_ = false;
  bool command_rejected_ = false;
  bool tx_overflow_ = false;
  bool got_command_ = false;
  bool sync_feedback_pending_ = false;
  std::array<std::int16_t, kMaxBoardChannels> outputs_{};
  std::uint32_t last_seq_ = 0;
  std::uint64_t last_command_us_ = 0;
  std::uint64_t next_feedback_us_ = 0;
  std::uint64_t next_heartbeat_us_ = 0;
  std::uint16_t feedback_counter_ = 0;
  std::uint32_t watchdog_trips_ = 0;
  std::uint32_t commands_rejected_ = 0;
  std::uint64_t tx_dropped_ = 0;
  std::uint64_t frames_queued_ = 0;
  ParserStats rx_at_last_feedback_;

  std::array<std::array<std::uint8_t, kMaxFrameSize>, kTxFrames> tx_{};
  std::array<std::size_t, kTxFrames> tx_size_{};
  std::size_t tx_head_ = 0, tx_count_ = 0;
  std::array<FirmwareEvent, kEvents> events_{};
  std::size_t ev_head_ = 0, ev_count_ = 0;
};

}  // namespace servoflow::board
