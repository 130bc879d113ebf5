#include "board/board_firmware.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

namespace servoflow::board {

const char* event_kind_name(FirmwareEvent::Kind k) noexcept {
  switch (k) {
    case FirmwareEvent::Kind::configured: return "configured";
    case FirmwareEvent::Kind::config_rejected: return "config rejected";
    case FirmwareEvent::Kind::first_command: return "first command";
    case FirmwareEvent::Kind::command_rejected: return "command rejected";
    case FirmwareEvent::Kind::watchdog_tripped: return "watchdog tripped";
    case FirmwareEvent::Kind::watchdog_cleared: return "watchdog cleared";
    case FirmwareEvent::Kind::overload: return "overload";
  }
  return "?";
}

BoardFirmware::BoardFirmware(const BoardCapabilities& caps) : caps_(caps) {
  if (caps_.channels < 1) caps_.channels = 1;
  if (caps_.channels > kMaxBoardChannels) caps_.channels = kMaxBoardChannels;
  if (caps_.load_cells < 0) caps_.load_cells = 0;
  if (caps_.load_cells > kMaxLoadCells) caps_.load_cells = kMaxLoadCells;
}

std::uint16_t BoardFirmware::status() const noexcept {
  std::uint16_t s = 0;
  if (configured_) s |= status::kConfigured;
  if (tripped_) s |= status::kWatchdogTripped;
  if (overload_) s |= status::kOverload;
  if (command_rejected_) s |= status::kCommandRejected;
  if (tx_overflow_) s |= status::kTxOverflow;
  const ParserStats& r = parser_.stats();
  if (r.discarded_bytes != rx_at_last_feedback_.discarded_bytes) s |= status::kRxErrors;
  return s;
}

HeartbeatMsg BoardFirmware::counters(std::uint64_t now_us) const noexcept {
  HeartbeatMsg h;
  h.time_us = now_us;
  h.status = status();
  const ParserStats& r = parser_.stats();
  h.rx_frames = static_cast<std::uint32_t>(r.frames);
  h.rx_crc_errors = static_cast<std::uint32_t>(r.crc_errors);
  h.rx_header_errors = static_cast<std::uint32_t>(r.header_errors + r.oversize);
  h.rx_discarded_bytes = static_cast<std::uint32_t>(r.discarded_bytes);
  h.watchdog_trips = watchdog_trips_;
  h.commands_rejected = commands_rejected_;
  return h;
}

template <class Msg> void BoardFirmware::queue(const Msg& m) noexcept {
  if (tx_count_ == kTxFrames) {
    note_tx_dropped();
    return;
  }
  const std::size_t slot = (tx_head_ + tx_count_) % kTxFrames;
  const std::size_t n = encode(m, tx_[slot].data(), kMaxFrameSize);
  if (n == 0) return;
  tx_size_[slot] = n;
  ++tx_count_;
  ++frames_queued_;
}

bool BoardFirmware::pop_frame(std::uint8_t* out, std::size_t capacity, std::size_t& size) noexcept {
  if (tx_count_ == 0 || capacity < tx_size_[tx_head_]) return false;
  size = tx_size_[tx_head_];
  std::memcpy(out, tx_[tx_head_].data(), size);
  tx_head_ = (tx_head_ + 1) % kTxFrames;
  --tx_count_;
  return true;
}

void BoardFirmware::event(FirmwareEvent::Kind k, std::uint64_t now_us, std::uint32_t seq, const char* text) noexcept {
  if (ev_count_ == kEvents) {  // keep the newest
    ev_head_ = (ev_head_ + 1) % kEvents;
    --ev_count_;
  }
  FirmwareEvent& e = events_[(ev_head_ + ev_count_) % kEvents];
  e.kind = k;
  e.time_us = now_us;
  e.seq = seq;
  e.last_command_us = last_command_us_;
  std::snprintf(e.text.data(), e.text.size(), "%s", text);
  ++ev_count_;
}

bool BoardFirmware::pop_event(FirmwareEvent& e) noexcept {
  if (ev_count_ == 0) return false;
  e = events_[ev_head_];
  ev_head_ = (ev_head_ + 1) % kEvents;
  --ev_count_;
  return true;
}

void BoardFirmware::receive(const std::uint8_t* data, std::size_t size, std::uint64_t now_us) noexcept {
  update(now_us);  // a command that arrives after the timeout finds the watchdog already tripped
  parser_.feed(data, size, [&](const FrameView& f) { handle(f, now_us); });
}

void BoardFirmware::handle(const FrameView& f, std::uint64_t now_us) noexcept {
  switch (static_cast<MsgType>(f.type)) {
    case MsgType::config: on_config(f, now_us); return;
    case MsgType::command: on_command(f, now_us); return;
    case MsgType::ping: {
      PingMsg p;
      if (decode(f, p) != DecodeStatus::ok) {
        queue(make_error(ErrorCode::bad_length, f.type, static_cast<std::uint32_t>(f.size), "PING payload is %zu bytes, expected 4", f.size));
        return;
      }
      HeartbeatMsg h = counters(now_us);
      h.token = p.token;
      queue(h);
      return;
    }
    default:
      queue(make_error(ErrorCode::unknown_type, f.type, 0, "message type 0x%02X is not host-to-board", f.type));
      return;
  }
}

void BoardFirmware::on_config(const FrameView& f, std::uint64_t now_us) noexcept {
  ConfigMsg c;
  const DecodeStatus ds = decode(f, c);
  ErrorMsg err;
  bool bad = true;
  char text[256];
  if (ds == DecodeStatus::ok) {  // the board's own limits win (the ACK reports what was applied)
    if (c.watchdog_ms > caps_.max_watchdog_ms) c.watchdog_ms = static_cast<std::uint16_t>(caps_.max_watchdog_ms);
    if (c.feedback_hz > caps_.max_feedback_hz) c.feedback_hz = static_cast<std::uint16_t>(caps_.max_feedback_hz);
  }
  if (ds != DecodeStatus::ok) {
    err = make_error(ErrorCode::bad_length, f.type, static_cast<std::uint32_t>(f.size), "CONFIG: %s (%zu bytes)",
                     decode_status_name(ds), f.size);
  } else if (c.version < kMinProtocolVersion || c.version > kProtocolVersion) {
    err = make_error(ErrorCode::bad_version, f.type, c.version, "protocol version %u, board speaks %u..%u", c.version,
                     kMinProtocolVersion, kProtocolVersion);
  } else if (c.channels < 1 || c.channels > caps_.channels) {
    err = make_error(ErrorCode::bad_config, f.type, c.channels, "channels %u: board has 1..%d", c.channels, caps_.channels);
  } else if (c.load_cells > caps_.load_cells) {
    err = make_error(ErrorCode::bad_config, f.type, c.load_cells, "load cells %u: board has %d", c.load_cells,
                     caps_.load_cells);
  } else if (c.watchdog_ms < 1 || c.watchdog_ms > 10000) {
    err = make_error(ErrorCode::bad_config, f.type, c.watchdog_ms, "watchdog %u ms: valid 1..10000", c.watchdog_ms);
  } else if (c.feedback_hz > 10000) {
    err = make_error(ErrorCode::bad_config, f.type, c.feedback_hz, "feedback %u Hz: valid 0..10000", c.feedback_hz);
  } else if (!std::isfinite(c.overload) || c.overload < 0) {
    err = make_error(ErrorCode::bad_config, f.type, 0, "overload limit must be finite and >= 0");
  } else {
    bad = false;
    for (int i = 0; i < c.load_cells && !bad; ++i)
      if (!std::isfinite(c.load_cell_scale[static_cast<std::size_t>(i)])) {
        err = make_error(ErrorCode::bad_config, f.type, static_cast<std::uint32_t>(i), "load cell %d: scale not finite", i);
        bad = true;
      }
    const std::size_t frame = feedback_payload_size(c.channels, c.load_cells) + kFrameOverhead;
    const double load = line_load(c.feedback_hz, frame, caps_.baud);
    if (!bad && c.feedback_hz > 0 && load > caps_.max_line_load) {
      err = make_error(ErrorCode::link_budget, f.type, c.feedback_hz,
                       "%u Hz x %zu B needs %.0f%% of %d baud (max %.0f%%)", c.feedback_hz, frame, 100 * load,
                       caps_.baud, 100 * caps_.max_line_load);
      bad = true;
    }
  }
  zero_outputs();  // a new configuration always starts from rest
  tripped_ = overload_ = command_rejected_ = got_command_ = sync_feedback_pending_ = false;
  last_seq_ = 0;
  if (bad) {
    configured_ = false;
    queue(err);
    std::snprintf(text, sizeof text, "%s: %s", error_code_name(err.code), err.text.data());
    event(FirmwareEvent::Kind::config_rejected, now_us, 0, text);
    return;
  }
  config_ = c;
  configured_ = true;
  last_command_us_ = now_us;
  feedback_counter_ = 0;
  rx_at_last_feedback_ = parser_.stats();
  next_feedback_us_ = c.feedback_hz > 0 ? now_us + 1000000u / c.feedback_hz : 0;
  ConfigAckMsg a;
  a.version = c.version;  // answered in the host's layout
  a.counts_per_rev = caps_.counts_per_rev;
  a.board_channels = static_cast<std::uint8_t>(caps_.channels);
  a.board_load_cells = static_cast<std::uint8_t>(caps_.load_cells);
  a.config_id = c.config_id;
  a.feedback_hz = c.feedback_hz;
  a.watchdog_ms = c.watchdog_ms;
  a.firmware_id = caps_.firmware_id;
  queue(a);
  std::snprintf(text, sizeof text, "%u channels, %u load cells, feedback %u Hz, watchdog %u ms", c.channels, c.load_cells,
                c.feedback_hz, c.watchdog_ms);
  event(FirmwareEvent::Kind::configured, now_us, 0, text);
}

void BoardFirmware::reject_command(const ErrorMsg& e, std::uint32_t seq, std::uint64_t now_us) noexcept {
  ++commands_rejected_;
  command_rejected_ = true;
  queue(e);
  event(FirmwareEvent::Kind::command_rejected, now_us, seq, e.text.data());
}

void BoardFirmware::on_command(const FrameView& f, std::uint64_t now_us) noexcept {
  CommandMsg c;
  const DecodeStatus ds = decode(f, c);
  if (ds != DecodeStatus::ok) {
    reject_command(make_error(ErrorCode::bad_length, f.type, static_cast<std::uint32_t>(f.size), "COMMAND: %s (%zu bytes)",
                              decode_status_name(ds), f.size),
                   0, now_us);
    return;
  }
  if (!configured_) {
    reject_command(make_error(ErrorCode::not_configured, f.type, c.seq, "COMMAND %u before a CONFIG", c.seq), c.seq, now_us);
    return;
  }
  if (c.channels != config_.channels) {
    reject_command(make_error(ErrorCode::bad_channel_count, f.type, c.seq, "COMMAND %u has %u channels, configured %u",
                              c.seq, c.channels, config_.channels),
                   c.seq, now_us);
    return;
  }
  for (int i = 0; i < c.channels; ++i) {
    const int d = c.duty[static_cast<std::size_t>(i)];
    if (d < -kDutyFullScale || d > kDutyFullScale) {
      reject_command(make_error(ErrorCode::duty_out_of_range, f.type, c.seq, "COMMAND %u channel %d: duty %d outside +-%d",
                                c.seq, i, d, kDutyFullScale),
                     c.seq, now_us);
      return;
    }
  }
  last_seq_ = c.seq;
  last_command_us_ = now_us;
  command_rejected_ = false;
  if (!overload_)
    for (int i = 0; i < c.channels; ++i) outputs_[static_cast<std::size_t>(i)] = c.duty[static_cast<std::size_t>(i)];
  if (tripped_) {
    tripped_ = false;
    event(FirmwareEvent::Kind::watchdog_cleared, now_us, c.seq, "valid COMMAND after a trip: outputs follow commands again");
  }
  if (!got_command_) {
    got_command_ = true;
    event(FirmwareEvent::Kind::first_command, now_us, c.seq, "first valid COMMAND since CONFIG");
  }
  if (config_.feedback_hz == 0) sync_feedback_pending_ = true;
}

void BoardFirmware::update(std::uint64_t now_us) noexcept {
  if (configured_ && !tripped_ && now_us - last_command_us_ >= 1000u * config_.watchdog_ms) {
    tripped_ = true;
    ++watchdog_trips_;
    char text[256];
    int n = std::snprintf(text, sizeof text, "no valid COMMAND for %.1f ms (timeout %u ms, last seq %u); outputs zero (",
                          (now_us - last_command_us_) * 1e-3, config_.watchdog_ms, last_seq_);
    // Every channel that was driven, so an operator sees what stopped.
    bool any = false;
    for (int i = 0; i < config_.channels && n > 0 && n < static_cast<int>(sizeof text) - 24; ++i) {
      const int d = outputs_[static_cast<std::size_t>(i)];
      if (d == 0) continue;
      n += std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), "%sch%d was %d", any ? ", " : "", i, d);
      any = true;
    }
    if (n > 0 && n < static_cast<int>(sizeof text) - 24)
      std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), "%s)", any ? "" : "no channel was driven");
    zero_outputs();
    event(FirmwareEvent::Kind::watchdog_tripped, now_us, last_seq_, text);
  }
  if (now_us >= next_heartbeat_us_) {
    queue(counters(now_us));
    next_heartbeat_us_ = now_us + caps_.heartbeat_period_us;
  }
}

