#include "cgda/dds/ros2_samples.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace cgda::dds::ros2 {

std::string joint_state_problem(const ros2_msg::JointState& s) {
  if (s.name().empty()) return "a JointState with no joint names";
  if (s.name().size() != s.position().size())
    return fmt::format("a JointState with {} names but {} positions", s.name().size(), s.position().size());
  for (std::size_t k = 0; k < s.name().size(); ++k) {
    if (!std::isfinite(s.position()[k]))
      return fmt::format("a JointState whose position of joint '{}' is not finite", s.name()[k]);
    if (std::find(s.name().begin(), s.name().begin() + static_cast<long>(k), s.name()[k]) !=
        s.name().begin() + static_cast<long>(k))
      return fmt::format("a JointState that names joint '{}' twice", s.name()[k]);
  }
  return {};
}

std::string wrench_problem(const ros2_msg::WrenchStamped& w) {
  const Wrench v = wrench_of(w);
  static const char* names[] = {"force.x", "force.y", "force.z", "torque.x", "torque.y", "torque.z"};
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) return fmt::format("a WrenchStamped whose wrench.{} is not finite", names[i]);
  return {};
}

Wrench wrench_of(const ros2_msg::WrenchStamped& w) {
  const auto& f = w.wrench().force();
  const auto& t = w.wrench().torque();
  return {f.x(), f.y(), f.z(), t.x(), t.y(), t.z()};
}

std::optional<Image> image_of(const ros2_msg::Image& m, std::string& problem) {
  const bool bgr = m.encoding() == "bgr8";
  if (!bgr && m.encoding() != "rgb8") {
    problem = fmt::format("an Image with encoding '{}' (rgb8 or bgr8 expected)", m.encoding());
    return std::nullopt;
  }
  if (m.width() == 0 || m.height() == 0) {
    problem = fmt::format("an empty Image ({} x {})", m.width(), m.height());
    return std::nullopt;
  }
  const std::size_t row = static_cast<std::size_t>(m.width()) * 3;
  if (m.step() < row || m.data().size() != static_cast<std::size_t>(m.step()) * m.height()) {
    problem = fmt::format("an Image of {} x {} {} with step {} and {} bytes (expected step >= {} and step * height "
                          "bytes)",
                          m.width(), m.height(), m.encoding(), m.step(), m.data().size(), row);
    return std::nullopt;
  }
  Image out{static_cast<int>(m.width()), static_cast<int>(m.height()), {}};
  out.rgb.resize(row * m.height());
  for (std::size_t y = 0; y < m.height(); ++y) {
    const auto* in = m.data().data() + y * m.step();
    auto* to = out.rgb.data() + y * row;
    if (!bgr) {
      std::copy(in, in + row, to);
      continue;
    }
    for (std::size_t x = 0; x < row; x += 3) {
      to[x] = in[x + 2];
      to[x + 1] = in[x + 1];
      to[x + 2] = in[x];
    }
  }
  return out;
}

bool JointPositionsByName::take(const ros2_msg::JointState& s, std::string& problem) {
  problem = joint_state_problem(s);
  if (!problem.empty()) return false;
  for (std::size_t k = 0; k < s.name().size(); ++k) {
    if (!positions_.contains(s.name()[k])) order_.push_back(s.name()[k]);
    positions_[s.name()[k]] = s.position()[k];
  }
  newest_stamp_s_ = std::max(newest_stamp_s_, to_seconds(s.header().stamp()));
  return true;
}

std::optional<double> JointPositionsByName::position(const std::string& joint) const {
  const auto it = positions_.find(joint);
  if (it == positions_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::string> JointPositionsByName::names() const { return order_; }

}  // namespace cgda::dds::ros2
