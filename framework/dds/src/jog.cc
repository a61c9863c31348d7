#include "cgda/dds/jog.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <thread>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "cgda/dds/participant.h"
#include "cgda/dds/publisher.h"
#include "cgda/dds/security.h"
#include "cgda/dds/stamp.h"
#include "cgda/dds/subscriber.h"
#include "cgda/error.h"
#include "cgda/host.h"
#include "cgda/msg/joint_command.h"
#include "cgda/msg/joint_state.h"
#include "cgda/plugin.h"
#include "world_options.h"

namespace cgda::dds {
namespace {

std::array<int, 3> tool_columns(const Simulator& mind) {
  const std::vector<std::string> names = mind.feature_names();
  std::array<int, 3> out{};
  const char* axes[] = {"ee_x", "ee_y", "ee_z"};
  for (int k = 0; k < 3; ++k) {
    const auto it = std::find(names.begin(), names.end(), axes[k]);
    if (it == names.end())
      throw Error(fmt::format("the mind gives no tool position (feature '{}'), so the tool cannot be jogged; jog "
                              "its joints instead",
                              axes[k]));
    out[static_cast<std::size_t>(k)] = static_cast<int>(it - names.begin());
  }
  return out;
}

void sync_to(Simulator& mind, std::span<const double> q) {
  SensorData d;
  d.joint_names = mind.joint_names();
  d.joint_positions.assign(q.begin(), q.end());
  mind.sync(d);
}

}  // namespace

Eigen::Vector3d tool_point(Simulator& mind, std::span<const double> q) {
  const std::array<int, 3> col = tool_columns(mind);
  sync_to(mind, q);
  std::vector<double> f(mind.feature_names().size());
  mind.features(f);
  return {f[static_cast<std::size_t>(col[0])], f[static_cast<std::size_t>(col[1])],
          f[static_cast<std::size_t>(col[2])]};
}

std::vector<double> tool_step(Simulator& mind, std::span<const double> q0, std::span<const int> movable,
                              const Eigen::Vector3d& delta) {
  const auto limits = mind.joint_limits();
  const Eigen::Vector3d goal = tool_point(mind, q0) + delta;
  std::vector<double> q(q0.begin(), q0.end());
  // A small step of the tool is a small step of the joints: a few
  // Gauss-Newton iterations, damped so that a pose near a singularity
  // moves little rather than far.
  constexpr double kDamping = 0.01, kProbe = 1e-6;
  for (int iteration = 0; iteration < 8; ++iteration) {
    const Eigen::Vector3d at = tool_point(mind, q), error = goal - at;
    if (error.norm() < 1e-5) break;
    Eigen::MatrixXd jacobian(3, static_cast<Eigen::Index>(movable.size()));
    for (std::size_t k = 0; k < movable.size(); ++k) {
      std::vector<double> probe = q;
      probe[static_cast<std::size_t>(movable[k])] += kProbe;
      jacobian.col(static_cast<Eigen::Index>(k)) = (tool_point(mind, probe) - at) / kProbe;
    }
    const Eigen::Matrix3d jjt = jacobian * jacobian.transpose() + kDamping * kDamping * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd dq = jacobian.transpose() * jjt.ldlt().solve(error);
    for (std::size_t k = 0; k < movable.size(); ++k) {
      const auto i = static_cast<std::size_t>(movable[k]);
      q[i] = std::clamp(q[i] + dq[static_cast<Eigen::Index>(k)], limits[i].first, limits[i].second);
    }
  }
  sync_to(mind, q0);
  return q;
}

struct Jog::Impl {
  std::shared_ptr<Simulator> mind;
  world::WorldOptions world;
  std::size_t part = 0;
  double max_velocity = 0.5;
  std::unique_ptr<Participant> participant;
  std::vector<std::unique_ptr<Subscriber<msg::JointState>>> states;  // one per part
  std::unique_ptr<Publisher<msg::JointCommand>> commands;
  std::mutex mutex;
  std::uint64_t next_id = 1;
  std::vector<double> last_target;  // the part's, joints() order
  std::chrono::steady_clock::time_point last_sent;

  const world::Part& the_part() const { return world.parts[part]; }

