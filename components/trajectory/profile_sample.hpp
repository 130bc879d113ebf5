#pragma once

namespace servoflow::trajectory {

// One sample of a scalar reference trajectory, as every profile in this family returns it.
// Units follow the profile's coordinate: rad, rad/s, rad/s², rad/s³ for a joint angle (m, m/s,
// m/s², m/s³ for a length). The jerk is there because model-based controllers of third-order
// actuators (the two-link paper's Eq. 16) and dτ/dt of the inverse dynamics need it; a profile
// that cannot give it leaves it 0. A plain aggregate so it can be copied into a message without
// conversion.
struct ProfileSample {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  double jerk = 0.0;
};

}  // namespace servoflow::trajectory
