// One DDS domain per test case (ctest runs them in parallel); plugins/ros2
// owns domains 60..69, 90 and 91 (docs/topics.md, "Domain ids used by the tests").
#pragma once

namespace cgda::ros2::test_domain {

inline constexpr int kConverges = 60;
inline constexpr int kTimesOut = 61;
inline constexpr int kRefuses = 62;
inline constexpr int kStale = 63;
inline constexpr int kNoRobot = 64;
inline constexpr int kBadJointStates = 65;
inline constexpr int kCameraAndWrench = 66;
inline constexpr int kPlugin = 67;
inline constexpr int kOetRun = 68;          // ros2_run_test.cc: a whole OET run, two processes
inline constexpr int kRosDomainId = 69;     // ros2_run_test.cc: the domain from ROS_DOMAIN_ID
inline constexpr int kResends = 90;         // beyond 60..69, which are full (docs/topics.md)
inline constexpr int kStopsTheWait = 91;    // apart from kNoRobot: ctest runs the two at once

}  // namespace cgda::ros2::test_domain
