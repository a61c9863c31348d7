// cgda-echo against publishers in this process (host loopback): samples as
// JSON lines, the topic list, a late join to latched progress, errors.
#include <atomic>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cgda/dds/participant.h"
#include "cgda/dds/progress_publisher.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/topics.h"
#include "domain_ids.h"
#include "process_helpers.h"

namespace cgda::dds {
namespace {

using namespace std::chrono_literals;
using testing::HasSubstr;

const std::string kEcho = CGDA_ECHO;

std::vector<nlohmann::json> json_lines(const std::string& output) {
  std::vector<nlohmann::json> out;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

Participant make(int domain) {
  ParticipantOptions options;
  options.domain_id = domain;
  options.name = "echo_test";
  return Participant(options);
}

// Writes a sample every 20 ms until destroyed.
template <class T>
class Stream {
 public:
  Stream(const Participant& p, const std::string& topic, T sample)
      : publisher_(p, topic, topics::qos_for(topic)), sample_(std::move(sample)), thread_([this] {
          while (!stop_) {
            sample_.stamp(now_stamp());
            publisher_.write(sample_);
            std::this_thread::sleep_for(20ms);
          }
        }) {}
  ~Stream() {
    stop_ = true;
    thread_.join();
  }

 private:
  Publisher<T> publisher_;
  T sample_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(CgdaEcho, HelpNamesTheModes) {
  const auto result = test::run(kEcho + " --help", 10);
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_THAT(result.output, HasSubstr("--list"));
  EXPECT_THAT(result.output, HasSubstr("--count"));
  EXPECT_THAT(result.output, HasSubstr("--duration"));
  const auto neither = test::run(kEcho, 10);
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_THAT(neither.output, HasSubstr("either --list or a TOPIC"));
}

TEST(CgdaEcho, PrintsSamplesOfOneTopic) {
  auto p = make(test_domain::kEchoSamples);
  msg::Wrench wrench;
  wrench.frame("jr3");
  wrench.fz(-29.5);
  Stream<msg::Wrench> stream(p, topics::wrench("teo", "jr3"), wrench);
  const auto result =
      test::run(kEcho + " teo/jr3/wrench --count 3 --duration 10 --domain " + std::to_string(test_domain::kEchoSamples));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const auto lines = json_lines(result.output);
  ASSERT_EQ(lines.size(), 3u);
  for (const auto& j : lines) {
    EXPECT_EQ(j.at("frame"), "jr3");
    EXPECT_EQ(j.at("fz"), -29.5);
    EXPECT_GT(j.at("stamp").at("sec").get<long>(), 0);
  }
}

TEST(CgdaEcho, ListsTopicsWithTheirTypes) {
  auto p = make(test_domain::kEchoList);
  msg::Image image;
  image.width(4);
  image.height(2);
  image.encoding("rgb8");
  image.data(std::vector<uint8_t>(4 * 2 * 3, 128));
  Stream<msg::Image> camera(p, topics::image("teo", "camera"), image);
  Stream<msg::JointState> arm(p, topics::joint_state("teo", "rightArm"), msg::JointState{});
  const auto result =
      test::run(kEcho + " --list --count 2 --duration 10 --domain " + std::to_string(test_domain::kEchoList));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_THAT(result.output, HasSubstr("teo/camera/rgb\tcgda::msg::Image\t1 writer(s)"));
  EXPECT_THAT(result.output, HasSubstr("teo/rightArm/state\tcgda::msg::JointState\t1 writer(s)"));
  EXPECT_THAT(result.output, HasSubstr("best-effort volatile"));
  EXPECT_THAT(result.output, HasSubstr("2 topic(s) on DDS domain " + std::to_string(test_domain::kEchoList)));
}

TEST(CgdaEcho, LateJoinerSeesTheRunSoFar) {
  auto p = make(test_domain::kEchoLatched);
  ActionModel model;
  model.goals = Eigen::MatrixXd{{1.0}, {2.0}, {3.0}};
  model.feature_names = {"painted_percent"};
  ProgressPublisher progress(p, "paint", "oet", model);
  for (int j = 0; j < 3; ++j) {
    StepRecord step;
    step.move.goal = j;
    step.move.evaluations = 10;
    step.move.fitness = 0.5;
    step.features = Eigen::VectorXd::Constant(1, 10.0 * (j + 1));
    step.rit_s = 0.01;
    progress.publish_step(step);
  }
  progress.publish_summary({30, 0.5, 12.25, 3, {{"painted_percent", 30.0, 3.0}}, 0.02, 0.01, true, ""});
  const std::string d = " --duration 10 --domain " + std::to_string(test_domain::kEchoLatched);

  const auto steps = test::run(kEcho + " cgda/progress --count 3" + d);
  ASSERT_EQ(steps.exit_code, 0) << steps.output;
  const auto lines = json_lines(steps.output);
  ASSERT_EQ(lines.size(), 3u);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(lines[static_cast<std::size_t>(j)].at("goal"), j + 1);  // goals are numbered 1..n
    EXPECT_EQ(lines[static_cast<std::size_t>(j)].at("evaluations"), 10 * (j + 1));
    EXPECT_EQ(lines[static_cast<std::size_t>(j)].at("features")[0], 10.0 * (j + 1));
  }

  const auto summary = test::run(kEcho + " cgda/summary --count 1" + d);
  ASSERT_EQ(summary.exit_code, 0) << summary.output;
  const auto s = json_lines(summary.output).at(0);
  EXPECT_EQ(s.at("discrepancy"), 12.25);
  ASSERT_EQ(s.at("final_features").size(), 1u);
  EXPECT_EQ(s.at("final_features")[0].at("name"), "painted_percent");
  EXPECT_EQ(s.at("final_features")[0].at("value"), 30.0);
  EXPECT_EQ(s.at("final_features")[0].at("goal"), 3.0);
  EXPECT_EQ(s.at("n_goals"), 3);
  EXPECT_EQ(s.at("mean_rit_s"), 0.02);
  EXPECT_EQ(s.at("median_rit_s"), 0.01);

  const auto action = test::run(kEcho + " cgda/action_model --count 1" + d);
  ASSERT_EQ(action.exit_code, 0) << action.output;
  const auto a = json_lines(action.output).at(0);
  EXPECT_EQ(a.at("goals"), (nlohmann::json{1.0, 2.0, 3.0}));
  EXPECT_EQ(a.at("n"), 3);
  EXPECT_EQ(a.at("m"), 1);
}

TEST(CgdaEcho, NoWriterIsAnErrorNamingTheTopic) {
  const auto result = test::run(kEcho + " teo/nobody/state --count 1 --duration 1 --domain " +
                                std::to_string(test_domain::kEchoNobody));
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_THAT(result.output, HasSubstr("no writer of 'teo/nobody/state' discovered on DDS domain " +
                                       std::to_string(test_domain::kEchoNobody)));
}

// A misspelt topic: a warning within a few seconds that names the domain and
// the topics there are, instead of a silent wait.
TEST(CgdaEcho, WarnsSoonWhenNoWriterOfTheTopicIsDiscovered) {
  auto p = make(test_domain::kEchoNoWriterYet);
  Stream<msg::Wrench> stream(p, topics::wrench("teo", "jr3"), msg::Wrench{});
  const auto start = std::chrono::steady_clock::now();
  const auto result = test::run(kEcho + " teo/jr3/wrenc --duration 6 --domain " +
                                    std::to_string(test_domain::kEchoNoWriterYet),
                                20);
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.exit_code, 1) << result.output;
  EXPECT_THAT(result.output, HasSubstr("no writer of 'teo/jr3/wrenc' on DDS domain " +
                                       std::to_string(test_domain::kEchoNoWriterYet) +
                                       " yet; known topics: teo/jr3/wrench\n"));
  EXPECT_LT(took_s, 12.0);
}

// The domain: --domain, else the --config [dds] domain, else CGDA_DOMAIN, else 0.
TEST(CgdaEcho, DomainFlagBeatsTheConfigWhichBeatsTheEnvironment) {
  const int here = test_domain::kEchoDomainFlag, elsewhere = test_domain::kEchoDomainEnv;
  auto p = make(here);
  Stream<msg::Wrench> stream(p, topics::wrench("teo", "jr3"), msg::Wrench{});
  const std::string dir = ::testing::TempDir();
  const std::string here_toml = dir + "/echo_domain_here.toml", elsewhere_toml = dir + "/echo_domain_elsewhere.toml";
  std::ofstream(here_toml) << "[dds]\ndomain = " << here << "\n";
  std::ofstream(elsewhere_toml) << "[dds]\ndomain = " << elsewhere << "\n";
  const std::string echo = kEcho + " teo/jr3/wrench --count 1 --duration 10";
  const auto env = [](int d) { return "CGDA_DOMAIN=" + std::to_string(d) + " "; };
  const auto flag = test::run(env(elsewhere) + echo + " --domain " + std::to_string(here));
  EXPECT_EQ(flag.exit_code, 0) << flag.output;
  const auto from_env = test::run(env(here) + echo);
  EXPECT_EQ(from_env.exit_code, 0) << from_env.output;
  const auto config = test::run(env(elsewhere) + echo + " --config " + here_toml);
  EXPECT_EQ(config.exit_code, 0) << config.output;
  const auto flag_over_config = test::run(env(elsewhere) + echo + " --config " + elsewhere_toml + " -d " +
                                          std::to_string(here));
  EXPECT_EQ(flag_over_config.exit_code, 0) << flag_over_config.output;
  const auto bad = test::run(kEcho + " --list --domain 233");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.output, HasSubstr("--domain"));
}

}  // namespace
}  // namespace cgda::dds
