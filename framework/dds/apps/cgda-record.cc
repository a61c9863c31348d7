// cgda-record: a demonstration from DDS, in the file format of docs/algorithms.md §1 (one
// sample a line: a source id, a timestamp [s], the values), so that a
// demonstration made on the robot (the arm moved by hand in gravity
// compensation) becomes a dataset cgda-generalize reads. Two modes:
//   --topic TOPIC       the values of one topic as they are: a feature
//                       vector (cgda/features or any FeatureVector topic),
//                       the joint positions of ROBOT/PART/state, or the
//                       Fx Fy Fz Tx Ty Tz of ROBOT/SENSOR/wrench (the
//                       columns of the icra2018 jr3 files); or a ROS 2
//                       topic (a name starting with '/'): the joints of a
//                       sensor_msgs/JointState topic (/joint_states), the
//                       Fx .. Tz of a geometry_msgs/WrenchStamped one;
//   --features CONFIG   the features of a run config ([[features]] plugins,
//                       e.g. ee_position + wrench_axis of iron-teo.toml)
//                       computed from the streams its [robot] table names
//                       (joint states of every part, wrench, camera), in
//                       the action model's column order. A [robot] of
//                       plugin "ros2" names ROS 2 topics (joint_states_topic,
//                       wrench_topic, image_topic): e.g. the end effector's
//                       x y z through the URDF (ee_position) from /joint_states.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "signal_stop.h"
#include "tool_participant.h"
#include "record_ros2.h"
#include "record_sink.h"
#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/robot_table.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/ros2_samples.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/atomic_file.h"
#include "cgda/error.h"
#include "cgda/feature.h"
#include "cgda/host.h"
#include "cgda/kinematics.h"
#include "cgda/plugin.h"

namespace {

namespace msg = cgda::msg;
namespace dds = cgda::dds;
namespace ros2_msg = cgda::dds::ros2_msg;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

std::atomic<bool> stop_requested{false};

using cgda::record::JointColumns;
using cgda::record::LinePolicy;
using cgda::record::Sink;
using cgda::record::Refusals;
using cgda::record::Ros2Streams;
using cgda::record::WriterType;
Refusals refusals;  // of every stream this recording reads

constexpr int kFailed = 1;
constexpr int kUsage = 2;

// ------------------------------------------------------------- topic mode

enum class TopicKind { features, joint_state, wrench };

TopicKind kind_of(const std::string& topic) {
  const auto slash = topic.rfind('/');
  const std::string last = slash == std::string::npos ? topic : topic.substr(slash + 1);
  if (last == "state") return TopicKind::joint_state;
  if (last == "wrench") return TopicKind::wrench;
  if (last == "command" || last == "rgb" || topic == dds::topics::kProgress || topic == dds::topics::kSummary ||
      topic == dds::topics::kActionModel)
    throw cgda::Error(fmt::format("--topic {}: not a feature stream; record a FeatureVector topic, "
                                  "ROBOT/PART/state or ROBOT/SENSOR/wrench (or use --features CONFIG)",
                                  topic));
  return TopicKind::features;
}

// Samples are thinned to `period_s` (0: every sample) by their stamps.
class Thinner {
 public:
  explicit Thinner(double period_s) : period_s_(period_s) {}
  bool keep(double stamp_s) {
    if (last_ && stamp_s - *last_ < period_s_ - 1e-9) return false;
    last_ = stamp_s;
    return true;
  }

