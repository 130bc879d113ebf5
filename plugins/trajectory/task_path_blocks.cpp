// trajectory.parabola and trajectory.waypoints; see task_path_blocks.hpp.

#include "task_path_blocks.hpp"

#include <cmath>
#include <stdexcept>

namespace servoflow {

namespace {
void write(const trajectory::TaskSample& s, TaskState& out) {
  out.pose = s.pose;
  out.twist = s.twist;
  out.acceleration = s.acceleration;
}
}  // namespace

void ParabolaBlock::declare_params(ParamSchema& s) {
  s.add("duration", &config_.duration, "length of the path (the paper's 5.69 s); held after", "s");
  s.add("x_travel_cm", &config_.x_travel_cm, "the 5 of 5/5.69: x travel over the path, cm (u = x_travel_cm t / duration)");
  s.add("z_offset_cm", &config_.z_offset_cm, "the 85 of Eq. (20), cm (z = scale (u^2 + z_offset_cm))");
  s.add("scale", &config_.scale, "m per cm (the paper's 0.01)", "m");
  s.add("start_time", &config_.start_time, "the path starts here; the start pose is held before", "s");
  s.add("z_axis", &z_axis_, "down: z as printed (+0.85 -> +1.10 m); up: z negated (interpretation.md)").one_of({"down", "up"});
}

void ParabolaBlock::configure(ConfigureContext& ctx) {
  config_.z_up = z_axis_ == "up";
  try {
    path_.emplace(config_);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  ctx.output("reference", out_, 6, "m,rad", "desired pose, twist, acceleration (Eq. 20)");
}

Status ParabolaBlock::step(const StepContext& ctx) {
  write(path_->sample(ctx.t), out_.value());
  return Status::ok();
}

void WaypointsBlock::declare_params(ParamSchema& s) {
  s.add("times", &times_, "time of each waypoint, strictly increasing; held outside", "s");
  s.add("points", &points_, "one pose [x, y, z, psi, theta, phi] per waypoint", "m, rad");
  s.add("blend", &blend_, "stop: rest at every waypoint; smooth: pass interior waypoints without stopping")
      .one_of({"stop", "smooth"});
}

void WaypointsBlock::configure(ConfigureContext& ctx) {
  trajectory::WaypointPathConfig c;
  c.times = times_;
  c.blend = blend_ == "smooth" ? trajectory::WaypointBlend::kSmooth : trajectory::WaypointBlend::kStop;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (points_[i].size() != 6)
      throw ConfigError("points[" + std::to_string(i) + "]: expected 6 numbers [x, y, z, psi, theta, phi], got " +
                        std::to_string(points_[i].size()));
    c.points.push_back(Eigen::Map<const trajectory::TaskVector6>(points_[i].data()));
  }
  try {
    path_.emplace(std::move(c));
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  ctx.output("reference", out_, 6, "m,rad", "desired pose, twist, acceleration");
}

Status WaypointsBlock::step(const StepContext& ctx) {
  write(path_->sample(ctx.t), out_.value());
  return Status::ok();
}

}  // namespace servoflow
