// cgda-echo: what is on the DDS bus. `--list` lists the topics (and their
// types) that discovery finds; `cgda-echo TOPIC` prints the samples of one
// topic as JSON lines: cgda's own types and ROS 2's standard messages
// (ros2_json.h), a ROS 2 topic named as ROS 2 users write it
// ("/joint_states" is "rt/joint_states" on the wire). It joins with the framework's localhost-only
// participant (or the [dds] table of --config, or an XML profile).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli.h"
#include "signal_stop.h"
#include "tool_participant.h"
#include "cgda/dds/json.h"
#include "cgda/dds/participant.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/ros2_json.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/error.h"

namespace {

using Clock = std::chrono::steady_clock;
// How long cgda-echo TOPIC waits for a writer before it warns that there is none.
constexpr std::chrono::duration<double> kWarnAfter{3.0};
std::atomic<bool> interrupted{false};


// Sink for JSON lines: counts, stops at the wanted count, wakes the main thread.
class Printer {
 public:
  explicit Printer(long wanted) : wanted_(wanted) {}
  void print(const std::string& line) {
    {
      std::lock_guard lock(mutex_);
      if (wanted_ > 0 && printed_ >= wanted_) return;
      std::cout << line << '\n' << std::flush;
      ++printed_;
    }
    changed_.notify_all();
  }
  // Until `wanted` lines were printed, the deadline passed or Ctrl-C.
  long wait(std::optional<Clock::time_point> deadline) {
    std::unique_lock lock(mutex_);
    while (!(wanted_ > 0 && printed_ >= wanted_) && !interrupted) {
      if (deadline && Clock::now() >= *deadline) break;
      changed_.wait_for(lock, std::chrono::milliseconds(100));
    }
    return printed_;
  }