 private:
  double period_s_;
  std::optional<double> last_;
};

// A sample's stamp [s]: cgda's types carry one, ROS 2's in their header.
template <class T>
double stamp_of(const T& s) {
  return dds::to_seconds(s.stamp());
}
template <>
double stamp_of(const ros2_msg::JointState& s) {
  return dds::ros2::to_seconds(s.header().stamp());
}
template <>
double stamp_of(const ros2_msg::WrenchStamped& s) {
  return dds::ros2::to_seconds(s.header().stamp());
}

struct TopicRecorder {
  virtual ~TopicRecorder() = default;
  virtual std::string header() const = 0;  // names of the value columns, when known
};

template <class T>
struct TypedRecorder : TopicRecorder {
  // The values of a sample and their column names; a non-empty `problem` leaves the sample out.
  using Values = std::function<std::vector<double>(const T&, std::string& names, std::string& problem)>;
  TypedRecorder(const dds::Participant& participant, const std::string& topic, Sink& sink, double period_s,
                long count, Values values)
      : thinner(period_s),
        subscriber(participant, topic, dds::Qos::sensor(), [this, &sink, count, values, topic](const dds::Received<T>& s) {
          if (count > 0 && sink.lines() >= count) return;
          const double t = stamp_of(s.data);
          std::lock_guard lock(mutex);
          std::string names, problem;
          const auto v = values(s.data, names, problem);
          if (!problem.empty()) return refusals.add(topic, problem);
          if (!thinner.keep(t)) return;
          if (columns.empty()) columns = names;
          sink.sample(t, v, columns);
        }) {}
  std::string header() const override {
    std::lock_guard lock(mutex);
    return columns;
  }
  mutable std::mutex mutex;
  Thinner thinner;
  std::string columns;
  dds::Subscriber<T> subscriber;  // last: it delivers into the members above
};

std::unique_ptr<TopicRecorder> record_topic(const dds::Participant& participant, const std::string& topic,
                                            Sink& sink, double period_s, long count) {
  switch (kind_of(topic)) {
    case TopicKind::joint_state:
      return std::make_unique<TypedRecorder<msg::JointState>>(
          participant, topic, sink, period_s, count, [](const msg::JointState& s, std::string& names, std::string&) {
            for (const auto& n : s.names()) names += (names.empty() ? "" : " ") + n;
            return s.positions();
          });
    case TopicKind::wrench:
      return std::make_unique<TypedRecorder<msg::Wrench>>(
          participant, topic, sink, period_s, count, [](const msg::Wrench& w, std::string& names, std::string&) {
            names = "fx fy fz tx ty tz";
            return std::vector<double>{w.fx(), w.fy(), w.fz(), w.tx(), w.ty(), w.tz()};
          });
    case TopicKind::features:
      break;
  }
  return std::make_unique<TypedRecorder<msg::FeatureVector>>(
      participant, topic, sink, period_s, count, [](const msg::FeatureVector& f, std::string& names, std::string&) {
        for (const auto& n : f.names()) names += (names.empty() ? "" : " ") + n;
        return f.values();
      });
}

// ------------------------------------------------------ ROS 2 topic mode

// Records a ROS 2 topic by the type its writers registered. `ee`: the URDF
// model and the link whose origin a JointState topic is recorded as.
std::unique_ptr<TopicRecorder> record_ros2_topic(const dds::Participant& participant, const std::string& ros_name,
                                                 const std::string& type, Sink& sink, double period_s, long count,
                                                 const cgda::RobotModel* model, const std::string& link,
                                                 const Eigen::Vector3d& offset) {
  const std::string wire = dds::ros2::wire_topic(ros_name);
  if (type == dds::type_name<ros2_msg::JointState>()) {
    auto columns = std::make_shared<JointColumns>();
    if (model) {
      columns->model = model;
      columns->chain = model->chain(link, Eigen::Isometry3d(Eigen::Translation3d(offset)));
    }
    return std::make_unique<TypedRecorder<ros2_msg::JointState>>(
        participant, wire, sink, period_s, count,
        [columns](const ros2_msg::JointState& s, std::string& names, std::string& problem) {
          return columns->values(s, names, problem);
        });
  }
  if (model) throw cgda::Error(fmt::format("--ee-link: '{}' is a {}, not a sensor_msgs/JointState topic", ros_name, type));
  if (type == dds::type_name<ros2_msg::WrenchStamped>())
    return std::make_unique<TypedRecorder<ros2_msg::WrenchStamped>>(
        participant, wire, sink, period_s, count,
        [](const ros2_msg::WrenchStamped& w, std::string& names, std::string& problem) {
          problem = dds::ros2::wrench_problem(w);
          names = "fx fy fz tx ty tz";
          const cgda::Wrench v = dds::ros2::wrench_of(w);
          return std::vector<double>(v.begin(), v.end());
        });
  throw cgda::Error(fmt::format("--topic {}: its type is {}; cgda-record records a sensor_msgs/JointState topic "
                                "(the joints, or --ee-link) or a geometry_msgs/WrenchStamped one (Fx .. Tz)",
                                ros_name, type));
}

// ---------------------------------------------------------- features mode

// The streams a run config's [robot] table names (cgda::dds::RobotLink, as
// the dds_robot and teo drivers read them), and the config's feature plugins.
struct FeatureRecorder {
  FeatureRecorder(const cgda::Config& config, const dds::ParticipantOptions& dds_options)
      : participant(dds_options) {
    const cgda::PluginLoader loader(cgda::plugin_search_paths(config));
    for (const auto& table : config.get_tables("features")) {
      const std::string name = table.get_string("plugin");
      features.push_back(loader.create<cgda::Feature>(name, table));
      for (const auto& n : features.back()->names()) names.push_back(n);
    }
    if (features.empty()) config.fail("features", "expected [[features]] tables, found none");
    const cgda::Config robot = config.section("robot");
    const std::string plugin = robot.get_string("plugin", "");
    if (plugin == "ros2") {
      ros2 = std::make_unique<Ros2Streams>(participant, robot, refusals);
      return;
    }
    // The host's reading of [robot], as its driver's (dds_robot, or teo:
    // no wrench or camera unless named).
    const std::optional<dds::RobotLink::Defaults> defaults = dds::RobotLink::of_plugin(plugin);
    if (!defaults)
      robot.fail("plugin", fmt::format("cgda-record --features follows a robot on cgda's DDS topics (plugin "
                                       "\"dds_robot\", or \"teo\") or on ROS 2's (\"ros2\"); this config's robot "
                                       "is '{}'",
                                       plugin));
    const dds::RobotLink link = dds::RobotLink::from_config(robot, *defaults);
    for (const auto& part : link.parts) {
      states.push_back(
          std::make_unique<dds::Subscriber<msg::JointState>>(participant, part.state_topic, dds::Qos::sensor()));
      state_topics.push_back(part.state_topic);
      part_joints.push_back(part.joints);
    }
    if (!link.wrench_topic.empty()) {
      wrench_topic = link.wrench_topic;
      wrench = std::make_unique<dds::Subscriber<msg::Wrench>>(participant, wrench_topic, dds::Qos::sensor());
    }
    if (!link.image_topic.empty()) {
      image_topic = link.image_topic;
      image = std::make_unique<dds::Subscriber<msg::Image>>(participant, image_topic, dds::Qos::sensor());
    }
  }

