// A scripted stand-in for the TEO robot side, in the test process: follows
// the joint commands of its body parts at a limited speed, publishes joint
// states, a wrench and a small camera image every `period`, and records
// every command it receives. Knobs: stuck (ignores commands), quiet (stops
// publishing a part's states); inject_*() writes one sample as it is given
// (a malformed one) from the fake's own writer.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/dds/topics.h"

namespace cgda::dds_robot::test {

struct FakePart {
  std::string name;
  std::vector<std::string> joints;
  std::vector<double> positions;  // initial [rad]
};

struct ReceivedCommand {
  std::string part;
  unsigned long long id = 0;
  std::uint32_t move = 0;
  std::vector<std::string> names;
  std::vector<double> positions;
  double max_velocity = 0;
  double sent_s = 0;  // stamp [s since epoch]
};

class FakeTeo {
 public:
  FakeTeo(int domain, std::vector<FakePart> parts, double speed_rad_s = 5.0,
          std::chrono::milliseconds period = std::chrono::milliseconds(5))
      : participant_(options(domain)), speed_(speed_rad_s), period_(period) {
    for (auto& part : parts) {
      auto link = std::make_unique<Link>();
      link->part = part;
      link->target = part.positions;
      link->states = std::make_unique<dds::Publisher<msg::JointState>>(
          participant_, dds::topics::joint_state("teo", part.name), dds::Qos::sensor());
      Link* raw = link.get();
      link->commands = std::make_unique<dds::Subscriber<msg::JointCommand>>(
          participant_, dds::topics::joint_command("teo", part.name), dds::Qos::command(),
          [this, raw](const dds::Received<msg::JointCommand>& c) { on_command(*raw, c.data); });
      links_.push_back(std::move(link));
    }
    wrench_ = std::make_unique<dds::Publisher<msg::Wrench>>(participant_, dds::topics::wrench("teo", "jr3"),
                                                            dds::Qos::sensor());
    camera_ = std::make_unique<dds::Publisher<msg::Image>>(participant_, dds::topics::image("teo", "camera"),
                                                           dds::Qos::sensor());
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeTeo() {
    stop_ = true;
    thread_.join();
  }

  void set_stuck(bool stuck) { stuck_ = stuck; }
  void set_quiet(const std::string& part, bool quiet) {
    std::lock_guard lock(mutex_);
    if (quiet) quiet_.insert(part);
    else quiet_.erase(part);
  }
  void inject_state(const std::string& part, const msg::JointState& s) {
    std::lock_guard lock(mutex_);
    for (auto& l : links_)
      if (l->part.name == part) l->states->write(s);
  }
  void inject_image(const msg::Image& image) {
    std::lock_guard lock(mutex_);
    camera_->write(image);
  }
  std::vector<ReceivedCommand> commands() const {
    std::lock_guard lock(mutex_);
    return received_;
  }
  std::vector<double> positions(const std::string& part) const {
    std::lock_guard lock(mutex_);
    for (const auto& l : links_) if (l->part.name == part) return l->part.positions;
    return {};
  }

 private:
  struct Link {
    FakePart part;
    std::vector<double> target;
    unsigned long long last_id = 0;
    std::unique_ptr<dds::Publisher<msg::JointState>> states;
    std::unique_ptr<dds::Subscriber<msg::JointCommand>> commands;
  };

  static dds::ParticipantOptions options(int domain) {
    dds::ParticipantOptions o;
    o.domain_id = domain;
    o.name = "fake_teo";
    return o;
  }

  void on_command(Link& link, const msg::JointCommand& c) {
    std::lock_guard lock(mutex_);
    received_.push_back({c.part(), c.id(), c.move(), c.names(), c.positions(), c.max_velocity(), dds::to_seconds(c.stamp())});
    if (stuck_) return;
    for (std::size_t k = 0; k < c.names().size(); ++k) {
      for (std::size_t i = 0; i < link.part.joints.size(); ++i) {
        if (link.part.joints[i] == c.names()[k]) link.target[i] = c.positions()[k];
      }
    }
    link.last_id = c.id();
  }

  void loop() {
    auto tick = std::chrono::steady_clock::now();
    const double dt = std::chrono::duration<double>(period_).count();
    msg::Image image;
    image.frame("camera");
    image.width(8);
    image.height(6);
    image.encoding("rgb8");
    image.data(std::vector<uint8_t>(8 * 6 * 3, 200));
    while (!stop_) {
      {
        std::lock_guard lock(mutex_);
        for (auto& l : links_) {
          for (std::size_t i = 0; i < l->part.positions.size(); ++i) {
            const double step = std::clamp(l->target[i] - l->part.positions[i], -speed_ * dt, speed_ * dt);
            l->part.positions[i] += step;
          }
          if (quiet_.count(l->part.name)) continue;
          msg::JointState s;
          s.stamp(dds::now_stamp());
          s.part(l->part.name);
          s.names(l->part.joints);
          s.positions(l->part.positions);
          s.command_id(l->last_id);
          l->states->write(s);
        }
      }
      msg::Wrench w;
      w.stamp(dds::now_stamp());
      w.frame("jr3");
      w.fz(-12.5);
      wrench_->write(w);
      image.stamp(dds::now_stamp());
      {
        std::lock_guard lock(mutex_);
        camera_->write(image);
      }
      tick += period_;
      std::this_thread::sleep_until(tick);
    }
  }

  dds::Participant participant_;
  double speed_;
  std::chrono::milliseconds period_;
  std::vector<std::unique_ptr<Link>> links_;
  std::unique_ptr<dds::Publisher<msg::Wrench>> wrench_;
  std::unique_ptr<dds::Publisher<msg::Image>> camera_;
  mutable std::mutex mutex_;
  std::vector<ReceivedCommand> received_;
  std::set<std::string> quiet_;
  std::atomic<bool> stuck_{false};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace cgda::dds_robot::test
