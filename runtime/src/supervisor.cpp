#include "supervisor.hpp"

#include <cmath>
#include <cstdio>

namespace servoflow {

std::string ms_text(std::int64_t ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", static_cast<double>(ns) * 1e-6);
  return b;
}

namespace {

std::string s_text(std::int64_t ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f s", static_cast<double>(ns) * 1e-9);
  return b;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string bound_text(std::int64_t max_age_ns, bool is_default) {
  return "max_age " + ms_text(max_age_ns) + (is_default ? " (the drivers' default)" : "");
}

}  // namespace

std::string stale_message(const StaleFacts& f) {
  std::string m = "input '" + f.port + "' (" + f.topic + ") of '" + f.reader_node + "' went stale at t = " + s_text(f.now_ns) +
                  ": ";
  if (f.remote) {
    m += "its last sample (seq " + std::to_string(f.seq) + ") arrived " + ms_text(f.age_ns) + " before, at t = " +
         s_text(f.heard_at_ns) + " of this run";
  } else {
    m += "its last sample (seq " + std::to_string(f.seq) + ", stamped t = " + s_text(f.stamp_ns) + ") is " + ms_text(f.age_ns) +
         " old";
  }
  m += "; " + bound_text(f.max_age_ns, f.max_age_default) + ". Its writer: node '" + f.writer.node + "'";
  m += f.writer.process.empty() ? " in this process" : " of process '" + f.writer.process + "'";
  if (f.remote) {
    m += f.writer.dds.empty() ? " (not seen by DDS discovery)" : " (" + f.writer.dds + ")";
    if (!f.ended.empty()) {
      m += ", whose process announced that its run " + f.ended;
    } else {
      m += " went silent";
      std::string dds;
      if (f.not_alive_writers > 0) dds += "liveliness lost";
      if (f.deadlines_missed > 0)
        dds += (dds.empty() ? "" : ", ") + std::to_string(f.deadlines_missed) + " deadline(s) missed";
      if (f.matched_writers == 0) dds += (dds.empty() ? "" : ", ") + std::string("no writer matched");
      if (!dds.empty()) m += " (DDS: " + dds + ")";
    }
  } else if (!f.writer.host.empty()) {
    m += " on host " + f.writer.host;
  }
  return m;
}

std::string gap_message(const GapFacts& f) {
  return "the loop stalled for " + ms_text(f.gap_ns) + " before t = " + s_text(f.now_ns) + " (" +
         std::to_string(f.skipped_ticks) + " ticks of " + ms_text(f.base_period_ns) + " skipped), longer than max_age " +
         ms_text(f.max_age_ns) + " of input '" + f.port + "' (" + f.topic + ", written by node '" + f.writer_node +
         "') of driver '" + f.driver + "'" + (f.host.empty() ? "" : " on host " + f.host) +
         ": this process was stopped, suspended or starved, and what the driver would send now is that old";
}

DriverGuards::DriverGuards(const GuardsSpec& spec, std::string node, int channels, std::int64_t period_ns)
    : spec_(spec), node_(std::move(node)), period_s_(static_cast<double>(period_ns) * 1e-9) {
  if (spec.saturation.on) {
    const int steps = std::max(1, static_cast<int>(std::ceil(static_cast<double>(spec.saturation.window_ns) /
                                                                  static_cast<double>(period_ns) - 1e-9)));
    saturation_ = std::make_unique<safety::SaturationGuard>(channels, spec.saturation.level, steps, spec.saturation.fraction);
  }
  if (spec.stall.on)
    stall_ = std::make_unique<safety::StallGuard>(channels, spec.stall.min_command, spec.stall.min_motion,
                                                  static_cast<double>(spec.stall.for_ns) * 1e-9);
  if (spec.following_error.on)
    following_ = std::make_unique<safety::FollowingErrorGuard>(channels, spec.following_error.max,
                                                              static_cast<double>(spec.following_error.for_ns) * 1e-9);
}

bool DriverGuards::update(double t, const ActuatorCommand& applied, const JointState* stall_measured,
                          const JointState* reference, const JointState* follow_measured, std::string& fault) {
  const int n = static_cast<int>(applied.value.size());
  if (saturation_) {
    const int ch = saturation_->update(applied.value.data(), n);
    if (ch >= 0) {
      const double sat = saturation_->saturated_steps(ch) * period_s_;
      const double window = saturation_->window_steps() * period_s_;
      fault = "guard saturation of driver '" + node_ + "': channel " + std::to_string(ch) + " at |applied| >= " +
              num(saturation_->level()) + " for " + num(sat) + " s of the last " + num(window) + " s (" +
              num(100.0 * sat / window) + " %, limit " + num(100.0 * saturation_->fraction()) + " %); last value " +
              num(saturation_->last(ch));
      return false;
    }
  }
  if (stall_ && stall_measured && stall_measured->position.size() >= n) {
    const int ch = stall_->update(t, applied.value.data(), stall_measured->position.data(), n);
    if (ch >= 0) {
      fault = "guard stall of driver '" + node_ + "': channel " + std::to_string(ch) + " commanded |" +
              num(stall_->min_abs_command(ch)) + " .. " + num(stall_->max_abs_command(ch)) + "| (>= " +
              num(stall_->min_command()) + ") for " + num(stall_->commanded_for(ch, t)) + " s, but " + spec_.stall.measured +
              " moved " + num(stall_->moved(ch)) + " (less than min_motion " + num(stall_->min_motion()) +
              ") in that time; last command " + num(stall_->last_command(ch));
      return false;
    }
  }
  if (following_ && reference && follow_measured && reference->position.size() >= n && follow_measured->position.size() >= n) {
    const int ch = following_->update(t, reference->position.data(), follow_measured->position.data(), n);
    if (ch >= 0) {
      fault = "guard following_error of driver '" + node_ + "': channel " + std::to_string(ch) + ": |reference - measured| = " +
              num(std::abs(following_->error(ch))) + " > max " + num(following_->max()) + " for " +
              num(following_->over_for(ch, t)) + " s (for " + num(following_->for_s()) + " s); reference " +
              num(following_->reference(ch)) + " (" + spec_.following_error.reference + "), measured " +
              num(following_->measured(ch)) + " (" + spec_.following_error.measured + "), peak error " +
              num(following_->peak(ch));
      return false;
    }
  }
  return true;
}

}  // namespace servoflow