  // Waits (at most `timeout`) for a first sample of every stream; the topic
  // still silent, or empty.
  std::string wait_for_streams(Seconds timeout) const {
    if (ros2) return ros2->wait(timeout);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    auto left = [&] { return std::max(Seconds(0), Seconds(deadline - Clock::now())); };
    for (std::size_t p = 0; p < states.size(); ++p)
      if (!states[p]->wait_for_newer(0, left())) return state_topics[p];
    if (wrench && !wrench->wait_for_newer(0, left())) return wrench_topic;
    if (image && !image->wait_for_newer(0, left())) return image_topic;
    return {};
  }

  // One sample of the features from the latest data; its stamp [s] in `time_s`.
  // nullopt: a ROS 2 stream's latest sample was malformed (said on stderr).
  std::optional<std::vector<double>> sample(double& time_s) const {
    cgda::SensorData data;
    time_s = 0;
    if (ros2 && !ros2->fill(data, time_s)) return std::nullopt;
    for (std::size_t p = 0; p < states.size(); ++p) {
      const auto s = states[p]->latest();
      cgda::require(s.has_value(), fmt::format("no joint state on '{}'", state_topics[p]));
      const auto& st = s->data;
      for (const auto& joint : part_joints[p]) {
        const auto it = std::find(st.names().begin(), st.names().end(), joint);
        cgda::require(it != st.names().end() && st.positions().size() == st.names().size(),
                      fmt::format("'{}' has no position of joint '{}'", state_topics[p], joint));
        data.joint_names.push_back(joint);
        data.joint_positions.push_back(st.positions()[static_cast<std::size_t>(it - st.names().begin())]);
      }
      time_s = std::max(time_s, dds::to_seconds(st.stamp()));
    }
    if (wrench) {
      const auto w = wrench->latest();
      cgda::require(w.has_value(), fmt::format("no wrench on '{}'", wrench_topic));
      const auto& v = w->data;
      data.wrench = cgda::Wrench{v.fx(), v.fy(), v.fz(), v.tx(), v.ty(), v.tz()};
    }
    if (image) {
      const auto f = image->latest();
      cgda::require(f.has_value(), fmt::format("no image on '{}'", image_topic));
      cgda::require(f->data.encoding() == "rgb8" &&
                        f->data.data().size() == static_cast<std::size_t>(f->data.width()) * f->data.height() * 3,
                    fmt::format("'{}': expected a complete rgb8 frame", image_topic));
      data.image = cgda::Image{static_cast<int>(f->data.width()), static_cast<int>(f->data.height()), f->data.data()};
    }
    data.time_s = time_s;
    std::vector<double> out;
    for (const auto& feature : features) {
      std::vector<double> v(feature->names().size());
      feature->extract(data, v, data.world);
      out.insert(out.end(), v.begin(), v.end());
    }
    return out;
  }

