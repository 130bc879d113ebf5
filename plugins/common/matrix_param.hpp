#pragma once
// Matrix parameters of the linear blocks (systems.*, estimator.kalman, estimator.luenberger):
// a YAML table [[a11, a12], [a21, a22]] as an Eigen matrix, one list per row.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "servoflow/sdk/block.hpp"

namespace servoflow {

// The table as a rows x columns matrix (0 x 0 when empty); throws ConfigError naming `what` and
// the row on ragged rows.
inline Eigen::MatrixXd table_matrix(const std::vector<std::vector<double>>& t, const char* what) {
  const std::size_t cols = t.empty() ? 0 : t.front().size();
  Eigen::MatrixXd m(t.size(), cols);
  for (std::size_t r = 0; r < t.size(); ++r) {
    if (t[r].size() != cols)
      throw ConfigError(std::string(what) + " row " + std::to_string(r) + " has " + std::to_string(t[r].size()) +
                        " numbers, row 0 has " + std::to_string(cols));
    for (std::size_t c = 0; c < cols; ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = t[r][c];
  }
  return m;
}

// A list as a vector.
inline Eigen::VectorXd list_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace servoflow
