#include "live.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cgda/dds/robot_table.h"
#include "cgda/dds/ros2.h"
#include "cgda/dds/ros2_samples.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"
#include "cgda/dds/types.h"
#include "cgda/error.h"
#include "replay.h"
#include "scene_json.h"

namespace cgda::view {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
constexpr auto kFramePeriod = std::chrono::milliseconds(15);

}  // namespace

struct Live::Impl {
  Impl(const Host& host, const dds::ParticipantOptions& options, const std::string& world_topic)
      : participant(options) {
    MentalExecution mind = host.mind();
    sim = mind.simulator().clone();
    ghost_sim = sim->clone();
    document = action_document(host, sim->joint_names(), sim->scene());
    joint_names = sim->joint_names();
    positions = sim->joint_positions();
    const Config robot = host.config().section("robot");
    const std::string plugin = robot.get_string("plugin");
    std::string world_name = world_topic;
    if (std::optional<dds::RobotLink::Defaults> defaults = dds::RobotLink::of_plugin(plugin)) {
      // A robot on cgda's topics (dds_robot, or teo): its streams as its
      // driver reads them, and the camera "camera" unless the table says.
      defaults->camera = "camera";
      const dds::RobotLink link = dds::RobotLink::from_config(robot, *defaults);
      for (const dds::RobotPart& part : link.parts)
        states.push_back(std::make_unique<dds::Subscriber<msg::JointState>>(
            participant, part.state_topic, dds::Qos::sensor(), [this](const dds::Received<msg::JointState>& s) {
              take_joints(s.data.names(), s.data.positions());
            }));
      if (!link.image_topic.empty())
        image = std::make_unique<dds::Subscriber<msg::Image>>(
            participant, link.image_topic, dds::Qos::sensor(), [this](const dds::Received<msg::Image>& s) {
              const msg::Image& im = s.data;
              if (im.encoding() != "rgb8" || im.data().size() != std::size_t{im.width()} * im.height() * 3) return;
              take_image(Image{static_cast<int>(im.width()), static_cast<int>(im.height()), im.data()});
            });
      if (world_name.empty()) world_name = dds::topics::world_state(link.robot);
    } else if (plugin == "ros2") {
      // ROS 2's own topics (docs/ros2.md): joint states and the camera.
      const std::string joints_topic =
          dds::ros2::wire_topic(robot.get_string("joint_states_topic", std::string("/joint_states")));
      ros2_states = std::make_unique<dds::Subscriber<dds::ros2_msg::JointState>>(
          participant, joints_topic, dds::ros2::sensor_data_qos(),
          [this](const dds::Received<dds::ros2_msg::JointState>& s) {
            if (dds::ros2::joint_state_problem(s.data).empty()) take_joints(s.data.name(), s.data.position());
          });
      const std::string image_topic = robot.get_string("image_topic", std::string());
      if (!image_topic.empty())
        ros2_image = std::make_unique<dds::Subscriber<dds::ros2_msg::Image>>(
            participant, dds::ros2::wire_topic(image_topic), dds::ros2::sensor_data_qos(),
            [this](const dds::Received<dds::ros2_msg::Image>& s) {
              std::string problem;
              if (auto im = dds::ros2::image_of(s.data, problem)) take_image(std::move(*im));
            });
    } else {
      throw Error(fmt::format("{}: cgda-view --live follows a robot on cgda's DDS topics (plugin \"dds_robot\", or "
                              "\"teo\") or on ROS 2's (plugin \"ros2\"); this config's robot is '{}'",
                              robot.where("plugin"), plugin));
    }
    if (!world_name.empty())
      world = std::make_unique<dds::Subscriber<msg::WorldState>>(
          participant, world_name, dds::topics::qos_for(world_name), [this](const dds::Received<msg::WorldState>& s) {
            std::lock_guard lock(mutex);
            estimates.clear();
            for (const auto& e : s.data.estimates()) estimates[e.name()] = e.values();
            changed = true;
            wake.notify_all();
          });
    target = std::make_unique<dds::Subscriber<msg::MoveTarget>>(
        participant, std::string(dds::topics::kTarget), dds::topics::qos_for(dds::topics::kTarget),
        [this](const dds::Received<msg::MoveTarget>& s) {
          std::lock_guard lock(mutex);
          target_move = s.data.move();
          target_names = s.data.names();
          target_positions = s.data.positions();
          changed = true;
          wake.notify_all();
        });
    progress = std::make_unique<dds::Subscriber<msg::ExecutionProgress>>(
        participant, std::string(dds::topics::kProgress), dds::topics::qos_for(dds::topics::kProgress),
        [this](const dds::Received<msg::ExecutionProgress>& s) {
          const auto& p = s.data;
          std::vector<double> predicted;
          if (p.divergence().size() == p.features().size())
            for (std::size_t k = 0; k < p.features().size(); ++k) predicted.push_back(p.features()[k] - p.divergence()[k]);
          std::lock_guard lock(mutex);
          const bool retry = !steps.empty() && steps.back()["goal"] == p.goal();
          steps.push_back({{"goal", p.goal()},
                           {"retry", retry},
                           {"features", p.features()},
                           {"predicted", predicted},
                           {"rit_s", p.rit_s()},
                           {"evaluations", p.step_evaluations()}});
          perceived_move = p.step();
          changed = true;
          wake.notify_all();
        });
    producer = std::thread([this] { produce(); });
  }

  void take_joints(const std::vector<std::string>& names, const std::vector<double>& values) {
    std::lock_guard lock(mutex);
    for (std::size_t k = 0; k < names.size() && k < values.size(); ++k)
      for (std::size_t i = 0; i < joint_names.size(); ++i)
        if (joint_names[i] == names[k]) positions[i] = values[k];
    changed = true;
    wake.notify_all();
  }
  void take_image(Image im) {
    std::lock_guard lock(mutex);
    latest_image = std::move(im);
    ++images;
    changed = true;
    wake.notify_all();
  }