  dds::Participant participant;
  std::vector<std::shared_ptr<cgda::Feature>> features;
  std::vector<std::string> names;
  std::vector<std::unique_ptr<dds::Subscriber<msg::JointState>>> states;
  std::vector<std::string> state_topics;
  std::vector<std::vector<std::string>> part_joints;
  std::string wrench_topic, image_topic;
  std::unique_ptr<dds::Subscriber<msg::Wrench>> wrench;
  std::unique_ptr<dds::Subscriber<msg::Image>> image;
  std::unique_ptr<Ros2Streams> ros2;  // a [robot] of plugin "ros2": these streams instead
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Records a demonstration from DDS in the file format of docs/algorithms.md §1 (one sample a line: an id,\n"
      "a timestamp [s], the values), e.g. while the robot's arm is moved by hand, so that\n"
      "cgda-generalize makes an action model of it. Either the values of one topic (--topic) or\n"
      "the features of a run config computed from the robot's streams (--features).",
      "cgda-record"};
  cgda::cli::setup(app, "cgda-record");
  std::string topic, features_config, out_file;
  double duration_s = 0, rate_hz = 0, startup_timeout_s = 10;
  long count = 0;
  auto* topic_opt = app.add_option("--topic", topic,
                                   "Record this topic's values: a FeatureVector topic (e.g. cgda/features), the\n"
                                   "joint positions of ROBOT/PART/state, or Fx Fy Fz Tx Ty Tz of ROBOT/SENSOR/wrench;\n"
                                   "a ROS 2 topic (starting with '/'): the joints of a sensor_msgs/JointState topic\n"
                                   "(e.g. /joint_states) or Fx .. Tz of a geometry_msgs/WrenchStamped one");
  auto* features_opt =
      app.add_option("--features", features_config,
                     "Record the features of this run config (its [[features]] plugins, e.g. ee_position\n"
                     "and wrench_axis of configs/iron-teo.toml) from the streams of its [robot] table");
  topic_opt->excludes(features_opt);
  std::string urdf, ee_link;
  auto* urdf_opt = app.add_option("--urdf", urdf, "With --ee-link: the robot's URDF")->check(CLI::ExistingFile);
  app.add_option("--ee-link", ee_link,
                 "Record a ROS 2 JointState --topic as the x y z [m] of this link's origin (or of --ee-xyz)\n"
                 "in the URDF's root frame (forward kinematics, columns ee_x ee_y ee_z), e.g. r_wrist_pitch_link")
      ->needs(urdf_opt)
      ->needs(topic_opt);
  std::vector<double> ee_xyz;
  app.add_option("--ee-xyz", ee_xyz,
                 "With --ee-link: the recorded point in the link's frame [m] (a tool's tip), X Y Z;\n"
                 "default 0 0 0, the link's origin")
      ->expected(3)
      ->delimiter(',')
      ->check(cgda::cli::kFinite);
  LinePolicy policy;
  app.add_flag("--epoch-times", policy.epoch_times,
               "Write the samples' own stamps (seconds since the epoch); by default the times count from\n"
               "the first sample written (0)");
  app.add_option("--from-motion", policy.motion,
                 "Start at the first sample in which some value differs from the first sample's by more\n"
                 "than DELTA (in the values' units: rad, m, N), e.g. 0.002: a demonstration begins when\n"
                 "the arm begins to move, not when the recorder was started")
      ->check(cgda::cli::kNonNegative);
  app.add_flag("--header", policy.header,
               "Begin with a header row naming the columns (id time NAME...), which cgda-generalize\n"
               "takes columns by name from");
  app.add_option("--out,-o", out_file, "Write the demonstration to FILE (default: stdout)");
  app.add_option("--duration,-t", duration_s,
                 "Stop after S seconds (--features: from the first sample; default: at --count, or\n"
                 "SIGINT/SIGTERM)")
      ->check(cgda::cli::kSeconds);
  app.add_option("--count,-n", count, "Stop after N samples")->check(CLI::NonNegativeNumber);
  app.add_option("--rate", rate_hz,
                 "Samples per second (--topic: default every sample; --features: default 10)")
      ->check(cgda::cli::kNonNegative);
  app.add_option("--startup-timeout", startup_timeout_s,
                 "--features and ROS 2 topics: seconds to wait for the first sample of every stream\n"
                 "(a ROS 2 --topic: for its writer; default 10)")
      ->check(cgda::cli::kPositiveSeconds);
  std::optional<int> domain;
  app.add_option("--domain,-d", domain,
                 "DDS domain id (default: --features: the config's [robot.dds] domain; else env CGDA_DOMAIN,\n"
                 "else 0)")
      ->check(CLI::Range(0, dds::kMaxDomainId));
  std::string security_dir, identity;
  cgda::dds::tools::add_security_options(app, security_dir, identity, "[robot.dds.security]", "tool, read-only");
  app.footer(
      "Column names go to stderr. The participant is the framework's localhost-only one, DDS domain\n"
      "--domain, else (--features) the config's [robot.dds] domain, else CGDA_DOMAIN, else 0 (a ROS 2 --topic:\n"
      "else ROS_DOMAIN_ID). Exit status: 0 done;\n"
      "1 nothing arrived or a feature failed; 2 bad command line or config.\n"
      "Example: cgda-record --features configs/iron-teo.toml --duration 20 --out iron/demo-1.csv\n"
      "         cgda-generalize --tmin 3 --names ee_x,ee_y,ee_z,fz 'iron/demo-*.csv:2,3,4,5'");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;
  const Eigen::Vector3d ee_offset =
      ee_xyz.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(ee_xyz[0], ee_xyz[1], ee_xyz[2]);
  if (!ee_xyz.empty() && ee_link.empty()) {
    std::cerr << "cgda-record: error: --ee-xyz goes with --ee-link\n";
    return kUsage;
  }
  if (topic.empty() && features_config.empty()) {
    std::cerr << "cgda-record: error: expected --topic TOPIC or --features CONFIG (run with --help for usage)\n";
    return kUsage;
  }
  // The stop signals (signal_stop.h): blocked before any DDS thread, taken
  // by a thread of their own that asks the loop to end as on --duration.
  cgda::cli::SignalStop signals("cgda-record", "stopping (send it again to exit at once)");
  signals.on_stop([](const std::string&) { stop_requested = true; });
  auto start = Clock::now();  // --features: restarted at the first sample
  auto finished = [&](const Sink& sink) {
    if (stop_requested) return true;
    if (count > 0 && sink.lines() >= count) return true;
    return duration_s > 0 && Seconds(Clock::now() - start).count() >= duration_s;
  };