 private:
  long wanted_;
  long printed_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
};

struct Echo {
  virtual ~Echo() = default;
};

template <class T>
struct TypedEcho : Echo {
  TypedEcho(const cgda::dds::Participant& participant, const std::string& topic, const cgda::dds::Qos& qos,
            Printer& printer)
      : subscriber(participant, topic, qos, [&printer](const cgda::dds::Received<T>& sample) {
          printer.print(cgda::dds::json_line(nlohmann::json(sample.data)));
        }) {}
  cgda::dds::Subscriber<T> subscriber;
};

using MakeEcho = std::function<std::unique_ptr<Echo>(const cgda::dds::Participant&, const std::string&,
                                                     const cgda::dds::Qos&, Printer&)>;

template <class T>
std::pair<std::string, MakeEcho> entry() {
  return {cgda::dds::type_name<T>(), [](const cgda::dds::Participant& p, const std::string& topic,
                                        const cgda::dds::Qos& qos, Printer& printer) {
            return std::make_unique<TypedEcho<T>>(p, topic, qos, printer);
          }};
}

// The types cgda-echo can print, by DDS type name.
const std::map<std::string, MakeEcho>& printers() {
  namespace msg = cgda::msg;
  namespace ros2_msg = cgda::dds::ros2_msg;
  static const std::map<std::string, MakeEcho> table = {
      entry<msg::JointState>(),        entry<msg::JointCommand>(), entry<msg::Wrench>(),
      entry<msg::Image>(),             entry<msg::FeatureVector>(), entry<msg::ExecutionProgress>(),
      entry<msg::RunSummary>(),        entry<msg::ActionModel>(),  entry<msg::MoveTarget>(),
      entry<msg::WorldState>(),
      // ROS 2's standard messages (idl/ros2_*.idl)
      entry<ros2_msg::JointState>(),   entry<ros2_msg::Image>(),   entry<ros2_msg::WrenchStamped>(),
      entry<ros2_msg::JointTrajectory>(), entry<ros2_msg::String>(),
  };
  return table;
}

// The type a topic of the project's scheme carries (docs/topics.md).
std::optional<std::string> type_by_topic_name(const std::string& topic) {
  namespace msg = cgda::msg;
  using cgda::dds::type_name;
  namespace topics = cgda::dds::topics;
  if (topic == topics::kProgress) return type_name<msg::ExecutionProgress>();
  if (topic == topics::kSummary) return type_name<msg::RunSummary>();
  if (topic == topics::kActionModel) return type_name<msg::ActionModel>();
  if (topic == topics::kFeatures) return type_name<msg::FeatureVector>();
  if (topic == topics::kTarget) return type_name<msg::MoveTarget>();
  if (topic == topics::kRos2Progress || topic == topics::kRos2Summary) return type_name<cgda::dds::ros2_msg::String>();
  const auto slash = topic.rfind('/');
  const std::string last = slash == std::string::npos ? topic : topic.substr(slash + 1);
  if (last == "state") return type_name<msg::JointState>();
  if (last == "command") return type_name<msg::JointCommand>();
  if (last == "wrench") return type_name<msg::Wrench>();
  if (last == "rgb") return type_name<msg::Image>();
  if (last == "world") return type_name<msg::WorldState>();
  return std::nullopt;
}

// What discovery has seen, per topic.
struct TopicInfo {
  std::set<std::string> types;
  std::map<std::string, cgda::dds::DiscoveredEndpoint> writers;  // by guid
  std::map<std::string, cgda::dds::DiscoveredEndpoint> readers;
};

class Discovery {
 public:
  void on_endpoint(const cgda::dds::DiscoveredEndpoint& e) {
    {
      std::lock_guard lock(mutex_);
      auto& info = topics_[e.topic];
      auto& side = e.kind == cgda::dds::DiscoveredEndpoint::Kind::writer ? info.writers : info.readers;
      if (e.alive) {
        info.types.insert(e.type);
        side[e.guid] = e;
      } else {
        side.erase(e.guid);
      }
    }
    changed_.notify_all();
  }
  std::map<std::string, TopicInfo> snapshot() const {
    std::lock_guard lock(mutex_);
    return topics_;
  }
  // Waits until `done(topics)` holds or the deadline passes (or Ctrl-C).
  bool wait(const std::function<bool(const std::map<std::string, TopicInfo>&)>& done,
            std::optional<Clock::time_point> deadline) const {
    std::unique_lock lock(mutex_);
    while (!done(topics_)) {
      if (interrupted || (deadline && Clock::now() >= *deadline)) return false;
      changed_.wait_for(lock, std::chrono::milliseconds(100));
    }
    return true;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, TopicInfo> topics_;
};

// "sensor_msgs::msg::dds_::JointState_" -> "sensor_msgs/msg/JointState"; empty
// for a type outside ROS 2's naming.
std::string ros2_type_name(const std::string& dds_type) {
  const std::string middle = "::msg::dds_::";
  const auto at = dds_type.find(middle);
  if (at == std::string::npos || dds_type.size() < at + middle.size() + 2 || dds_type.back() != '_') return {};
  return dds_type.substr(0, at) + "/msg/" +
         dds_type.substr(at + middle.size(), dds_type.size() - at - middle.size() - 1);
}

std::string qos_text(const cgda::dds::DiscoveredEndpoint& e) {
  return fmt::format("{} {}", e.reliable ? "reliable" : "best-effort", e.transient_local ? "transient-local" : "volatile");
}

// The topics with a writer discovery has seen, comma-separated ("none").
std::string known_topics(const Discovery& discovery) {
  std::string names;
  for (const auto& [name, info] : discovery.snapshot())
    if (!info.writers.empty()) names += (names.empty() ? "" : ", ") + name;
  return names.empty() ? "none" : names;
}

int list_topics(const cgda::dds::Participant& participant, const Discovery& discovery, long count, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  discovery.wait(
      [&](const std::map<std::string, TopicInfo>& topics) {
        if (count <= 0) return false;  // no count: the whole timeout
        long with_writers = 0;
        for (const auto& [name, info] : topics) with_writers += info.writers.empty() ? 0 : 1;
        return with_writers >= count;
      },
      deadline);
  long listed = 0;
  for (const auto& [name, info] : discovery.snapshot()) {
    if (info.writers.empty() && info.readers.empty()) continue;
    std::string types;
    for (const auto& t : info.types) types += (types.empty() ? "" : ",") + t;
    std::string qos = info.writers.empty() ? std::string("-") : qos_text(info.writers.begin()->second);
    // A ROS 2 topic also says how ROS 2 tools name it and its type.
    std::string ros2;
    if (const auto ros_name = cgda::dds::ros2::ros_topic(name)) {
      ros2 = "\tROS 2: " + *ros_name;
      for (const auto& t : info.types)
        if (const auto ros_type = ros2_type_name(t); !ros_type.empty()) ros2 += " " + ros_type;
    }
    std::cout << fmt::format("{}\t{}\t{} writer(s)\t{} reader(s)\t{}{}\n", name, types, info.writers.size(),
                             info.readers.size(), qos, ros2);
    ++listed;
  }
  std::cout << std::flush;
  if (listed == 0) {
    std::cerr << fmt::format("cgda-echo: no topic discovered on DDS domain {} within {} s\n", participant.domain_id(),
                             timeout_s);
    return 1;
  }
  std::cerr << fmt::format("cgda-echo: {} topic(s) on DDS domain {}\n", listed, participant.domain_id());
  return count > 0 && listed < count ? 1 : 0;
}

int echo_topic(const cgda::dds::Participant& participant, const Discovery& discovery, const std::string& topic,
               std::string type, long count, double timeout_s) {
  std::optional<Clock::time_point> deadline;
  if (timeout_s > 0) {
    deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  }
  // Find a writer first: it tells the type (when not given) and the QoS to
  // ask for (a transient-local reader would not match a volatile writer,
  // and a reliable one not a best-effort writer).
  const auto has_writer = [&](const std::map<std::string, TopicInfo>& topics) {
    auto it = topics.find(topic);
    return it != topics.end() && !it->second.writers.empty();
  };
  // A misspelt topic or a wrong domain would otherwise wait silently: after
  // kWarnAfter without a writer, say so (once) and go on waiting.
  const auto warn_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(kWarnAfter);
  bool found = false;
  if (!deadline || *deadline > warn_at) {
    found = discovery.wait(has_writer, warn_at);
    if (!found && !interrupted)
      std::cerr << fmt::format("cgda-echo: no writer of '{}' on DDS domain {} yet; known topics: {}\n", topic,
                               participant.domain_id(), known_topics(discovery))
                << std::flush;
  }
  if (!found && !interrupted) found = discovery.wait(has_writer, deadline);
  if (!found && interrupted) return 130;
  cgda::dds::Qos qos = cgda::dds::topics::qos_for(topic);
  // A watcher requests no liveliness lease: it matches every writer, whatever lease that offers.
  qos.liveliness_lease_s = 0;
  if (found) {
    const auto info = discovery.snapshot().at(topic);
    bool all_reliable = true;
    bool all_transient = true;
    std::string writer_type;
    for (const auto& [guid, w] : info.writers) {
      all_reliable = all_reliable && w.reliable;
      all_transient = all_transient && w.transient_local;
      writer_type = w.type;
    }
    qos.reliable = all_reliable;
    qos.transient_local = all_transient;
    if (type.empty()) type = writer_type;
  } else {
    std::cerr << fmt::format("cgda-echo: no writer of '{}' discovered on DDS domain {} within {} s; known topics: {}\n",
                             topic, participant.domain_id(), timeout_s, known_topics(discovery));
    return 1;
  }
  if (type.empty()) {
    if (auto by_name = type_by_topic_name(topic)) type = *by_name;
  }
  const auto& table = printers();
  auto make = table.find(type);
  if (make == table.end()) {
    std::string known;
    for (const auto& [name, f] : table) known += (known.empty() ? "" : ", ") + name;
    std::cerr << fmt::format("cgda-echo: topic '{}' has type '{}', which cgda-echo cannot print (it knows {})\n",
                             topic, type, known);
    return 2;
  }
  Printer printer(count);
  auto echo = make->second(participant, topic, qos, printer);
  const long printed = printer.wait(deadline);
  echo.reset();
  if (interrupted) return 130;
  if (count > 0 && printed < count) {
    std::cerr << fmt::format("cgda-echo: {} of {} samples of '{}' within {} s\n", printed, count, topic, timeout_s);
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "cgda-echo: lists the DDS topics of a cgda system or prints one topic's samples as JSON lines.\n"
      "Joins on loopback only (the framework's default participant) unless --config names a [dds] table\n"
      "with interfaces/peers, or FASTRTPS_DEFAULT_PROFILES_FILE points to an XML profile.",
      "cgda-echo"};
  cgda::cli::setup(app, "cgda-echo");
  std::string topic;
  bool list = false;
  long count = 0;
  double timeout_s = -1;
  std::optional<int> domain;
  std::string type;
  std::string config_file;
  app.footer(
      "Printing a topic, cgda-echo warns on stderr after 3 s when no writer of it has been discovered\n"
      "(naming the domain and the topics it knows) and goes on waiting. The domain is --domain, else the\n"
      "--config [dds] domain, else CGDA_DOMAIN, else 0. Exit status: 0 ok; 1 nothing (or fewer than\n"
      "--count samples) within --duration; 2 the command line or config is wrong; 130 interrupted.");
  app.add_option("topic", topic,
                 "Topic to print, e.g. teo/rightArm/state or cgda/progress; a name starting with '/' is a\n"
                 "ROS 2 topic (/joint_states is rt/joint_states on the wire)");
  app.add_flag("--list,-l", list,
               "List the topics discovered (name, type, writers, readers, writer QoS; for a ROS 2 topic\n"
               "also its ROS 2 name and type, e.g. /joint_states sensor_msgs/msg/JointState)");
  app.add_option("--count,-n", count, "Stop after N samples (with --list: once N topics with writers are seen)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--duration,-t", timeout_s,
                 "Give up after S seconds (default: 3 for --list, no limit when printing a topic)")
      ->check(cgda::cli::kSeconds);
  app.add_option("--domain,-d", domain, "DDS domain id (default: the --config [dds] domain, else env CGDA_DOMAIN, else 0)")
      ->check(CLI::Range(0, cgda::dds::kMaxDomainId));
  app.add_option("--type", type, "DDS type name, when discovery does not tell it (e.g. cgda::msg::JointState)");
  app.add_option("--config,-c", config_file, "TOML file whose [dds] table sets up the participant");
  std::string security_dir, identity;
  cgda::dds::tools::add_security_options(app, security_dir, identity, "--config's [dds.security]", "tool, read-only");
  if (const auto status = cgda::cli::parse(app, argc, argv)) return *status;

  if (list == !topic.empty()) {
    std::cerr << "cgda-echo: give either --list or a TOPIC (see --help)\n";
    return 2;
  }
  // The stop signals (signal_stop.h): blocked before any DDS thread, taken
  // by a thread of their own that asks the loop to end as on --duration.
  cgda::cli::SignalStop signals("cgda-echo", "stopping (send it again to exit at once)");
  signals.on_stop([](const std::string&) { interrupted = true; });
  try {
    cgda::dds::ParticipantOptions options =
        cgda::dds::tools::participant_options(config_file, domain, security_dir, identity, "tool");
    options.name = "cgda-echo";
    Discovery discovery;
    options.on_endpoint = [&discovery](const cgda::dds::DiscoveredEndpoint& e) { discovery.on_endpoint(e); };
    cgda::dds::Participant participant(options);
    if (!topic.empty() && topic.front() == '/') topic = cgda::dds::ros2::wire_topic(topic);
    if (list) return list_topics(participant, discovery, count, timeout_s < 0 ? 3.0 : timeout_s);
    return echo_topic(participant, discovery, topic, type, count, timeout_s < 0 ? 0.0 : timeout_s);
  } catch (const std::exception& e) {
    std::cerr << "cgda-echo: " << e.what() << '\n';
    return 2;
  }
}
