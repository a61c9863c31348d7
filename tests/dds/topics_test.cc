// Topic names and the QoS the project gives each (docs/topics.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cgda/dds/topics.h"
#include "cgda/error.h"

namespace cgda::dds {
namespace {

using testing::HasSubstr;

TEST(DdsTopics, NamesFollowTheScheme) {
  EXPECT_EQ(topics::joint_state("teo", "rightArm"), "teo/rightArm/state");
  EXPECT_EQ(topics::joint_command("teo", "leftArm"), "teo/leftArm/command");
  EXPECT_EQ(topics::wrench("teo", "jr3"), "teo/jr3/wrench");
  EXPECT_EQ(topics::image("teo", "camera"), "teo/camera/rgb");
  EXPECT_EQ(topics::kProgress, "cgda/progress");
  EXPECT_EQ(topics::kSummary, "cgda/summary");
  EXPECT_EQ(topics::kActionModel, "cgda/action_model");
}

TEST(DdsTopics, BadSegmentsAreErrors) {
  try {
    topics::joint_state("teo", "right/arm");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("body part"));
    EXPECT_THAT(e.what(), HasSubstr("'right/arm'"));
  }
  EXPECT_THROW(topics::wrench("", "jr3"), Error);
  EXPECT_THROW(topics::image("teo", "cam era"), Error);
}

TEST(DdsTopics, QosPerTopic) {
  EXPECT_EQ(topics::qos_for("teo/rightArm/command"), Qos::command());
  EXPECT_EQ(topics::qos_for("teo/rightArm/state"), Qos::sensor());
  EXPECT_EQ(topics::qos_for("teo/camera/rgb"), Qos::sensor());
  EXPECT_EQ(topics::qos_for("cgda/progress"), Qos::latched(topics::kProgressDepth));
  EXPECT_EQ(topics::qos_for("cgda/summary"), Qos::latched(1));
  EXPECT_EQ(topics::qos_for("cgda/action_model"), Qos::latched(1));
  // Their std_msgs/String twins for ROS 2's tools keep the same semantics.
  EXPECT_EQ(topics::qos_for("rt/cgda/progress"), Qos::latched(topics::kProgressDepth));
  EXPECT_EQ(topics::qos_for("rt/cgda/summary"), Qos::latched(1));
  EXPECT_TRUE(Qos::command().reliable);
  EXPECT_FALSE(Qos::command().transient_local);
  EXPECT_FALSE(Qos::sensor().reliable);
  EXPECT_EQ(Qos::sensor().depth, 1);
}

}  // namespace
}  // namespace cgda::dds