  const bool ros2_topic = !topic.empty() && (topic.front() == '/' || topic.rfind("rt/", 0) == 0);
  if (ros2_topic) {
    std::optional<cgda::RobotModel> model;
    try {
      if (topic.rfind("rt/", 0) == 0) topic = topic.substr(2);  // the ROS 2 name
      dds::ros2::wire_topic(topic);
      if (!ee_link.empty()) {
        model = cgda::RobotModel::load(urdf);
        model->link_index(ee_link, "--ee-link");
      }
    } catch (const std::exception& e) {
      std::cerr << "cgda-record: error: " << e.what() << "\n";
      return kUsage;
    }
    try {
      Sink sink(out_file, policy);
      WriterType writer(dds::ros2::wire_topic(topic), stop_requested);
      dds::ParticipantOptions options;
      options.name = "cgda_record";
      options.domain_id = dds::ros2::resolve_domain_id(domain);  // ROS_DOMAIN_ID after CGDA_DOMAIN
      options.on_endpoint = [&writer](const dds::DiscoveredEndpoint& e) { writer.on_endpoint(e); };
      const dds::Participant participant(options);
      const std::string type = writer.wait(Seconds(startup_timeout_s));
      if (type.empty())
        throw cgda::Error(fmt::format("no writer of '{}' (DDS topic {}) on DDS domain {} within {} s", topic,
                                      dds::ros2::wire_topic(topic), participant.domain_id(), startup_timeout_s));
      const auto recorder = record_ros2_topic(participant, topic, type, sink, rate_hz > 0 ? 1.0 / rate_hz : 0.0,
                                              count, model ? &*model : nullptr, ee_link, ee_offset);
      start = Clock::now();
      while (!finished(sink)) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!recorder->header().empty()) std::cerr << "cgda-record: columns: id time " << recorder->header() << "\n";
      if (sink.lines() == 0) throw cgda::Error(fmt::format("no sample of '{}' was recorded", topic));
      sink.commit();  // the recording in place only once it is whole
      std::cerr << fmt::format("cgda-record: {} samples of '{}'{}{}\n", sink.lines(), topic,
                               refusals.count() ? fmt::format(" ({} malformed left out)", refusals.count()) : "",
                               out_file.empty() ? "" : " in " + out_file);
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "cgda-record: error: " << e.what() << "\n";
      return kFailed;
    }
  }
  if (!topic.empty()) {
    try {
      kind_of(topic);
      dds::topics::qos_for(topic);
    } catch (const std::exception& e) {
      std::cerr << "cgda-record: error: " << e.what() << "\n";
      return kUsage;
    }
    try {
      Sink sink(out_file, policy);
      dds::ParticipantOptions options;
      options.name = "cgda_record";
      options.domain_id = domain;
      options.security = dds::SecurityFiles::from_options(security_dir, identity, "tool");
      const dds::Participant participant(options);
      const auto recorder = record_topic(participant, topic, sink, rate_hz > 0 ? 1.0 / rate_hz : 0.0, count);
      while (!finished(sink)) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (!recorder->header().empty()) std::cerr << "cgda-record: columns: id time " << recorder->header() << "\n";
      std::cerr << fmt::format("cgda-record: {} samples of '{}'{}\n", sink.lines(), topic,
                               out_file.empty() ? "" : " in " + out_file);
      if (sink.lines() == 0) return kFailed;
      sink.commit();
      return 0;
    } catch (const std::exception& e) {
      std::cerr << "cgda-record: error: " << e.what() << "\n";
      return kFailed;
    }
  }

