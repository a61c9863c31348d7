// cgda-record: a demonstration from DDS, in the file format of docs/algorithms.md §1 (one
// sample a line: a source id, a timestamp [s], the values), so that a
// demonstration made on the robot (the arm moved by hand in gravity
// compensation) becomes a dataset cgda-generalize reads. Two modes:
//   --topic TOPIC       the values of one topic as they are: a feature
//                       vector (cgda/features or any FeatureVector topic),
//                       the joint positions of ROBOT/PART/state, or the
//                       Fx Fy Fz Tx Ty Tz of ROBOT/SENSOR/wrench (the
//                       columns of the icra2018 jr3 files);
//   --features CONFIG   the features of a run config ([[features]] plugins,
//                       e.g. ee_position + wrench_axis of iron-teo.toml)
//                       computed from the streams its [robot] table names
//                       (joint states of every part, wrench, camera), in
//                       the action model's column order.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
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
#include "cgda/config.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/robot_table.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/atomic_file.h"
#include "cgda/error.h"
#include "cgda/feature.h"
#include "cgda/host.h"
#include "cgda/plugin.h"

namespace {

namespace msg = cgda::msg;
namespace dds = cgda::dds;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

std::atomic<bool> stop_requested{false};
extern "C" void on_signal(int) { stop_requested = true; }

constexpr int kFailed = 1;
constexpr int kUsage = 2;

// One demonstration line: id, timestamp, values (docs/algorithms.md §1). %.9g keeps
// sub-millimetre and sub-microsecond detail without noise digits.
std::string line(long id, double time_s, const std::vector<double>& values) {
  std::string out = fmt::format("{} {:.6f}", id, time_s);
  for (double v : values) out += fmt::format(" {:.9g}", v);
  return out;
}

// Lines go to stdout, or to a file written as write_file_atomically()
// writes one: a hidden temporary in the destination's folder, flushed line
// by line, renamed over FILE by commit() once the recording is done (an
// existing FILE stays whole until then; a recording that fails or has no
// sample never replaces it). A stop by SIGINT/SIGTERM ends the recording
// normally, so it keeps what it had.
class Sink {
 public:
  explicit Sink(const std::string& file) : file_name_(file) {
    if (!file.empty()) {
      // A folder, a link, a device: refused with what it is, never replaced.
      cgda::check_writable(file, "the recording");
      const std::filesystem::path target(file);
      temp_ = target.parent_path() / fmt::format(".{}.tmp.{}", target.filename().string(), ::getpid());
      file_.open(temp_);
      if (!file_.good()) {
        const int error = errno;
        throw cgda::Error(fmt::format("--out {}: cannot write the recording: {}", file, std::strerror(error)));
      }
    }
  }
  ~Sink() {
    if (!temp_.empty()) {
      file_.close();
      ::unlink(temp_.c_str());
    }
  }
  void write(const std::string& text) {
    std::lock_guard lock(mutex_);
    if (committed_) return;  // a sample that came after the end
    (file_.is_open() ? static_cast<std::ostream&>(file_) : std::cout) << text << '\n' << std::flush;
    ++lines_;
  }
  long lines() const {
    std::lock_guard lock(mutex_);
    return lines_;
  }
  // The recording in place: synced to disk, renamed over the file.
  void commit() {
    std::lock_guard lock(mutex_);
    if (temp_.empty()) return;
    file_.close();
    const auto fail = [&](int error) {
      throw cgda::Error(fmt::format("--out {}: cannot write the recording: {}", file_name_, std::strerror(error)));
    };
    if (file_.fail()) fail(errno);
    const int fd = ::open(temp_.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0 || ::fsync(fd) != 0) fail(errno);
    ::close(fd);
    if (::rename(temp_.c_str(), file_name_.c_str()) != 0) fail(errno);
    temp_.clear();
    committed_ = true;
  }

