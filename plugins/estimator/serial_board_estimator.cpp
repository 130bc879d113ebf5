#include "serial_board_estimator.hpp"

#include <cmath>
#include <cstdio>

#include "board/serial_port.hpp"

namespace servoflow {

SerialBoardEstimator::~SerialBoardEstimator() {
  if (link_) link_->clear_estimator(node_);
}

void SerialBoardEstimator::declare_params(ParamSchema& s) {
  s.add("device", &device_, "serial device of the board; the same as the driver's to share the connection");
  s.add("baud", &baud_, "line rate (8N1)");
  s.add("channels", &channels_, "encoders read (channels 0..n-1 of the board)");
  s.add("counts_per_rev", &cpr_, "quadrature counts per revolution of the measured shaft (ICaSbot: 4 x 600 = 2400)");
  s.add("velocity_filter_hz", &velocity_hz_, "first-order low-pass on the velocity, 0 = none", "Hz");
  s.add("acceleration", &acceleration_, "also estimate acceleration (second difference)");
  s.add("acceleration_filter_hz", &accel_hz_, "low-pass on the acceleration, 0 = none", "Hz");
  s.add("load_cells", &load_cells_, "load cells read (0..16)");
  s.add("load_cell_offset", &lc_offset_, "raw ADC counts at zero load, per cell (default 0)");
  s.add("load_cell_scale", &lc_scale_, "calibrated units (N) per count, per cell (default 1)");
  s.add("overload", &overload_, "the board zeroes every output when a calibrated load cell exceeds this; 0 = off");
  s.add("feedback_rate", &feedback_rate_, "FEEDBACK frames per second the board sends; 0 = one per COMMAND", "Hz");
  s.add("zero_on_activate", &zero_on_activate_, "count from the encoder positions at activation (else from power-up)");
  s.add("feedback_timeout", &feedback_timeout_, "fault after this long without FEEDBACK (only when no driver shares the device)", "s");
  s.add("connect_timeout", &connect_timeout_, "activation fails when the board has not answered the CONFIG by then", "s");
}

void SerialBoardEstimator::configure(ConfigureContext& ctx) {
  if (channels_ < 1 || channels_ > board::kMaxBoardChannels)
    throw ConfigError("channels must be 1.." + std::to_string(board::kMaxBoardChannels));
  if (load_cells_ < 0 || load_cells_ > board::kMaxLoadCells)
    throw ConfigError("load_cells must be 0.." + std::to_string(board::kMaxLoadCells));
  if (!lc_offset_.empty() && static_cast<int>(lc_offset_.size()) != load_cells_)
    throw ConfigError("load_cell_offset has " + std::to_string(lc_offset_.size()) + " entries; expected load_cells = " +
                      std::to_string(load_cells_) + " (or none for 0)");
  if (!lc_scale_.empty() && static_cast<int>(lc_scale_.size()) != load_cells_)
    throw ConfigError("load_cell_scale has " + std::to_string(lc_scale_.size()) + " entries; expected load_cells = " +
                      std::to_string(load_cells_) + " (or none for 1)");
  if (!(feedback_rate_ >= 0 && feedback_rate_ <= 10000))
    throw ConfigError("feedback_rate must be 0 (one per command) .. 10 kHz");
  if (!(overload_ >= 0 && std::isfinite(overload_))) throw ConfigError("overload must be >= 0 (0 = off)");
  if (!(feedback_timeout_ > 0) || !(connect_timeout_ > 0)) throw ConfigError("timeouts must be > 0");
  if (device_.empty()) throw ConfigError("device must name the board's serial device");
  if (!ctx.realtime())
    throw ConfigError("a board graph needs clock.mode realtime (--mode realtime): the board's clock is the wall clock");
  if (!board::SerialPort::baud_supported(baud_)) throw ConfigError("baud " + std::to_string(baud_) + " is not supported");
  const std::size_t frame = board::feedback_payload_size(channels_, load_cells_) + board::kFrameOverhead;
  const double load = board::line_load(feedback_rate_, frame, baud_);
  if (load > 0.8) {
    char why[256];
    std::snprintf(why, sizeof why,
                  "feedback_rate %g Hz of %zu-byte frames needs %.0f %% of %d baud (the board accepts up to 80 %%): "
                  "lower the rate or raise the baud",
                  feedback_rate_, frame, 100 * load, baud_);
    throw ConfigError(why);
  }
  estimation::EncoderEstimatorConfig c;
  c.encoder = estimation::EncoderConfig{cpr_, false};
  c.velocity_filter_hz = velocity_hz_;
  c.estimate_acceleration = acceleration_;
  c.acceleration_filter_hz = accel_hz_;
  estimators_.clear();
  try {
    for (int i = 0; i < channels_; ++i) estimators_.emplace_back(c);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  node_ = ctx.node_name();
  log_ = &ctx.log();
  if (link_) link_->clear_estimator(node_);
  try {
    link_ = board::acquire_board_link(device_, baud_);
    link_->set_estimator(
        board::EstimatorPart{node_, channels_, load_cells_, feedback_rate_, overload_, lc_offset_, lc_scale_, cpr_});
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  ctx.output("sensors", sensors_, channels_, "1", "encoder counts; load cells calibrated", load_cells_);
  ctx.output("estimate", estimate_, channels_, "rad", "estimated joint state");
}

void SerialBoardEstimator::take(const board::FeedbackMsg& f, bool first) {
  const double dt = first ? 0.0 : static_cast<double>(f.time_us - last_time_us_) * 1e-6;
  last_time_us_ = f.time_us;
  link_->note_consumed(f.time_us);
  SensorFrame& s = sensors_.value();
  JointState& out = estimate_.value();
  for (int i = 0; i < channels_; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (first) {
      counts_[k] = zero_on_activate_ ? 0 : f.encoder[k];
    } else {  // unwrap: the difference of two int32 readings, modulo 2^32
      counts_[k] += static_cast<std::int32_t>(static_cast<std::uint32_t>(f.encoder[k]) - static_cast<std::uint32_t>(last_raw_[k]));
    }
    last_raw_[k] = f.encoder[k];
    s.encoder_counts[i] = static_cast<std::int32_t>(counts_[k]);
    const estimation::EncoderEstimate e = estimators_[k].update_counts(counts_[k], dt);
    out.position[i] = e.position;
    out.velocity[i] = e.velocity;
    out.acceleration[i] = e.acceleration;
  }
  for (int j = 0; j < load_cells_; ++j) {
    const std::size_t k = static_cast<std::size_t>(j);
    const double offset = lc_offset_.empty() ? 0.0 : lc_offset_[k];
    const double scale = lc_scale_.empty() ? 1.0 : lc_scale_[k];
    s.load_cells[j] = (static_cast<double>(f.load_cell[k]) - offset) * scale;
  }
}

void SerialBoardEstimator::activate() {
  link_->activate(connect_timeout_);
  active_ = true;
  activated_ns_ = board::BoardClient::monotonic_ns();
  if (log_)
    for (const auto& w : link_->take_warnings()) log_->warn(w);
  for (auto& e : estimators_) e.reset();
  board::BoardClient& c = link_->client();
  seen_ = c.stats().feedback;
  taken_ = c.has_feedback();
  if (taken_) take(c.feedback(), true);  // the handshake waited for one: the zero reference
}

Status SerialBoardEstimator::step(const StepContext&) {
  board::BoardClient& c = link_->client();
  const std::int64_t now = board::BoardClient::monotonic_ns();
  c.poll(now);
  if (!link_->has_driver()) {
    char last[320];
    if (c.state() == board::BoardClient::State::disconnected) {
      board::describe_last_received(c, now, last, sizeof last);
      std::snprintf(fault_.data(), fault_.size(), "board %s disconnected (%s); %s", device_.c_str(), c.io_error(), last);
      return Status::fault(fault_.data());
    }
    // By the board's clock: frames drained from a backlog are as old as they are.
    const std::int64_t age = c.has_feedback() ? c.feedback_age_ns(now) : now - activated_ns_;
    if (age * 1e-9 > feedback_timeout_) {
      board::describe_last_received(c, now, last, sizeof last);
      std::snprintf(fault_.data(), fault_.size(), "board %s: no FEEDBACK for %.0f ms (feedback_timeout %.0f ms); %s",
                    device_.c_str(), age * 1e-6, feedback_timeout_ * 1e3, last);
      return Status::fault(fault_.data());
    }
  }
  if (c.stats().feedback != seen_) {
    seen_ = c.stats().feedback;
    take(c.feedback(), !taken_);
    taken_ = true;
  }
  return Status::ok();
}

void SerialBoardEstimator::deactivate() {
  if (!active_) return;
  if (log_ && !link_->has_driver()) log_->info("board " + device_ + ": " + link_->client().summary());
  link_->deactivate();
  active_ = false;
}

}  // namespace servoflow