  std::unique_ptr<FeatureRecorder> recorder;
  try {
    const cgda::Config config = cgda::Config::load(features_config);
    dds::ParticipantOptions options;
    if (auto robot = config.optional_section("robot"))
      if (auto table = robot->optional_section("dds")) options = dds::ParticipantOptions::from_config(*table);
    if (options.name == "cgda") options.name = "cgda_record";
    if (domain) options.domain_id = domain;
    if (auto security = dds::SecurityFiles::from_options(security_dir, identity, "tool")) options.security = security;
    // A ROS 2 robot's streams: ROS_DOMAIN_ID after CGDA_DOMAIN, as the ros2 plugin does.
    if (config.section("robot").get_string("plugin", "") == "ros2")
      options.domain_id = dds::ros2::resolve_domain_id(options.domain_id);
    recorder = std::make_unique<FeatureRecorder>(config, options);
  } catch (const std::exception& e) {
    std::cerr << "cgda-record: error: " << e.what() << "\n";
    return kUsage;
  }
  try {
    Sink sink(out_file, policy);
    if (const auto silent = recorder->wait_for_streams(Seconds(startup_timeout_s)); !silent.empty())
      throw cgda::Error(fmt::format("nothing arrived on '{}' within {} s (is the robot side running, on DDS domain {}?)",
                                    silent, startup_timeout_s, recorder->participant.domain_id()));
    std::string names;
    for (const auto& n : recorder->names) names += " " + n;
    std::cerr << "cgda-record: columns: id time" << names << "\n";
    start = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / (rate_hz > 0 ? rate_hz : 10.0)));
    const std::string columns = fmt::format("{}", fmt::join(recorder->names, " "));
    for (auto tick = Clock::now(); !finished(sink); tick += period) {
      double t = 0;
      if (const auto values = recorder->sample(t)) sink.sample(t, *values, columns);
      std::this_thread::sleep_until(tick + period);
    }
    sink.commit();
    std::cerr << fmt::format("cgda-record: {} samples of{}{}\n", sink.lines(), names,
                             out_file.empty() ? "" : " in " + out_file);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cgda-record: error: " << e.what() << "\n";
    return kFailed;
  }
}