 private:
  mutable std::mutex mutex_;
  std::string file_name_;
  std::filesystem::path temp_;
  std::ofstream file_;
  long lines_ = 0;
  bool committed_ = false;
};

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

struct TopicRecorder {
  virtual ~TopicRecorder() = default;
  virtual std::string header() const = 0;  // names of the value columns, when known
};

template <class T>
struct TypedRecorder : TopicRecorder {
  using Values = std::function<std::vector<double>(const T&, std::string& names)>;
  TypedRecorder(const dds::Participant& participant, const std::string& topic, Sink& sink, double period_s,
                long count, Values values)
      : thinner(period_s),
        subscriber(participant, topic, dds::Qos::sensor(), [this, &sink, count, values](const dds::Received<T>& s) {
          if (count > 0 && sink.lines() >= count) return;
          const double t = dds::to_seconds(s.data.stamp());
          std::lock_guard lock(mutex);
          if (!thinner.keep(t)) return;
          std::string names;
          const auto v = values(s.data, names);
          if (columns.empty()) columns = names;
          sink.write(line(++id, t, v));
        }) {}
  std::string header() const override {
    std::lock_guard lock(mutex);
    return columns;
  }
  mutable std::mutex mutex;
  Thinner thinner;
  long id = 0;
  std::string columns;
  dds::Subscriber<T> subscriber;  // last: it delivers into the members above
};

std::unique_ptr<TopicRecorder> record_topic(const dds::Participant& participant, const std::string& topic,
                                            Sink& sink, double period_s, long count) {
  switch (kind_of(topic)) {
    case TopicKind::joint_state:
      return std::make_unique<TypedRecorder<msg::JointState>>(
          participant, topic, sink, period_s, count, [](const msg::JointState& s, std::string& names) {
            for (const auto& n : s.names()) names += (names.empty() ? "" : " ") + n;
            return s.positions();
          });
    case TopicKind::wrench:
      return std::make_unique<TypedRecorder<msg::Wrench>>(
          participant, topic, sink, period_s, count, [](const msg::Wrench& w, std::string& names) {
            names = "fx fy fz tx ty tz";
            return std::vector<double>{w.fx(), w.fy(), w.fz(), w.tx(), w.ty(), w.tz()};
          });
    case TopicKind::features:
      break;
  }
  return std::make_unique<TypedRecorder<msg::FeatureVector>>(
      participant, topic, sink, period_s, count, [](const msg::FeatureVector& f, std::string& names) {
        for (const auto& n : f.names()) names += (names.empty() ? "" : " ") + n;
        return f.values();
      });
}

// ---------------------------------------------------------- features mode

// The streams a run config's [robot] table names (cgda::dds::RobotLink, as
// the teo driver reads them), and the config's feature plugins.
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
    // The host's reading of [robot] (no wrench or camera unless named).
    const dds::RobotLink link = dds::RobotLink::from_config(config.section("robot"));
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
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
    auto left = [&] { return std::max(Seconds(0), Seconds(deadline - Clock::now())); };
    for (std::size_t p = 0; p < states.size(); ++p)
      if (!states[p]->wait_for_newer(0, left())) return state_topics[p];
    if (wrench && !wrench->wait_for_newer(0, left())) return wrench_topic;
    if (image && !image->wait_for_newer(0, left())) return image_topic;
    return {};
  }

  // One sample of the features from the latest data; its stamp [s] in `time_s`.
  std::vector<double> sample(double& time_s) const {
    cgda::SensorData data;
    time_s = 0;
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
                                   "joint positions of ROBOT/PART/state, or Fx Fy Fz Tx Ty Tz of ROBOT/SENSOR/wrench");
  auto* features_opt =
      app.add_option("--features", features_config,
                     "Record the features of this run config (its [[features]] plugins, e.g. ee_position\n"
                     "and wrench_axis of configs/iron-teo.toml) from the streams of its [robot] table");
  topic_opt->excludes(features_opt);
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
                 "--features: seconds to wait for the first sample of every stream (default 10)")
      ->check(cgda::cli::kPositiveSeconds);
  std::optional<int> domain;
  app.add_option("--domain,-d", domain,
                 "DDS domain id (default: --features: the config's [robot.dds] domain; else env CGDA_DOMAIN,\n"
                 "else 0)")
      ->check(CLI::Range(0, dds::kMaxDomainId));
  std::string security_dir, identity;
  app.add_option("--security-dir", security_dir,
                 "Join a DDS Security domain with the files scripts/make-dds-security.sh made in DIR\n"
                 "(default: env CGDA_SECURITY_DIR when --identity is given); replaces [robot.dds.security]");
  app.add_option("--identity", identity, "DDS Security identity in the security folder (default: tool, read-only)");
  app.footer(
      "Column names go to stderr. The participant is the framework's localhost-only one, DDS domain\n"
      "--domain, else (--features) the config's [robot.dds] domain, else CGDA_DOMAIN, else 0. Exit status: 0 done;\n"
      "1 nothing arrived or a feature failed; 2 bad command line or config.\n"
      "Example: cgda-record --features configs/iron-teo.toml --duration 20 --out iron/demo-1.csv\n"
      "         cgda-generalize --tmin 3 --names ee_x,ee_y,ee_z,fz 'iron/demo-*.csv:2,3,4,5'");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;
  if (topic.empty() && features_config.empty()) {
    std::cerr << "cgda-record: error: expected --topic TOPIC or --features CONFIG (run with --help for usage)\n";
    return kUsage;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto start = Clock::now();  // --features: restarted at the first sample
  auto finished = [&](const Sink& sink) {
    if (stop_requested) return true;
    if (count > 0 && sink.lines() >= count) return true;
    return duration_s > 0 && Seconds(Clock::now() - start).count() >= duration_s;
  };

  if (!topic.empty()) {
    try {
      kind_of(topic);
      dds::topics::qos_for(topic);
    } catch (const std::exception& e) {
      std::cerr << "cgda-record: error: " << e.what() << "\n";
      return kUsage;
    }
    try {
      Sink sink(out_file);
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
    recorder = std::make_unique<FeatureRecorder>(config, options);
  } catch (const std::exception& e) {
    std::cerr << "cgda-record: error: " << e.what() << "\n";
    return kUsage;
  }
  try {
    Sink sink(out_file);
    if (const auto silent = recorder->wait_for_streams(Seconds(startup_timeout_s)); !silent.empty())
      throw cgda::Error(fmt::format("nothing arrived on '{}' within {} s (is the robot side running, on DDS domain {}?)",
                                    silent, startup_timeout_s, recorder->participant.domain_id()));
    std::string names;
    for (const auto& n : recorder->names) names += " " + n;
    std::cerr << "cgda-record: columns: id time" << names << "\n";
    start = Clock::now();
    const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / (rate_hz > 0 ? rate_hz : 10.0)));
    long id = 0;
    for (auto tick = Clock::now(); !finished(sink); tick += period) {
      double t = 0;
      const auto values = recorder->sample(t);
      sink.write(line(++id, t, values));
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