  // The mind's joints where the parts were last read (a part not read yet:
  // where the mind starts).
  std::vector<double> mind_joints() const {
    mind->reset();
    std::vector<double> q = mind->joint_positions();
    for (std::size_t p = 0; p < world.parts.size(); ++p) {
      const auto s = states[p]->latest();
      if (!s || s->data.positions().size() != world.parts[p].index.size()) continue;
      for (std::size_t k = 0; k < world.parts[p].index.size(); ++k)
        q[static_cast<std::size_t>(world.parts[p].index[k])] = s->data.positions()[k];
    }
    return q;
  }

  // Sends `target` (joints() order) once it is within limits and its path
  // keeps the arm out of the world.
  Step send(std::vector<double> target, const std::vector<double>& from_mind, const std::string& what) {
    Step step;
    const auto limits = mind->joint_limits();
    const world::Part& p = the_part();
    std::string clamped;
    for (std::size_t k = 0; k < target.size(); ++k) {
      const auto [lo, hi] = limits[static_cast<std::size_t>(p.index[k])];
      if (target[k] < lo || target[k] > hi) {
        target[k] = std::clamp(target[k], lo, hi);
        clamped += (clamped.empty() ? "" : ", ") + p.link.joints[k];
      }
    }
    std::vector<double> q = from_mind;
    for (std::size_t k = 0; k < target.size(); ++k) q[static_cast<std::size_t>(p.index[k])] = target[k];
    sync_to(*mind, from_mind);
    mind->move(q);
    if (const std::optional<Collision> c = mind->collision()) {
      step.message = fmt::format("{}: not sent: its path takes link '{}' into object '{}'", what, c->link, c->object);
      return step;
    }
    msg::JointCommand command;
    command.stamp(now_stamp());
    command.part(p.link.name);
    command.id(next_id++);
    command.move(0);
    command.names(p.link.joints);
    command.positions(target);
    command.max_velocity(max_velocity);
    if (!commands->write(command)) {
      step.message = fmt::format("{}: not sent: the command writer refused it", what);
      return step;
    }
    last_target = target;
    last_sent = std::chrono::steady_clock::now();
    step.sent = true;
    step.target = std::move(target);
    step.message = clamped.empty() ? what : fmt::format("{} (at the limit of {})", what, clamped);
    return step;
  }

