#include "serial_board_driver.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "board/serial_port.hpp"

namespace servoflow {
namespace {
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace

SerialBoardDriver::~SerialBoardDriver() {
  if (link_) link_->clear_driver(node_);
}

void SerialBoardDriver::declare_params(ParamSchema& s) {
  s.add("device", &device_, "serial device of the board (/dev/ttyUSB0, /dev/pts/N of `servoflow board-emu`)");
  s.add("baud", &baud_, "line rate (8N1); the FEEDBACK stream must fit in 80 % of it");
  s.add("channels", &channels_, "PWM outputs driven (channels 0..n-1 of the board)");
  s.add("min", &min_, "lowest duty allowed on the wire (fraction, -1..0)", "1");
  s.add("max", &max_, "highest duty allowed on the wire (fraction, 0..1)", "1");
  s.add("out_of_range", &out_of_range_, "a command outside [min, max]: fault (nothing sent) or clamp")
      .one_of({"fault", "clamp"});
  s.add("watchdog_timeout", &watchdog_timeout_, "the board zeroes every output after this long without a command", "s");
  s.add("feedback_timeout", &feedback_timeout_, "fault when no FEEDBACK arrived for this long", "s");
  s.add("connect_timeout", &connect_timeout_, "activation fails when the board has not answered the CONFIG by then", "s");
  s.add("board_channels", &board_channels_, "channels the board must report (0 = exactly `channels`); refused otherwise");
}

void SerialBoardDriver::configure(ConfigureContext& ctx) {
  if (channels_ < 1 || channels_ > board::kMaxBoardChannels)
    throw ConfigError("channels must be 1.." + std::to_string(board::kMaxBoardChannels) + " (got " +
                      std::to_string(channels_) + ")");
  if (!(min_ >= -1.0 && min_ <= 0.0 && max_ >= 0.0 && max_ <= 1.0 && min_ < max_))
    throw ConfigError("min and max must satisfy -1 <= min <= 0 <= max <= 1 and min < max (got [" + num(min_) + ", " +
                      num(max_) + "])");
  if (!(watchdog_timeout_ >= 0.001 && watchdog_timeout_ <= 10.0))
    throw ConfigError("watchdog_timeout must be 1 ms .. 10 s (got " + num(watchdog_timeout_) + " s)");
  if (!(feedback_timeout_ > 0.0)) throw ConfigError("feedback_timeout must be > 0");
  if (!(connect_timeout_ > 0.0)) throw ConfigError("connect_timeout must be > 0");
  if (device_.empty()) throw ConfigError("device must name the board's serial device");
  if (!ctx.realtime())
    throw ConfigError("a board graph needs clock.mode realtime (--mode realtime): in lockstep the graph runs as fast as "
                      "the CPU allows, faster than a motor can follow; nothing was sent");
  if (board_channels_ != 0 && board_channels_ < channels_)
    throw ConfigError("board_channels " + std::to_string(board_channels_) + " is fewer than channels " + std::to_string(channels_));
  if (!board::SerialPort::baud_supported(baud_)) {
    std::string valid;
    for (int b : board::SerialPort::supported_bauds()) valid += (valid.empty() ? "" : ", ") + std::to_string(b);
    throw ConfigError("baud " + std::to_string(baud_) + " is not supported; valid: " + valid);
  }
  node_ = ctx.node_name();
  log_ = &ctx.log();
  if (link_) link_->clear_driver(node_);
  try {
    link_ = board::acquire_board_link(device_, baud_);
    link_->set_driver(board::DriverPart{node_, channels_, watchdog_timeout_, board_channels_});
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  ctx.input("command", command_, channels_, "1", "PWM duty fraction per channel, sign = direction");
  ctx.output("applied", applied_, channels_, "1", "duty sent to the board (quantised to 1e-4)");
}

void SerialBoardDriver::activate() {
  link_->activate(connect_timeout_);
  active_ = true;
  activated_ns_ = board::BoardClient::monotonic_ns();
  duty_.fill(0);
  applied_.value().value.setZero();
  trips_seen_ = link_->client().stats().watchdog_trips;
  if (log_)
    for (const auto& w : link_->take_warnings()) log_->warn(w);
  const auto& ack = link_->client().ack();
  if (log_)
    log_->info("board " + device_ + " at " + std::to_string(baud_) + " baud: " + std::to_string(channels_) + " of " +
               std::to_string(ack.board_channels) + " channels, watchdog " + std::to_string(ack.watchdog_ms) +
               " ms, feedback " + std::to_string(ack.feedback_hz) + " Hz, firmware 0x" + [&] {
                 char h[16];
                 std::snprintf(h, sizeof h, "%08x", ack.firmware_id);
                 return std::string(h);
               }());
}

void SerialBoardDriver::send_zero() {
  duty_.fill(0);
  applied_.value().value.setZero();
  if (link_ && active_) link_->client().send_command(duty_.data(), channels_, board::BoardClient::monotonic_ns());
}

Status SerialBoardDriver::fail(const char* format, ...) {
  send_zero();
  va_list args;
  va_start(args, format);
  std::vsnprintf(fault_.data(), fault_.size(), format, args);
  va_end(args);
  return Status::fault(fault_.data());
}

// A watchdog trip mid-run means the host was late by the whole timeout: worth a warning when it
// happens (rare: the only allocation on this path).
void SerialBoardDriver::note_trips(std::int64_t now) {
  board::BoardClient& c = link_->client();
  if (c.stats().watchdog_trips == trips_seen_) return;
  trips_seen_ = c.stats().watchdog_trips;
  if (log_)
    log_->warn("board " + device_ + ": the board's watchdog tripped (no COMMAND within " +
               std::to_string(c.ack().watchdog_ms) + " ms): it zeroed every output; FEEDBACK at board time " +
               std::to_string(c.feedback().time_us * 1e-6) + " s, " + std::to_string(c.feedback_age_ns(now) * 1e-6) +
               " ms ago; trip " + std::to_string(trips_seen_) + " of this run");
}

Status SerialBoardDriver::step(const StepContext& ctx) {
  board::BoardClient& c = link_->client();
  const std::int64_t now = board::BoardClient::monotonic_ns();
  c.poll(now);
  note_trips(now);
  // Realtime ticks never run early, so an executor clock ahead of the wall clock means lockstep
  // (simulated time, as fast as possible): a real motor cannot follow that.
  if (ctx.t - (now - activated_ns_) * 1e-9 > 0.02)
    return fail("board %s: the graph runs faster than real time (t = %.3f s after %.3f s of wall time); a board "
                "graph needs clock.mode realtime (--mode realtime)",
                device_.c_str(), ctx.t, (now - activated_ns_) * 1e-9);
  char last[320];
  if (c.state() == board::BoardClient::State::disconnected) {
    board::describe_last_received(c, now, last, sizeof last);
    return fail("board %s disconnected (%s); %s", device_.c_str(), c.io_error(), last);
  }
  // The age of what this command is computed from, by the board's clock: the FEEDBACK the
  // estimator last used (else the latest). A backlog drained after the host was stopped is old.
  const std::uint64_t basis = link_->consumed_us() ? link_->consumed_us() : c.feedback().time_us;
  const std::int64_t age = c.has_feedback() ? c.age_ns(basis, now) : now - activated_ns_;
  if (age * 1e-9 > feedback_timeout_) {
    board::describe_last_received(c, now, last, sizeof last);
    return fail("board %s: no FEEDBACK for %.0f ms (%s; feedback_timeout %.0f ms); %s", device_.c_str(), age * 1e-6,
                c.has_feedback() ? "the one this command would use, by the board's clock" : "since activation",
                feedback_timeout_ * 1e3, last);
  }
  ActuatorCommand& out = applied_.value();
  if (!command_.has_data()) {
    duty_.fill(0);
  } else {
    const auto& v = command_.get().value;
    for (int i = 0; i < channels_; ++i) {
      double u = v[i];
      if (!std::isfinite(u)) return fail("command on channel %d is not finite; sent 0", i);
      if (u < min_ || u > max_) {
        if (out_of_range_ == "fault")
          return fail("command %.6g on channel %d is outside the limits [%g, %g]; not sent, sent 0 instead", u, i, min_,
                      max_);
        u = u < min_ ? min_ : max_;
      }
      duty_[static_cast<std::size_t>(i)] = board::duty_to_wire(u);
    }
  }
  for (int i = 0; i < channels_; ++i) out.value[i] = board::duty_from_wire(duty_[static_cast<std::size_t>(i)]);
  c.send_command(duty_.data(), channels_, now);  // a full line buffer drops the frame (counted)
  return Status::ok();
}

void SerialBoardDriver::safe_state() {
  send_zero();
  if (!link_ || !active_) return;
  const std::int64_t now = board::BoardClient::monotonic_ns();
  link_->client().poll(now);  // held safe for a while: keep draining the line, and notice trips
  note_trips(now);
}

void SerialBoardDriver::deactivate() {
  if (!active_) return;
  send_zero();
  board::BoardClient& c = link_->client();
  // Ask the board for its counters once, so the log shows both directions (bounded: 50 ms).
  if (c.state() == board::BoardClient::State::running && c.send_ping(0x5EF10E)) {
    const std::int64_t until = board::BoardClient::monotonic_ns() + 50'000'000;
    while (board::BoardClient::monotonic_ns() < until) {
      c.poll(board::BoardClient::monotonic_ns());
      if (c.has_heartbeat() && c.heartbeat().token == 0x5EF10E) break;
      c.wait_readable(5);
    }
  }
  if (log_) {
    std::string board_side = "no answer";
    if (c.has_heartbeat() && c.heartbeat().token == 0x5EF10E) {
      const auto& h = c.heartbeat();
      board_side = "rx " + std::to_string(h.rx_frames) + " frames, " + std::to_string(h.rx_crc_errors) + " CRC errors, " +
                   std::to_string(h.rx_header_errors) + " header errors, " + std::to_string(h.rx_discarded_bytes) +
                   " discarded bytes; " + std::to_string(h.watchdog_trips) + " watchdog trips, " +
                   std::to_string(h.commands_rejected) + " commands rejected";
    }
    log_->info("board " + device_ + " host side: " + c.summary() + " | board side: " + board_side);
  }
  link_->deactivate();
  active_ = false;
}

}  // namespace servoflow
