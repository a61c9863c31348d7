// ROS 2's wire conventions (cgda/dds/ros2.h): the DDS type names a ROS 2
// node registers, CDR round trips of the standard messages, topic names
// with the "rt" prefix and ROS 2's naming rules, ROS_DOMAIN_ID.
#include <cstdlib>
#include <limits>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/config.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/run_publisher.h"
#include "cgda/error.h"

namespace cgda::dds {
namespace {

using testing::HasSubstr;

template <class T>
T round_trip(const T& in) {
  PubSubType<T> type;
  T copy = in;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(type.serialize(&copy, &payload));
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(Ros2Types, NamesAreTheOnesRos2Registers) {
  EXPECT_EQ(type_name<ros2_msg::JointState>(), "sensor_msgs::msg::dds_::JointState_");
  EXPECT_EQ(type_name<ros2_msg::Image>(), "sensor_msgs::msg::dds_::Image_");
  EXPECT_EQ(type_name<ros2_msg::WrenchStamped>(), "geometry_msgs::msg::dds_::WrenchStamped_");
  EXPECT_EQ(type_name<ros2_msg::JointTrajectory>(), "trajectory_msgs::msg::dds_::JointTrajectory_");
  EXPECT_EQ(type_name<ros2_msg::String>(), "std_msgs::msg::dds_::String_");
}

TEST(Ros2Types, MessagesRoundTripExactly) {
  ros2_msg::JointState state;
  state.header().stamp(ros2::to_time(std::chrono::system_clock::time_point(std::chrono::nanoseconds(1'700'000'000'123'456'789))));
  state.header().frame_id("base_link");
  state.name({"a", "b"});
  state.position({1.0 / 3.0, -std::numeric_limits<double>::min()});
  state.velocity({0.5, 0});
  const auto s = round_trip(state);
  EXPECT_EQ(s, state);
  EXPECT_EQ(s.header().stamp().sec(), 1'700'000'000);
  EXPECT_EQ(s.header().stamp().nanosec(), 123'456'789u);
  EXPECT_TRUE(s.effort().empty());

  ros2_msg::JointTrajectory trajectory;
  trajectory.joint_names({"a", "b"});
  ros2_msg::JointTrajectoryPoint point;
  point.positions({0.25, -0.5});
  point.time_from_start(ros2::to_duration(1.75));
  trajectory.points({point, point});
  const auto t = round_trip(trajectory);
  EXPECT_EQ(t, trajectory);
  EXPECT_EQ(t.points()[1].time_from_start().sec(), 1);
  EXPECT_EQ(t.points()[1].time_from_start().nanosec(), 750'000'000u);

  ros2_msg::Image image;
  image.height(2);
  image.width(3);
  image.encoding("bgr8");
  image.step(9);
  image.data(std::vector<std::uint8_t>(18, 7));
  EXPECT_EQ(round_trip(image), image);

  ros2_msg::WrenchStamped wrench;
  wrench.wrench().force().z(-30.5);
  wrench.wrench().torque().x(0.125);
  EXPECT_EQ(round_trip(wrench), wrench);
}

TEST(Ros2Names, TopicsGetTheRtPrefixAndFollowRos2Rules) {
  EXPECT_EQ(ros2::wire_topic("/joint_states"), "rt/joint_states");
  EXPECT_EQ(ros2::wire_topic("joint_states"), "rt/joint_states");
  EXPECT_EQ(ros2::wire_topic("/joint_trajectory_controller/joint_trajectory"),
            "rt/joint_trajectory_controller/joint_trajectory");
  EXPECT_EQ(ros2::ros_topic("rt/joint_states"), "/joint_states");
  EXPECT_EQ(ros2::ros_topic("teo/rightArm/state"), std::nullopt);
  for (const char* bad : {"", "/", "/a//b", "/a/", "~/x", "/{node}/x", "/1st", "/a b", "/a-b"}) {
    try {
      ros2::wire_topic(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr(std::string("ROS 2 topic name '") + bad + "'"));
    }
  }
}

// A run's participant (cgda-host's, and cgda-view's that follows it): the
// config's [dds] table, and ROS_DOMAIN_ID only when the robot is ROS 2's.
TEST(Ros2Names, ARunSharesTheDomainOfItsRos2RobotOnly) {
  ::unsetenv("CGDA_DOMAIN");
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  const Config ros2_robot = Config::parse("[robot]\nplugin = \"ros2\"\n", "ros2.toml");
  const Config teo_robot = Config::parse("[robot]\nplugin = \"teo\"\n", "teo.toml");
  const Config named = Config::parse("[dds]\ndomain = 9\nname = \"mine\"\n[robot]\nplugin = \"ros2\"\n", "n.toml");
  EXPECT_EQ(dds::run_participant_options(ros2_robot, "cgda_host").domain_id, 42);
  EXPECT_EQ(dds::run_participant_options(ros2_robot, "cgda_host").name, "cgda_host");
  EXPECT_EQ(dds::run_participant_options(teo_robot, "cgda_host").domain_id, std::nullopt);
  EXPECT_EQ(dds::run_participant_options(named, "cgda_host").domain_id, 9);
  EXPECT_EQ(dds::run_participant_options(named, "cgda_host").name, "mine");
  ::unsetenv("ROS_DOMAIN_ID");
}

TEST(Ros2Names, RosDomainIdCountsWhenCgdaDomainIsUnset) {
  ::unsetenv("CGDA_DOMAIN");
  ::unsetenv("ROS_DOMAIN_ID");
  EXPECT_EQ(ros2::resolve_domain_id(std::nullopt), 0);
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(ros2::resolve_domain_id(std::nullopt), 42);
  EXPECT_EQ(ros2::resolve_domain_id(7), 7);
  ::setenv("CGDA_DOMAIN", "3", 1);
  EXPECT_EQ(ros2::resolve_domain_id(std::nullopt), 3);
  ::unsetenv("CGDA_DOMAIN");
  ::setenv("ROS_DOMAIN_ID", "x1", 1);
  EXPECT_THROW(
      {
        try {
          ros2::resolve_domain_id(std::nullopt);
        } catch (const Error& e) {
          EXPECT_THAT(e.what(), HasSubstr("ROS_DOMAIN_ID"));
          throw;
        }
      },
      Error);
  ::unsetenv("ROS_DOMAIN_ID");
}

}  // namespace
}  // namespace cgda::dds