  // Where a step starts: the last target while the part follows it (its
  // state echoes the last command, or that command is under 3 s old and
  // the echo still to come: quick keys add up), else where the part is.
  std::optional<std::vector<double>> base() const {
    const auto s = states[part]->latest();
    if (!s || s->data.positions().size() != the_part().index.size()) return std::nullopt;
    const bool following = s->data.command_id() == next_id - 1 ||
                           std::chrono::steady_clock::now() - last_sent < std::chrono::seconds(3);
    if (!last_target.empty() && following) return last_target;
    return std::vector<double>(s->data.positions().begin(), s->data.positions().end());
  }
};

Jog::Jog(const Config& config, const Options& options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const PluginLoader loader(plugin_search_paths(config));
  const Config sim_table = config.section("simulator");
  m.mind = loader.create<Simulator>(sim_table.get_string("plugin"), sim_table);
  m.world = world::WorldOptions::read(config.section("robot"), *m.mind);
  if (options.part.empty()) {
    for (std::size_t p = 1; p < m.world.parts.size(); ++p)
      if (m.world.parts[p].index.size() > m.world.parts[m.part].index.size()) m.part = p;
  } else {
    std::string names;
    for (std::size_t p = 0; p < m.world.parts.size(); ++p) {
      if (m.world.parts[p].link.name == options.part) m.part = p, names.clear();
      names += (names.empty() ? "" : ", ") + m.world.parts[p].link.name;
      if (m.world.parts[p].link.name == options.part) break;
    }
    if (m.world.parts[m.part].link.name != options.part)
      throw Error(fmt::format("--part {}: the config's [robot] has no such part; its parts: {}", options.part, names));
  }
  require(std::isfinite(options.max_velocity) && options.max_velocity > 0,
          fmt::format("--max-velocity: expected a finite speed > 0 [rad/s], found {}", options.max_velocity));
  m.max_velocity = options.max_velocity;

  ParticipantOptions participant;
  if (auto table = config.optional_section("dds")) participant = ParticipantOptions::from_config(*table);
  if (options.domain) participant.domain_id = options.domain;
  if (auto security = SecurityFiles::from_options(options.security_dir, options.identity, "host"))
    participant.security = security;
  participant.name = "cgda_jog";
  m.participant = std::make_unique<Participant>(participant);
  for (const world::Part& p : m.world.parts)
    m.states.push_back(std::make_unique<Subscriber<msg::JointState>>(*m.participant, p.link.state_topic, Qos::sensor()));
  m.commands = std::make_unique<Publisher<msg::JointCommand>>(*m.participant, m.the_part().link.command_topic,
                                                               Qos::command());
}

Jog::~Jog() = default;

const std::string& Jog::part() const { return impl_->the_part().link.name; }
const std::vector<std::string>& Jog::joints() const { return impl_->the_part().link.joints; }
std::string Jog::state_topic() const { return impl_->the_part().link.state_topic; }
std::string Jog::command_topic() const { return impl_->the_part().link.command_topic; }
int Jog::domain_id() const { return impl_->participant->domain_id(); }

std::vector<std::pair<double, double>> Jog::limits() const {
  const auto all = impl_->mind->joint_limits();
  std::vector<std::pair<double, double>> out;
  for (const int i : impl_->the_part().index) out.push_back(all[static_cast<std::size_t>(i)]);
  return out;
}

std::optional<Jog::State> Jog::state() const {
  const auto s = impl_->states[impl_->part]->latest();
  if (!s) return std::nullopt;
  return State{std::vector<double>(s->data.positions().begin(), s->data.positions().end()), s->data.controller(),
               s->data.refusing(), s->age().count(), s->data.command_id()};
}

std::optional<Eigen::Vector3d> Jog::tool() const {
  std::lock_guard lock(impl_->mutex);
  if (!impl_->states[impl_->part]->latest()) return std::nullopt;
  try {
    return tool_point(*impl_->mind, impl_->mind_joints());
  } catch (const Error&) {
    return std::nullopt;  // a mind without a tool point: joints only
  }
}

Jog::Step Jog::joint(std::size_t index, double delta_rad) {
  std::lock_guard lock(impl_->mutex);
  Impl& m = *impl_;
  require(index < joints().size(), fmt::format("jog: joint {} of part '{}', which has {}", index + 1, part(),
                                                joints().size()));
  const auto base = m.base();
  if (!base) return {false, fmt::format("no state read yet on {}: nothing sent", state_topic()), {}};
  std::vector<double> target = *base;
  target[index] += delta_rad;
  return m.send(std::move(target), m.mind_joints(),
                fmt::format("{} {:+.1f} deg", joints()[index], delta_rad * 180 / M_PI));
}

Jog::Step Jog::tool(const Eigen::Vector3d& delta_m) {
  std::lock_guard lock(impl_->mutex);
  Impl& m = *impl_;
  const auto base = m.base();
  if (!base) return {false, fmt::format("no state read yet on {}: nothing sent", state_topic()), {}};
  std::vector<double> q = m.mind_joints();
  for (std::size_t k = 0; k < base->size(); ++k) q[static_cast<std::size_t>(m.the_part().index[k])] = (*base)[k];
  const std::string what = fmt::format("tool {:+.0f} {:+.0f} {:+.0f} mm", delta_m.x() * 1e3, delta_m.y() * 1e3,
                                       delta_m.z() * 1e3);
  std::vector<double> moved;
  try {
    moved = tool_step(*m.mind, q, m.the_part().index, delta_m);
  } catch (const Error& e) {
    return {false, e.what(), {}};
  }
  std::vector<double> target;
  for (const int i : m.the_part().index) target.push_back(moved[static_cast<std::size_t>(i)]);
  return m.send(std::move(target), q, what);
}

bool Jog::wait(const Step& step, double timeout_s) const {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (const auto s = state(); s && s->positions.size() == step.target.size()) {
      bool there = true;
      for (std::size_t k = 0; k < step.target.size(); ++k)
        there = there && std::abs(s->positions[k] - step.target[k]) < 1e-3;
      if (there) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

Jog::Step Jog::hold() {
  std::lock_guard lock(impl_->mutex);
  Impl& m = *impl_;
  const auto s = m.states[m.part]->latest();
  if (!s) return {false, fmt::format("no state read yet on {}: nothing sent", state_topic()), {}};
  return m.send(std::vector<double>(s->data.positions().begin(), s->data.positions().end()), m.mind_joints(), "hold");
}

}  // namespace cgda::dds
