// The generated types: names other vendors see, and exact round trips
// through CDR serialization (the bytes DDS puts on the wire).
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "cgda/dds/json.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/types.h"

namespace cgda::dds {
namespace {

template <class T>
T round_trip(const T& in) {
  PubSubType<T> type;
  T copy = in;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  EXPECT_TRUE(type.serialize(&copy, &payload));
  EXPECT_GT(payload.length, 0u);
  T out;
  EXPECT_TRUE(type.deserialize(&payload, &out));
  return out;
}

TEST(DdsTypes, NamesAreTheIdlModulePaths) {
  EXPECT_EQ(type_name<msg::JointState>(), "cgda::msg::JointState");
  EXPECT_EQ(type_name<msg::JointCommand>(), "cgda::msg::JointCommand");
  EXPECT_EQ(type_name<msg::Wrench>(), "cgda::msg::Wrench");
  EXPECT_EQ(type_name<msg::Image>(), "cgda::msg::Image");
  EXPECT_EQ(type_name<msg::FeatureVector>(), "cgda::msg::FeatureVector");
  EXPECT_EQ(type_name<msg::ExecutionProgress>(), "cgda::msg::ExecutionProgress");
  EXPECT_EQ(type_name<msg::RunSummary>(), "cgda::msg::RunSummary");
  EXPECT_EQ(type_name<msg::ActionModel>(), "cgda::msg::ActionModel");
}

TEST(DdsTypes, JointStateRoundTripsExactly) {
  msg::JointState in;
  in.stamp(to_stamp(std::chrono::system_clock::time_point(std::chrono::nanoseconds(1'700'000'000'123'456'789))));
  in.part("rightArm");
  in.names({"r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"});
  in.positions({0.1, -std::numeric_limits<double>::min(), 1.0 / 3.0});
  in.velocities({0, 0.5, -0.25});
  in.command_id(0xFFFF'FFFF'FFFFull);
  const auto out = round_trip(in);
  EXPECT_EQ(out, in);
  EXPECT_EQ(out.stamp().sec(), 1'700'000'000);
  EXPECT_EQ(out.stamp().nanosec(), 123'456'789u);
  EXPECT_EQ(out.positions()[2], 1.0 / 3.0);  // bit-exact
}

TEST(DdsTypes, EveryTypeRoundTrips) {
  msg::JointCommand command;
  command.part("leftArm");
  command.id(42);
  command.move(5);
  command.names({"l_elbow_pitch"});
  command.positions({-0.7});
  command.max_velocity(0.35);
  EXPECT_EQ(round_trip(command), command);

  msg::Wrench wrench;
  wrench.frame("jr3");
  wrench.fx(1);
  wrench.fy(-2);
  wrench.fz(-30.5);
  wrench.tx(0.1);
  wrench.ty(0.2);
  wrench.tz(-0.3);
  EXPECT_EQ(round_trip(wrench), wrench);

  msg::FeatureVector features;
  features.names({"painted_percent"});
  features.values({42.1875});
  EXPECT_EQ(round_trip(features), features);

  msg::ExecutionProgress progress;
  progress.action("paint");
  progress.strategy("oet");
  progress.step(3);
  progress.goal(2);
  progress.n_goals(13);
  progress.evaluations(150);
  progress.step_evaluations(50);
  progress.fitness(3.5);
  progress.rit_s(0.02);
  progress.feature_names({"painted_percent"});
  progress.features({12.5});
  EXPECT_EQ(round_trip(progress), progress);

  msg::RunSummary summary;
  summary.action("iron");
  summary.strategy("fte");
  summary.evaluations(3010);
  summary.discrepancy(0.7);
  summary.goals_reached(9);
  summary.n_goals(9);
  msg::FinalFeature fz;
  fz.name("fz");
  fz.value(-29.5);
  fz.goal(-30.0);
  summary.final_features({fz});
  summary.median_rit_s(2.5);
  EXPECT_EQ(round_trip(summary), summary);
  ASSERT_EQ(round_trip(summary).final_features().size(), 1u);
  EXPECT_EQ(round_trip(summary).final_features()[0].name(), "fz");

  msg::ActionModel model;
  model.action("iron");
  model.feature_names({"x", "y", "z", "fz"});
  model.scales({1, 1, 1, 300});
  model.n(2);
  model.m(4);
  model.goals({0.1, 0.2, 0.3, -1, 0.4, 0.5, 0.6, -30});
  EXPECT_EQ(round_trip(model), model);
}

TEST(DdsTypes, CameraFrameRoundTrips) {
  msg::Image in;
  in.width(640);
  in.height(480);
  in.encoding("rgb8");
  std::vector<uint8_t> data(640 * 480 * 3);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 7 + i / 640);
  in.data(data);
  const auto out = round_trip(in);
  ASSERT_EQ(out.data().size(), data.size());
  EXPECT_EQ(out, in);
}

TEST(DdsTypes, StampsSplitSecondsAndNanoseconds) {
  using namespace std::chrono;
  const auto t = system_clock::time_point(seconds(12) + nanoseconds(5));
  const auto stamp = to_stamp(t);
  EXPECT_EQ(stamp.sec(), 12);
  EXPECT_EQ(stamp.nanosec(), 5u);
  EXPECT_DOUBLE_EQ(to_seconds(stamp), 12.000000005);
  const auto before = to_stamp(system_clock::time_point(-nanoseconds(1)));
  EXPECT_EQ(before.sec(), -1);
  EXPECT_EQ(before.nanosec(), 999'999'999u);
}

TEST(DdsTypes, JsonNamesTheIdlFieldsAndHidesPixels) {
  msg::Image image;
  image.width(2);
  image.height(1);
  image.encoding("rgb8");
  image.data({1, 2, 3, 4, 5, 6});
  const nlohmann::json j = image;
  EXPECT_EQ(j.at("width"), 2);
  EXPECT_EQ(j.at("encoding"), "rgb8");
  EXPECT_EQ(j.at("data_bytes"), 6);
  EXPECT_FALSE(j.contains("data"));

  msg::FeatureVector features;
  features.names({"a", "b"});
  features.values({1.5, std::nan("")});
  const nlohmann::json f = features;
  EXPECT_EQ(f.at("values")[0], 1.5);
  EXPECT_TRUE(f.at("values")[1].is_null());  // JSON has no NaN

  // The final features: a list of {name, value, goal}, empty when the run
  // made no motor execution; a non-finite number is null.
  msg::RunSummary summary;
  EXPECT_EQ(nlohmann::json(summary).at("final_features"), nlohmann::json::array());
  msg::FinalFeature a;
  a.name("a");
  a.value(87.5);
  a.goal(std::nan(""));
  summary.final_features({a});
  const nlohmann::json s = summary;
  ASSERT_EQ(s.at("final_features").size(), 1u);
  EXPECT_EQ(s.at("final_features")[0].at("name"), "a");
  EXPECT_EQ(s.at("final_features")[0].at("value"), 87.5);
  EXPECT_TRUE(s.at("final_features")[0].at("goal").is_null());
}

}  // namespace
}  // namespace cgda::dds
