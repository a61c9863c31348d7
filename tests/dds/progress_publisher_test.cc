// The progress publisher: what a subscriber sees of a run, and the checks
// that keep NaN and wrong sizes off the bus.
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cgda/dds/participant.h"
#include "cgda/dds/progress_publisher.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"
#include "domain_ids.h"

namespace cgda::dds {
namespace {

using namespace std::chrono_literals;
using testing::HasSubstr;

ActionModel iron_like() {
  ActionModel model;
  model.goals.resize(2, 4);
  model.goals << 0.1, 0.2, 0.3, -1.0,  //
      0.4, 0.5, 0.6, -30.0;
  model.feature_names = {"x", "y", "z", "fz"};
  return model;
}

StepRecord step(int goal, long evaluations, double fz) {
  StepRecord s;
  s.move.goal = goal;
  s.move.evaluations = evaluations;
  s.move.fitness = 0.25;
  s.move.joints_rad = {0.1, 0.2, 0.3};
  s.features = Eigen::Vector4d(0.4, 0.5, 0.6, fz);
  s.rit_s = 0.004;
  return s;
}

TEST(ProgressPublisher, PublishesModelStepsAndSummary) {
  ParticipantOptions options;
  options.domain_id = test_domain::kProgress;
  Participant host(options);
  Participant tool(options);
  const auto model = iron_like();
  Subscriber<msg::ActionModel> models(tool, std::string(topics::kActionModel), topics::qos_for(topics::kActionModel));
  Subscriber<msg::ExecutionProgress> progress(tool, std::string(topics::kProgress), topics::qos_for(topics::kProgress));
  Subscriber<msg::RunSummary> summaries(tool, std::string(topics::kSummary), topics::qos_for(topics::kSummary));

  ProgressPublisher publisher(host, "iron", "oet", model, Eigen::Vector4d(1, 1, 1, 300));
  publisher.publish_step(step(0, 10, -5));
  publisher.publish_step(step(1, 30, -29.5));
  EXPECT_EQ(publisher.steps(), 2);
  EXPECT_EQ(publisher.evaluations(), 40);
  RunSummaryRecord summary;
  summary.evaluations = 40;
  summary.fitness = 0.25;
  summary.discrepancy = 0.3;
  summary.goals_reached = 2;
  summary.mean_rit_s = 0.005;
  summary.median_rit_s = 0.004;
  summary.final_features = {{"x", 0.4, 0.4}, {"y", 0.5, 0.5}, {"z", 0.6, 0.6}, {"fz", -29.5, -30.0}};
  publisher.publish_summary(summary);

  const auto m = models.wait_for_newer(0, 10s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->data.action(), "iron");
  EXPECT_EQ(m->data.n(), 2);
  EXPECT_EQ(m->data.m(), 4);
  EXPECT_EQ(m->data.goals(), (std::vector<double>{0.1, 0.2, 0.3, -1.0, 0.4, 0.5, 0.6, -30.0}));  // row-major
  EXPECT_EQ(m->data.scales(), (std::vector<double>{1, 1, 1, 300}));
  EXPECT_EQ(m->data.feature_names(), (std::vector<std::string>{"x", "y", "z", "fz"}));

  std::uint64_t seen = 0;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (seen < 2 && std::chrono::steady_clock::now() < deadline) {
    seen = progress.wait_for_sample(seen, deadline - std::chrono::steady_clock::now());
  }
  ASSERT_EQ(seen, 2u);
  const auto last = progress.latest();
  EXPECT_EQ(last->data.step(), 2u);
  EXPECT_EQ(last->data.goal(), 2);  // the second goal, numbered 1..n as the console and the report
  EXPECT_EQ(last->data.n_goals(), 2);
  EXPECT_EQ(last->data.evaluations(), 40);
  EXPECT_EQ(last->data.step_evaluations(), 30);
  EXPECT_EQ(last->data.strategy(), "oet");
  EXPECT_DOUBLE_EQ(last->data.rit_s(), 0.004);
  EXPECT_EQ(last->data.features(), (std::vector<double>{0.4, 0.5, 0.6, -29.5}));

  const auto s = summaries.wait_for_newer(0, 10s);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->data.evaluations(), 40);
  // Every feature's final value and goal, by name, in model order.
  const auto& final_features = s->data.final_features();
  ASSERT_EQ(final_features.size(), 4u);
  EXPECT_EQ(final_features[3].name(), "fz");
  EXPECT_DOUBLE_EQ(final_features[3].value(), -29.5);
  EXPECT_DOUBLE_EQ(final_features[3].goal(), -30.0);
  EXPECT_EQ(final_features[0].name(), "x");
  EXPECT_DOUBLE_EQ(final_features[0].value(), 0.4);
  EXPECT_DOUBLE_EQ(s->data.discrepancy(), 0.3);
  EXPECT_EQ(s->data.goals_reached(), 2);
  EXPECT_DOUBLE_EQ(s->data.mean_rit_s(), 0.005);
  EXPECT_DOUBLE_EQ(s->data.median_rit_s(), 0.004);
}

// ROS 2 tools see the run with stock packages: std_msgs/String carrying the
// JSON line on rt/cgda/progress and rt/cgda/summary (`ros2 topic echo
// /cgda/summary`), transient-local so that a reader that joins after the
// run's end gets the summary and the whole progress (as `ros2 topic echo
// --qos-durability transient_local` would); a reader with ROS 2's default
// QoS (reliable, volatile) matches too and gets what comes after it joined.
TEST(ProgressPublisher, AlsoPublishesJsonLinesAsStdMsgsStringForRos2Tools) {
  ParticipantOptions options;
  options.domain_id = test_domain::kRos2Progress;
  Participant tool(options);
  // The host's side of discovery: when it has seen the live reader. A
  // volatile reader gets only what is written after the *writer* matched
  // it, and the reader's own match (wait_for_matched) can come first, so
  // the steps are published once the host has discovered the reader too.
  std::atomic<bool> host_sees_live{false};
  ParticipantOptions host_options = options;
  host_options.on_endpoint = [&](const DiscoveredEndpoint& e) {
    if (e.kind == DiscoveredEndpoint::Kind::reader && e.alive && !e.transient_local &&
        e.topic.find("cgda/progress") != std::string::npos)
      host_sees_live = true;
  };
  Participant host(host_options);
  // A ROS 2 node with default QoS, there from the start.
  Subscriber<ros2_msg::String> live(tool, std::string(topics::kRos2Progress), ros2::default_qos());
  ProgressPublisher publisher(host, "iron", "oet", iron_like(), Eigen::Vector4d(1, 1, 1, 300));
  ASSERT_TRUE(live.wait_for_matched(1, 10s));
  for (auto until = std::chrono::steady_clock::now() + 10s; !host_sees_live && std::chrono::steady_clock::now() < until;)
    std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(host_sees_live);
  // Fast DDS pairs the writer right after it tells of the discovery, in
  // the same thread: a moment covers it.
  std::this_thread::sleep_for(200ms);
  publisher.publish_step(step(0, 10, -5));
  publisher.publish_step(step(1, 30, -29.5));
  RunSummaryRecord summary;
  summary.evaluations = 40;
  summary.goals_reached = 2;
  summary.final_features = {{"x", 0.4, 0.4}, {"y", 0.5, 0.5}, {"z", 0.6, 0.6}, {"fz", -29.5, -30.0}};
  publisher.publish_summary(summary);

  // Late joiners, transient-local.
  Subscriber<ros2_msg::String> summaries(tool, std::string(topics::kRos2Summary), Qos{true, true, 1});
  std::vector<std::string> lines;
  std::mutex mutex;
  Subscriber<ros2_msg::String> progress(tool, std::string(topics::kRos2Progress), Qos{true, true, 100},
                                        [&](const Received<ros2_msg::String>& s) {
                                          std::lock_guard lock(mutex);
                                          lines.push_back(s.data.data());
                                        });
  EXPECT_EQ(type_name<ros2_msg::String>(), "std_msgs::msg::dds_::String_");
  const auto s = summaries.wait_for_newer(0, 10s);
  ASSERT_TRUE(s.has_value());
  const auto j = nlohmann::json::parse(s->data.data());
  EXPECT_EQ(j.at("evaluations").get<long>(), 40);
  EXPECT_EQ(j.at("goals_reached").get<int>(), 2);
  EXPECT_EQ(j.at("final_features")[3].at("name"), "fz");
  EXPECT_DOUBLE_EQ(j.at("final_features")[3].at("value").get<double>(), -29.5);

  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while ((progress.received() < 2 || live.received() < 2) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_EQ(progress.received(), 2u);
  {
    std::lock_guard lock(mutex);
    ASSERT_EQ(lines.size(), 2u);
    const auto second = nlohmann::json::parse(lines[1]);
    EXPECT_EQ(second.at("step").get<int>(), 2);
    EXPECT_EQ(second.at("evaluations").get<long>(), 40);
    EXPECT_EQ(second.at("features")[3].get<double>(), -29.5);
  }
  ASSERT_EQ(live.received(), 2u);
  EXPECT_EQ(nlohmann::json::parse(live.latest()->data.data()).at("step").get<int>(), 2);
}

TEST(ProgressPublisher, RefusesNaNAndWrongSizes) {
  ParticipantOptions options;
  options.domain_id = test_domain::kProgressChecks;
  Participant host(options);
  const auto model = iron_like();
  try {
    ProgressPublisher wrong_scales(host, "iron", "oet", model, Eigen::Vector2d(1, 300));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected 4 feature scales"));
  }
  auto bad_model = model;
  bad_model.goals(1, 3) = std::nan("");
  EXPECT_THROW(ProgressPublisher(host, "iron", "oet", bad_model), Error);

  ProgressPublisher publisher(host, "iron", "oet", model);
  auto nan_feature = step(0, 10, std::nan(""));
  try {
    publisher.publish_step(nan_feature);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("feature 'fz'"));
  }
  auto short_features = step(0, 10, 1);
  short_features.features = Eigen::Vector2d(1, 2);
  EXPECT_THROW(publisher.publish_step(short_features), Error);
  auto nan_rit = step(0, 10, 1);
  nan_rit.rit_s = INFINITY;
  EXPECT_THROW(publisher.publish_step(nan_rit), Error);
  EXPECT_EQ(publisher.steps(), 0);  // nothing was counted
  RunSummaryRecord summary;
  summary.final_features = {{"x", 0.4, 0.4}, {"y", 0.5, 0.5}, {"z", 0.6, 0.6}, {"fz", std::nan(""), -30.0}};
  try {
    publisher.publish_summary(summary);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("summary final value of 'fz'"));
  }
  summary.final_features[3] = {"force", -29.5, -30.0};
  try {
    publisher.publish_summary(summary);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("final feature 3 is 'force'; expected the action model's 'fz'"));
  }
  summary.final_features.pop_back();
  try {
    publisher.publish_summary(summary);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("the action model's 4 or none, found 3"));
  }
}

}  // namespace
}  // namespace cgda::dds
