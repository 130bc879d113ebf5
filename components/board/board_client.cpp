#include "board/board_client.hpp"

#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
#include <utility>

namespace servoflow::board {

namespace {
constexpr std::int64_t kConfigResendNs = 100'000'000;
}

const char* state_name(BoardClient::State s) noexcept {
  switch (s) {
    case BoardClient::State::closed: return "closed";
    case BoardClient::State::configuring: return "configuring";
    case BoardClient::State::refused: return "refused";
    case BoardClient::State::running: return "running";
    case BoardClient::State::disconnected: return "disconnected";
  }
  return "?";
}

std::int64_t BoardClient::monotonic_ns() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

BoardClient::BoardClient(std::string device, int baud) : device_(std::move(device)), baud_(baud) {}

void BoardClient::open() {
  port_.open(device_, baud_);
  parser_.reset();
  tx_head_ = tx_tail_ = 0;
  stats_ = ClientStats{};
  clock_.reset();
  io_error_[0] = '\0';
  state_ = State::closed;
}

void BoardClient::close() noexcept {
  port_.close();
  state_ = State::closed;
}

void BoardClient::io_failed(const IoResult& r, const char* what) noexcept {
  if (r.hangup) {
    std::snprintf(io_error_.data(), io_error_.size(), "%s: %s", what,
                  r.error ? std::strerror(r.error) : "end of file (the device hung up)");
    state_ = State::disconnected;
  } else if (r.error) {
    std::snprintf(io_error_.data(), io_error_.size(), "%s: %s", what, std::strerror(r.error));
    if (r.error == EBADF) state_ = State::disconnected;
  }
}

void BoardClient::flush() noexcept {
  while (tx_tail_ > tx_head_) {
    IoResult r = port_.write(tx_.data() + tx_head_, tx_tail_ - tx_head_);
    if (!r.ok()) {
      io_failed(r, "write");
      return;
    }
    if (r.size == 0) return;  // the line's queue is full: try again at the next poll
    tx_head_ += r.size;
    stats_.tx_bytes += r.size;
  }
  tx_head_ = tx_tail_ = 0;
}

bool BoardClient::send_frame(const std::uint8_t* frame, std::size_t size) noexcept {
  if (state_ == State::disconnected || !port_.is_open()) return false;
  if (tx_tail_ + size > tx_.size() && tx_head_ > 0) {
    std::memmove(tx_.data(), tx_.data() + tx_head_, tx_tail_ - tx_head_);
    tx_tail_ -= tx_head_;
    tx_head_ = 0;
  }
  if (tx_tail_ + size > tx_.size()) {
    ++stats_.tx_dropped;
    return false;
  }
  std::memcpy(tx_.data() + tx_tail_, frame, size);  // whole frames only: never a torn frame on the wire
  tx_tail_ += size;
  ++stats_.tx_frames;
  flush();
  return state_ != State::disconnected;
}

void BoardClient::begin_configure(const ConfigMsg& config, std::int64_t now_ns) noexcept {
  config_ = config;
  config_.config_id = next_config_id_++;
  seq_ = 0;
  state_ = State::configuring;
  std::uint8_t frame[kMaxFrameSize];
  const std::size_t n = encode(config_, frame, sizeof frame);
  config_sent_ns_ = now_ns;
  ++stats_.configs_sent;
  if (n > 0) send_frame(frame, n);
}

void BoardClient::configure(const ConfigMsg& config, double timeout_s) {
  const std::int64_t start = monotonic_ns();
  const std::int64_t deadline = start + static_cast<std::int64_t>(timeout_s * 1e9);
  const std::uint64_t feedback_before = stats_.feedback;
  begin_configure(config, start);
  while (true) {
    const std::int64_t now = monotonic_ns();
    poll(now);
    // In reply mode (rate 0) FEEDBACK only follows COMMANDs: the ACK is all there is to wait for.
    if (state_ == State::running && (stats_.feedback > feedback_before || config_.feedback_hz == 0)) return;
    if (state_ == State::refused)
      throw std::runtime_error("board " + device_ + " refused the configuration: " + error_code_name(error_.code) + ": " +
                               error_.text.data());
    if (state_ == State::disconnected) throw std::runtime_error("board " + device_ + ": " + io_error_.data());
    if (now >= deadline) {
      char what[256];
      std::snprintf(what, sizeof what,
                    "no %s within %.3g s (%llu CONFIG sent; heard %llu bytes, %llu frames, %llu CRC errors, "
                    "%llu heartbeats)",
                    state_ == State::running ? "FEEDBACK after CONFIG_ACK" : "CONFIG_ACK", timeout_s,
                    static_cast<unsigned long long>(stats_.configs_sent),
                    static_cast<unsigned long long>(parser_.stats().bytes_in),
                    static_cast<unsigned long long>(parser_.stats().frames),
                    static_cast<unsigned long long>(parser_.stats().crc_errors),
                    static_cast<unsigned long long>(stats_.heartbeats));
      throw std::runtime_error("board " + device_ + ": " + what +
                               (parser_.stats().bytes_in == 0 ? "; nothing received: is it the board's device?"
                                : parser_.stats().frames == 0 ? "; no valid frame: wrong baud rate?"
                                                               : ""));
    }
    const std::int64_t left_ms = (deadline - now) / 1000000 + 1;
    port_.wait_readable(static_cast<int>(left_ms < 20 ? left_ms : 20));
  }
}

void BoardClient::poll(std::int64_t now_ns) noexcept {
  if (!port_.is_open() || state_ == State::disconnected) return;
  if (tx_tail_ > tx_head_) flush();
  // Bounded: at most 32 reads of 4 kB per poll (more than a pty or a UART driver buffers, a second
  // of a 1 Mbaud line), so a backlog drains in one poll and a babbling line cannot hold a step.
  for (int i = 0; i < 32; ++i) {
    IoResult r = port_.read(rx_.data(), rx_.size());
    if (!r.ok()) {
      io_failed(r, "read");
      return;
    }
    if (r.size == 0) break;
    parser_.feed(rx_.data(), r.size, [&](const FrameView& f) { handle(f, now_ns); });
    if (r.size < rx_.size()) break;
  }
  if (state_ == State::configuring && now_ns - config_sent_ns_ >= kConfigResendNs) {
    std::uint8_t frame[kMaxFrameSize];
    const std::size_t n = encode(config_, frame, sizeof frame);  // same id: a late ACK still counts
    config_sent_ns_ = now_ns;
    ++stats_.configs_sent;
    if (n > 0) send_frame(frame, n);
  }
}

void BoardClient::handle(const FrameView& f, std::int64_t now_ns) noexcept {
  switch (static_cast<MsgType>(f.type)) {
    case MsgType::config_ack: {
      ConfigAckMsg a;
      if (decode(f, a) != DecodeStatus::ok) {
        ++stats_.decode_errors;
        return;
      }
      if (state_ != State::configuring || a.config_id != config_.config_id) {
        ++stats_.ignored;
        return;
      }
      ack_ = a;
      state_ = State::running;
      return;
    }
    case MsgType::feedback: {
      FeedbackMsg m;
      if (decode(f, m) != DecodeStatus::ok) {
        ++stats_.decode_errors;
        return;
      }
      // Before our ACK a FEEDBACK belongs to an earlier configuration; with other counts it is
      // not for us either.
      if (state_ != State::running || m.channels != config_.channels || m.load_cells != config_.load_cells) {
        ++stats_.ignored;
        return;
      }
      if (stats_.feedback > 0) {
        stats_.feedback_lost += static_cast<std::uint16_t>(m.counter - feedback_.counter - 1);
        if (m.time_us > feedback_.time_us && m.time_us - feedback_.time_us > stats_.max_board_gap_us)
          stats_.max_board_gap_us = m.time_us - feedback_.time_us;
        if (now_ns - feedback_ns_ > stats_.max_arrival_gap_ns) stats_.max_arrival_gap_ns = now_ns - feedback_ns_;
      }
      if ((m.status & status::kWatchdogTripped) && !(stats_.feedback > 0 && (feedback_.status & status::kWatchdogTripped)))
        ++stats_.watchdog_trips;
      feedback_ = m;
      feedback_ns_ = now_ns;
      clock_.observe(m.time_us, now_ns);
      ++stats_.feedback;
      return;
    }
    case MsgType::heartbeat: {
      HeartbeatMsg h;
      if (decode(f, h) != DecodeStatus::ok) {
        ++stats_.decode_errors;
        return;
      }
      heartbeat_ = h;
      ++stats_.heartbeats;
      return;
    }
    case MsgType::error: {
      ErrorMsg e;
      if (decode(f, e) != DecodeStatus::ok) {
        ++stats_.decode_errors;
        return;
      }
      error_ = e;
      ++stats_.board_errors;
      if (state_ != State::configuring || e.about_type != static_cast<std::uint8_t>(MsgType::config)) return;
      if (e.code == static_cast<std::uint8_t>(ErrorCode::bad_version) && e.detail != config_.version) return;  // an earlier CONFIG's
      if (e.code == static_cast<std::uint8_t>(ErrorCode::bad_version) && config_.version > kMinProtocolVersion) {
        // An older board: ask again in its version (it cannot report its encoder resolution).
        ConfigMsg older = config_;
        older.version = static_cast<std::uint8_t>(config_.version - 1);
        ++stats_.version_fallbacks;
        begin_configure(older, now_ns);
        return;
      }
      state_ = State::refused;
      return;
    }
    default:
      ++stats_.ignored;
      return;
  }
}

bool BoardClient::send_command(const std::int16_t* duty, int n, std::int64_t now_ns) noexcept {
  if (state_ != State::running || n < 0 || n > kMaxBoardChannels) return false;
  CommandMsg c;
  c.seq = ++seq_;
  c.channels = static_cast<std::uint8_t>(n);
  for (int i = 0; i < n; ++i) c.duty[static_cast<std::size_t>(i)] = duty[i];
  std::uint8_t frame[kMaxFrameSize];
  const std::size_t size = encode(c, frame, sizeof frame);
  last_command_ns_ = now_ns;
  return size > 0 && send_frame(frame, size);
}

bool BoardClient::send_ping(std::uint32_t token) noexcept {
  PingMsg p{token};
  std::uint8_t frame[kMaxFrameSize];
  const std::size_t size = encode(p, frame, sizeof frame);
  return size > 0 && send_frame(frame, size);
}

std::string BoardClient::summary() const {
  const ParserStats& r = parser_.stats();
  char s[400];
  std::snprintf(s, sizeof s,
                "rx %llu frames (%llu feedback, %llu lost by counter), %llu CRC errors, %llu header errors, "
                "%llu discarded bytes; tx %llu frames, %llu dropped; %llu board errors; FEEDBACK gaps up to %.1f ms "
                "(board clock), %.1f ms (arrival)",
                static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(stats_.feedback),
                static_cast<unsigned long long>(stats_.feedback_lost), static_cast<unsigned long long>(r.crc_errors),
                static_cast<unsigned long long>(r.header_errors + r.oversize),
                static_cast<unsigned long long>(r.discarded_bytes), static_cast<unsigned long long>(stats_.tx_frames),
                static_cast<unsigned long long>(stats_.tx_dropped), static_cast<unsigned long long>(stats_.board_errors),
                stats_.max_board_gap_us * 1e-3, stats_.max_arrival_gap_ns * 1e-6);
  return s;
}

}  // namespace servoflow::board