  ~Impl() {
    {
      std::lock_guard lock(mutex);
      stopping = true;
    }
    wake.notify_all();
    if (producer.joinable()) producer.join();
  }

  // Makes the newest frame whenever something arrived, at most every kFramePeriod.
  void produce() {
    SensorData sensed;
    sensed.joint_names = joint_names;
    for (;;) {
      std::unique_lock lock(mutex);
      // Frames only while a page is open: a viewer nobody looks at costs
      // the run nothing but its DDS readers.
      wake.wait(lock, [&] { return stopping || (changed && pages > 0); });
      if (stopping) return;
      changed = false;
      sensed.joint_positions = positions;
      sensed.world.clear();
      for (const auto& [name, values] : estimates) sensed.world[name] = values;
      const bool show_ghost = target_move > perceived_move && !target_names.empty();
      std::vector<std::string> ghost_names = target_names;
      std::vector<double> ghost_positions = target_positions;
      const long step_index = static_cast<long>(steps.size()) - 1;
      const long image_count = images;
      lock.unlock();

      json frame;
      try {
        sim->sync(sensed);
        frame = frame_json(sim->scene());
        if (show_ghost) {
          SensorData g;
          g.joint_names = std::move(ghost_names);
          g.joint_positions = std::move(ghost_positions);
          ghost_sim->sync(g);
          frame["ghost"] = links_json(ghost_sim->scene());
        } else {
          frame["ghost"] = nullptr;
        }
      } catch (const std::exception& e) {
        std::lock_guard relock(mutex);
        last_error = e.what();
        continue;
      }
      frame["step"] = step_index, frame["t"] = 1.0;
      frame["camera_image"] = image_count > 0 ? json(fmt::format("/api/camera/live.png?n={}", image_count)) : json(nullptr);
      {
        std::lock_guard relock(mutex);
        latest_frame = frame.dump();
        ++version;
        ++frame_count;
      }
      frames_ready.notify_all();
      std::this_thread::sleep_for(kFramePeriod);
    }
  }

  void stream(const Server::Send& send) {
    // Counted as open for as long as this call lasts (taken before `lock`,
    // so released after it).
    struct Open {
      Impl& impl;
      explicit Open(Impl& i) : impl(i) {
        std::lock_guard l(impl.mutex);
        ++impl.pages;
        impl.changed = true;  // a frame for the new page at once
        impl.wake.notify_all();
      }
      ~Open() {
        std::lock_guard l(impl.mutex);
        --impl.pages;
      }
    } open(*this);
    std::unique_lock lock(mutex);
    json doc = document;
    doc["steps"] = steps;
    std::size_t sent_steps = steps.size();
    lock.unlock();
    if (!send(doc.dump())) return;
    long seen = 0;
    for (;;) {
      lock.lock();
      frames_ready.wait_for(lock, std::chrono::milliseconds(500), [&] { return stopping || version != seen; });
      if (stopping) return;
      std::vector<std::string> out;
      for (; sent_steps < steps.size(); ++sent_steps) out.push_back(json{{"step", steps[sent_steps]}}.dump());
      if (version != seen && !latest_frame.empty()) out.push_back("{\"frame\":" + latest_frame + "}");
      seen = version;
      lock.unlock();
      for (const std::string& m : out)
        if (!send(m)) return;
    }
  }

  dds::Participant participant;
  std::unique_ptr<Simulator> sim, ghost_sim;
  json document;
  std::vector<std::string> joint_names;

  mutable std::mutex mutex;
  std::condition_variable wake, frames_ready;
  bool stopping = false, changed = true;
  int pages = 0;  // pages streaming now
  std::vector<double> positions;
  std::map<std::string, std::vector<double>> estimates;
  std::uint32_t target_move = 0, perceived_move = 0;
  std::vector<std::string> target_names;
  std::vector<double> target_positions;
  std::vector<json> steps;
  long images = 0;
  std::string latest_frame, last_error;
  long version = 0, frame_count = 0;

  std::vector<std::unique_ptr<dds::Subscriber<msg::JointState>>> states;
  std::unique_ptr<dds::Subscriber<msg::WorldState>> world;
  std::unique_ptr<dds::Subscriber<msg::MoveTarget>> target;
  std::unique_ptr<dds::Subscriber<msg::ExecutionProgress>> progress;
  std::unique_ptr<dds::Subscriber<msg::Image>> image;
  std::unique_ptr<dds::Subscriber<dds::ros2_msg::JointState>> ros2_states;
  std::unique_ptr<dds::Subscriber<dds::ros2_msg::Image>> ros2_image;
  std::optional<Image> latest_image;
  std::thread producer;
};

Live::Live(const Host& host, const dds::ParticipantOptions& participant, const std::string& world_topic)
    : impl_(std::make_unique<Impl>(host, participant, world_topic)) {}
Live::~Live() = default;

void Live::stream(const Server::Send& send) { impl_->stream(send); }

std::optional<std::string> Live::camera_png() const {
  std::optional<Image> im;
  {
    std::lock_guard lock(impl_->mutex);
    im = impl_->latest_image;
  }
  if (!im) return std::nullopt;
  const cv::Mat rgb(im->height, im->width, CV_8UC3, im->rgb.data());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", bgr, bytes);
  return std::string(bytes.begin(), bytes.end());
}

void Live::stop() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->wake.notify_all();
  impl_->frames_ready.notify_all();
}

long Live::frames() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->frame_count;
}

}  // namespace cgda::view
