#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "board/board_clock.hpp"
#include "board/frame_parser.hpp"
#include "board/protocol.hpp"
#include "board/serial_port.hpp"

namespace servoflow::board {

// Host-side counters beyond the parser's.
struct ClientStats {
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_bytes = 0;
  std::uint64_t tx_dropped = 0;       // frames not sent: the output buffer was full (line stalled)
  std::uint64_t configs_sent = 0;
  std::uint64_t feedback = 0;         // FEEDBACK frames accepted
  std::uint64_t feedback_lost = 0;    // gaps in the board's FEEDBACK counter
  std::uint64_t heartbeats = 0;
  std::uint64_t board_errors = 0;     // ERROR frames received
  std::uint64_t decode_errors = 0;    // CRC-valid frames with a wrong length or field
  std::uint64_t ignored = 0;          // frames of unknown type, or stale (before our CONFIG_ACK)
  std::uint64_t max_board_gap_us = 0; // longest board-clock interval between consecutive FEEDBACKs
  std::int64_t max_arrival_gap_ns = 0;  // longest host-clock interval between FEEDBACK arrivals
  std::uint64_t watchdog_trips = 0;   // FEEDBACKs that newly showed WATCHDOG_TRIPPED
  std::uint64_t version_fallbacks = 0;  // CONFIGs resent as protocol 1 after a bad_version
};

// The host's end of one board connection: a SerialPort, a FrameParser, the configuration
// handshake, COMMAND sending with sequence numbers, and the latest FEEDBACK and HEARTBEAT.
//
// poll(now_ns) reads everything the line has (never blocking; at most 128 kB, more than a pty or
// a UART driver buffers, so a backlog is drained in one call), handles the frames and pushes out
// whatever the output buffer still holds; call it every control step. FEEDBACK ages are judged
// on the board's clock (BoardClock), so frames drained from a backlog look as old as they are. Times are the caller's
// monotonic clock in ns (monotonic_ns() in production; any clock in tests). configure() is the
// one blocking call, for activation: it sends CONFIG (again every 100 ms until answered) and
// waits for the matching CONFIG_ACK and the first FEEDBACK (not in reply mode, rate 0), or throws std::runtime_error saying
// what was (not) heard. Only open() and configure() allocate or throw.
class BoardClient {
 public:
  enum class State { closed, configuring, refused, running, disconnected };

  BoardClient(std::string device, int baud);

  void open();
  void close() noexcept;
  const std::string& device() const noexcept { return device_; }
  int baud() const noexcept { return baud_; }
  State state() const noexcept { return state_; }

  void begin_configure(const ConfigMsg& config, std::int64_t now_ns) noexcept;
  void configure(const ConfigMsg& config, double timeout_s);
  void poll(std::int64_t now_ns) noexcept;
  // Waits up to timeout_ms for input from the board (tools and tests; never in a control step).
  bool wait_readable(int timeout_ms) noexcept { return port_.wait_readable(timeout_ms); }

  // Sends duty[0..n) (wire units) with the next sequence number. false when not running or when
  // the output buffer is full (counted in tx_dropped).
  bool send_command(const std::int16_t* duty, int n, std::int64_t now_ns) noexcept;
  bool send_ping(std::uint32_t token) noexcept;
  std::uint32_t last_command_seq() const noexcept { return seq_; }
  std::int64_t last_command_ns() const noexcept { return last_command_ns_; }

  bool has_feedback() const noexcept { return stats_.feedback > 0; }
  const FeedbackMsg& feedback() const noexcept { return feedback_; }
  std::int64_t feedback_ns() const noexcept { return feedback_ns_; }  // when the latest arrived
  // How long ago (at now_ns) the board sampled a FEEDBACK stamped board_us, by the board's clock
  // mapped to ours; of the latest FEEDBACK when board_us is omitted. Meaningful once has_feedback().
  std::int64_t feedback_age_ns(std::int64_t now_ns) const noexcept { return clock_.age_ns(feedback_.time_us, now_ns); }
  std::int64_t age_ns(std::uint64_t board_us, std::int64_t now_ns) const noexcept { return clock_.age_ns(board_us, now_ns); }
  const BoardClock& clock() const noexcept { return clock_; }
  bool has_heartbeat() const noexcept { return stats_.heartbeats > 0; }
  const HeartbeatMsg& heartbeat() const noexcept { return heartbeat_; }
  const ConfigAckMsg& ack() const noexcept { return ack_; }
  const ConfigMsg& config() const noexcept { return config_; }
  bool has_error() const noexcept { return stats_.board_errors > 0; }
  const ErrorMsg& last_error() const noexcept { return error_; }

  // Why the state is `disconnected` (or the last I/O error), e.g. "read: Input/output error".
  const char* io_error() const noexcept { return io_error_.data(); }
  const ParserStats& rx_stats() const noexcept { return parser_.stats(); }
  const ClientStats& stats() const noexcept { return stats_; }
  // One line for logs: rx frames, CRC/header errors, discarded bytes, lost feedback, tx drops.
  std::string summary() const;

  static std::int64_t monotonic_ns() noexcept;

 private:
  void handle(const FrameView& f, std::int64_t now_ns) noexcept;
  bool send_frame(const std::uint8_t* frame, std::size_t size) noexcept;
  void flush() noexcept;
  void io_failed(const IoResult& r, const char* what) noexcept;

  std::string device_;
  int baud_;
  SerialPort port_;
  FrameParser parser_;
  State state_ = State::closed;
  ConfigMsg config_;
  std::uint32_t next_config_id_ = 1;
  std::int64_t config_sent_ns_ = 0;
  std::uint32_t seq_ = 0;
  std::int64_t last_command_ns_ = 0;
  FeedbackMsg feedback_;
  std::int64_t feedback_ns_ = 0;
  HeartbeatMsg heartbeat_;
  ConfigAckMsg ack_;
  ErrorMsg error_;
  ClientStats stats_;
  std::array<char, 160> io_error_{};
  std::array<std::uint8_t, 4096> tx_{};
  std::size_t tx_head_ = 0, tx_tail_ = 0;
  std::array<std::uint8_t, 4096> rx_{};
  BoardClock clock_;
};

const char* state_name(BoardClient::State s) noexcept;

}  // namespace servoflow::board
