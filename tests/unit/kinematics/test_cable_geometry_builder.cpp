// build_cable_geometry and friends: lists -> geometry, identical to make_icasbot_geometry when fed
// its numbers, and errors that name the bad entry.
#include <kinematics/cable_geometry_builder.hpp>

#include <gtest/gtest.h>

#include <stdexcept>

using namespace servoflow::kinematics;

namespace {
std::vector<std::vector<double>> lists(const std::vector<Eigen::Vector3d>& v) {
  std::vector<std::vector<double>> out;
  for (const auto& p : v) out.push_back({p.x(), p.y(), p.z()});
  return out;
}
}  // namespace

TEST(CableGeometryBuilder, RoundTripsTheIcasbotGeometry) {
  const CableRobotGeometry g = make_icasbot_geometry();
  const CableRobotGeometry b = build_cable_geometry(lists(g.anchors), lists(g.platform_points), 0.015, ZAxis::kDown);
  ASSERT_EQ(b.cable_count(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(b.anchors[i], g.anchors[i]);
    EXPECT_EQ(b.platform_points[i], g.platform_points[i]);
  }
  const CableRobot r(b, icasbot_home_pose());
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.reference_lengths()[i], 0.9933, 5e-5);  // the assumed geometry, docs/papers.md
}

TEST(CableGeometryBuilder, ErrorsNameTheEntry) {
  const CableRobotGeometry g = make_icasbot_geometry();
  auto a = lists(g.anchors);
  a[3] = {0.1, 0.2};
  try {
    build_cable_geometry(a, lists(g.platform_points), 0.015, ZAxis::kDown);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("geometry.anchors[3]"), std::string::npos) << e.what();
  }
  a.pop_back();
  EXPECT_THROW(build_cable_geometry(a, lists(g.platform_points), 0.015, ZAxis::kDown), std::invalid_argument);
  EXPECT_THROW(build_cable_geometry(lists(g.anchors), lists(g.platform_points), 0.0, ZAxis::kDown), std::invalid_argument);
  EXPECT_THROW(parse_z_axis("sideways"), std::invalid_argument);
  EXPECT_EQ(parse_z_axis("up"), ZAxis::kUp);
  EXPECT_THROW(pose_from_list({0, 0, 1}, "p"), std::invalid_argument);
  EXPECT_EQ(pose_from_list({1, 2, 3, 4, 5, 6}, "p")[5], 6.0);
}