bool BoardFirmware::feedback_due(std::uint64_t now_us) const noexcept {
  if (!configured_) return false;
  if (config_.feedback_hz == 0) return sync_feedback_pending_;
  return now_us >= next_feedback_us_;
}

void BoardFirmware::send_feedback(const SensorSample& s, std::uint64_t now_us) noexcept {
  if (!configured_) return;
  if (config_.overload > 0 && !overload_) {
    for (int i = 0; i < config_.load_cells; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      const double v = (static_cast<double>(s.load_cell[k]) - config_.load_cell_offset[k]) * config_.load_cell_scale[k];
      if (std::abs(v) > config_.overload) {
        overload_ = true;
        zero_outputs();
        char text[256];
        std::snprintf(text, sizeof text, "load cell %d reads %.3f, limit %.3f: outputs zero until the next CONFIG", i, v,
                      config_.overload);
        event(FirmwareEvent::Kind::overload, now_us, last_seq_, text);
        break;
      }
    }
  }
  FeedbackMsg m;
  m.time_us = now_us;
  m.last_command_seq = last_seq_;
  m.status = status();
  m.channels = config_.channels;
  m.load_cells = config_.load_cells;
  m.counter = feedback_counter_++;
  m.encoder = s.encoder;
  m.applied = outputs_;
  m.load_cell = s.load_cell;
  queue(m);
  tx_overflow_ = false;
  rx_at_last_feedback_ = parser_.stats();
  if (config_.feedback_hz == 0) {
    sync_feedback_pending_ = false;
  } else {
    const std::uint64_t period = 1000000u / config_.feedback_hz;
    next_feedback_us_ += period;
    if (next_feedback_us_ <= now_us) next_feedback_us_ = now_us + period;  // late: no burst to catch up
  }
}

std::uint64_t BoardFirmware::next_deadline_us() const noexcept {
  std::uint64_t t = next_heartbeat_us_;
  if (configured_) {
    if (!tripped_) {
      const std::uint64_t wd = last_command_us_ + 1000u * config_.watchdog_ms;
      if (wd < t) t = wd;
    }
    if (config_.feedback_hz > 0 && next_feedback_us_ < t) t = next_feedback_us_;
  }
  return t;
}

}  // namespace servoflow::board
