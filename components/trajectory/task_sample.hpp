#pragma once

#include <Eigen/Core>

namespace servoflow::trajectory {

using TaskVector6 = Eigen::Matrix<double, 6, 1>;

// One sample of a task-space reference: pose X = (x, y, z, psi, theta, phi) in m and rad, its
// first and second time derivatives (Euler-angle rates, not omega). What the task-space paths of
// this family return; it maps field by field onto servoflow::TaskState.
struct TaskSample {
  TaskVector6 pose = TaskVector6::Zero();
  TaskVector6 twist = TaskVector6::Zero();
  TaskVector6 acceleration = TaskVector6::Zero();
};

}  // namespace servoflow::trajectory
