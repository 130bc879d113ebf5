#pragma once

namespace servoflow::trajectory {

// One sample of a scalar reference trajectory, as every profile in this family returns it.
// Units follow the profile's coordinate: rad, rad/s, rad/s² for a joint angle (m, m/s, m/s² for a
// length). A plain aggregate so it can be copied into a message without conversion.
struct ProfileSample {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

}  // namespace servoflow::trajectory
