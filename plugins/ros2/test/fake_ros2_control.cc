#include "fake_ros2_control.h"

#include <algorithm>
#include <cmath>

namespace cgda::ros2::test {

namespace msg = dds::ros2_msg;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

namespace {
dds::ParticipantOptions participant_options(const FakeOptions& o) {
  dds::ParticipantOptions p;
  p.domain_id = dds::ros2::resolve_domain_id(o.domain);
  p.name = "fake_ros2_control";
  p.on_endpoint = o.on_endpoint;
  return p;
}
}  // namespace

FakeRos2Control::FakeRos2Control(FakeOptions options)
    : o_(std::move(options)), participant_(participant_options(o_)) {
  q_ = o_.initial.empty() ? std::vector<double>(o_.joints.size(), 0.0) : o_.initial;
  states_ = std::make_unique<dds::Publisher<msg::JointState>>(participant_, dds::ros2::wire_topic(o_.joint_states_topic),
                                                              dds::ros2::default_qos());
  if (!o_.wrench_topic.empty())
    wrench_ = std::make_unique<dds::Publisher<msg::WrenchStamped>>(participant_, dds::ros2::wire_topic(o_.wrench_topic),
                                                                   dds::ros2::default_qos());
  commands_ = std::make_unique<dds::Subscriber<msg::JointTrajectory>>(
      participant_, dds::ros2::wire_topic(o_.trajectory_topic), dds::ros2::default_qos(),
      [this](const dds::Received<msg::JointTrajectory>& t) { on_trajectory(t.data); });
  thread_ = std::thread([this] { loop(); });
}

FakeRos2Control::~FakeRos2Control() {
  stop_ = true;
  thread_.join();
  commands_.reset();  // no callback after this
}

// As joint_trajectory_controller: every joint named must be one of its own,
// every point must give a position for each; the trajectory starts now from
// where the joints are. Joints it does not name hold still.
void FakeRos2Control::on_trajectory(const msg::JointTrajectory& t) {
  std::vector<std::size_t> index;
  bool ok = !t.points().empty();
  for (const auto& name : t.joint_names()) {
    auto it = std::find(o_.joints.begin(), o_.joints.end(), name);
    ok = ok && it != o_.joints.end();
    index.push_back(static_cast<std::size_t>(it - o_.joints.begin()));
  }
  for (const auto& p : t.points()) {
    ok = ok && p.positions().size() == t.joint_names().size();
    for (double v : p.positions()) ok = ok && std::isfinite(v);
  }
  std::lock_guard lock(mutex_);
  if (!ok) {
    ++refused_;
    return;
  }
  way_ = {q_};
  way_t_ = {0.0};
  for (const auto& p : t.points()) {
    auto q = way_.back();
    for (std::size_t k = 0; k < index.size(); ++k) q[index[k]] = p.positions()[k];
    way_.push_back(q);
    way_t_.push_back(std::max(way_t_.back(), dds::ros2::to_seconds(p.time_from_start())));
  }
  way_start_ = Clock::now();
  accepted_.push_back(t);
}

void FakeRos2Control::loop() {
  const auto period = std::chrono::duration_cast<Clock::duration>(Seconds(1.0 / o_.rate_hz));
  auto last = Clock::now();
  for (auto tick = Clock::now(); !stop_; tick += period) {
    msg::JointState state;
    {
      std::lock_guard lock(mutex_);
      const auto now = Clock::now();
      const double dt = Seconds(now - last).count();
      last = now;
      if (!way_.empty() && !stuck_) {
        // Where the trajectory says the joints are now, reached no faster than max_speed.
        const double t = Seconds(now - way_start_).count();
        std::size_t s = 1;
        while (s + 1 < way_t_.size() && way_t_[s] < t) ++s;
        const double span = way_t_[s] - way_t_[s - 1];
        const double a = span <= 0 ? 1.0 : std::clamp((t - way_t_[s - 1]) / span, 0.0, 1.0);
        for (std::size_t j = 0; j < q_.size(); ++j) {
          const double want = way_[s - 1][j] + a * (way_[s][j] - way_[s - 1][j]);
          const double step = o_.max_speed * dt;
          q_[j] += std::clamp(want - q_[j], -step, step);
        }
      }
      // Its own order: the extra joints first, then the driven ones reversed.
      state.name(o_.extra_joints);
      std::vector<double> p(o_.extra_joints.size(), 0.0);
      for (std::size_t j = q_.size(); j-- > 0;) {
        state.name().push_back(o_.joints[j]);
        p.push_back(q_[j]);
      }
      if (!o_.malformed.empty() && static_cast<int>(accepted_.size()) >= o_.malformed_after) {
        if (o_.malformed == "counts") p.pop_back();
        if (o_.malformed == "nan" && !q_.empty()) p[o_.extra_joints.size() + q_.size() - 1] = std::nan("");
      }
      state.position(std::move(p));
    }
    if (publishing_) {
      state.header().stamp(dds::ros2::now_time());
      state.header().frame_id("");
      states_->write(state);
      ++published_;
      if (wrench_) {
        msg::WrenchStamped w;
        w.header().stamp(state.header().stamp());
        w.header().frame_id("ft_sensor");
        w.wrench().force().z(-2.5);
        w.wrench().torque().x(0.25);
        wrench_->write(w);
      }
    }
    std::this_thread::sleep_until(tick + period);
  }
}

std::vector<double> FakeRos2Control::positions() const {
  std::lock_guard lock(mutex_);
  return q_;
}

std::vector<msg::JointTrajectory> FakeRos2Control::trajectories() const {
  std::lock_guard lock(mutex_);
  return accepted_;
}

int FakeRos2Control::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

std::uint64_t FakeRos2Control::published() const { return published_; }
void FakeRos2Control::set_stuck(bool stuck) { stuck_ = stuck; }
void FakeRos2Control::set_publishing(bool on) { publishing_ = on; }
void FakeRos2Control::publish_raw(const msg::JointState& sample) { states_->write(sample); }

}  // namespace cgda::ros2::test
