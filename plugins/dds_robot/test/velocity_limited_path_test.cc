#include "velocity_limited_path.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cgda/error.h"

namespace cgda::dds_robot {
namespace {

TEST(VelocityLimitedPath, LongestJointSetsTheDuration) {
  const VelocityLimitedPath path({0.0, 1.0, -0.5}, {0.4, 0.8, -0.5}, 0.5);
  EXPECT_DOUBLE_EQ(path.duration_s(), 0.8);  // 0.4 rad at 0.5 rad/s
  EXPECT_EQ(path.at(-1), (std::vector<double>{0.0, 1.0, -0.5}));
  const auto mid = path.at(0.4);
  EXPECT_DOUBLE_EQ(mid[0], 0.2);
  EXPECT_DOUBLE_EQ(mid[1], 0.9);
  EXPECT_DOUBLE_EQ(mid[2], -0.5);
  EXPECT_EQ(path.at(0.8), path.target());
  EXPECT_EQ(path.at(100), path.target());
}

TEST(VelocityLimitedPath, NoJointFasterThanTheLimit) {
  const VelocityLimitedPath path({0.0, 0.0}, {1.0, -0.3}, 0.25);
  const double dt = 0.01;
  auto previous = path.at(0);
  for (double t = dt; t < path.duration_s() + 2 * dt; t += dt) {
    const auto now = path.at(t);
    for (std::size_t i = 0; i < now.size(); ++i) EXPECT_LE(std::abs(now[i] - previous[i]), 0.25 * dt + 1e-12);
    previous = now;
  }
}

TEST(VelocityLimitedPath, StandingStillTakesNoTime) {
  const VelocityLimitedPath path({0.3}, {0.3}, 1.0);
  EXPECT_EQ(path.duration_s(), 0);
  EXPECT_EQ(path.at(0), (std::vector<double>{0.3}));
}

TEST(VelocityLimitedPath, BadInputIsAnError) {
  EXPECT_THROW(VelocityLimitedPath({0.0}, {0.0, 1.0}, 1.0), Error);
  EXPECT_THROW(VelocityLimitedPath({0.0}, {1.0}, 0.0), Error);
  EXPECT_THROW(VelocityLimitedPath({0.0}, {std::nan("")}, 1.0), Error);
}

// With max_acceleration: a trapezoid in time along the same line; no joint
// accelerates (nor moves) faster than the limits, and it takes ramp time more.
TEST(VelocityLimitedPath, AccelerationLimitedTrapezoid) {
  const double v = 0.5, a = 2.0;
  const VelocityLimitedPath path({0.0, 0.0}, {1.0, -0.3}, v, a);
  EXPECT_NEAR(path.duration_s(), 1.0 / v + v / a, 1e-12);
  const double dt = 0.005;
  std::vector<double> previous = path.at(0), speed(2, 0.0);
  for (double t = dt; t < path.duration_s() + 2 * dt; t += dt) {
    const auto now = path.at(t);
    for (std::size_t i = 0; i < now.size(); ++i) {
      const double s = (now[i] - previous[i]) / dt;
      EXPECT_LE(std::abs(s), v + 1e-9);
      EXPECT_LE(std::abs(s - speed[i]), a * dt * 1.01 + 1e-9) << "t " << t;  // discrete: one step's worth
      speed[i] = s;
    }
    EXPECT_NEAR(now[1], -0.3 * now[0], 1e-12);  // on the line
    previous = now;
  }
  EXPECT_EQ(path.at(path.duration_s()), path.target());
  // A short way never reaches max_velocity: a triangle of 2 sqrt(d / a).
  const VelocityLimitedPath short_way({0.0}, {0.02}, v, a);
  EXPECT_NEAR(short_way.duration_s(), 2 * std::sqrt(0.02 / a), 1e-12);
  EXPECT_NEAR(short_way.at(short_way.duration_s() / 2)[0], 0.01, 1e-12);
  EXPECT_THROW(VelocityLimitedPath({0.0}, {1.0}, 1.0, -1.0), Error);
}

}  // namespace
}  // namespace cgda::dds_robot
