#include "ros2_streams.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::ros2 {

using Seconds = std::chrono::duration<double>;

JointPositions::JointPositions(std::vector<std::string> joints, std::string topic)
    : joints_(std::move(joints)), topic_(std::move(topic)) {
  latest_.positions.assign(joints_.size(), 0.0);
  latest_.arrival.assign(joints_.size(), Clock::time_point{});
  latest_.known.assign(joints_.size(), false);
}

bool JointPositions::take(const dds::ros2_msg::JointState& s, Clock::time_point arrival) {
  std::string bad;
  if (s.name().size() != s.position().size()) {
    bad = fmt::format("a JointState with {} names but {} positions", s.name().size(), s.position().size());
  }
  // Where each of the robot's joints is in this sample (npos: not in it).
  std::vector<std::size_t> at(joints_.size(), std::string::npos);
  for (std::size_t j = 0; bad.empty() && j < joints_.size(); ++j) {
    auto it = std::find(s.name().begin(), s.name().end(), joints_[j]);
    if (it == s.name().end()) continue;
    at[j] = static_cast<std::size_t>(it - s.name().begin());
    if (!std::isfinite(s.position()[at[j]]))
      bad = fmt::format("a JointState with joint '{}' at {} (not a finite position)", joints_[j], s.position()[at[j]]);
  }
  std::lock_guard lock(mutex_);
  if (!bad.empty()) {
    ++refused_;
    if (!bad_) bad_ = bad;
    return false;
  }
  seen_names_ = s.name();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (at[j] == std::string::npos) continue;
    latest_.positions[j] = s.position()[at[j]];
    latest_.arrival[j] = arrival;
    latest_.known[j] = true;
    latest_.newest_stamp_s = std::max(latest_.newest_stamp_s, dds::ros2::to_seconds(s.header().stamp()));
  }
  return true;
}

JointPositions::Snapshot JointPositions::snapshot() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

std::vector<double> JointPositions::check(double stale_after_s, double* newest_stamp_s) {
  std::lock_guard lock(mutex_);
  if (bad_) {
    const std::string what = *bad_;
    bad_.reset();
    throw Error(fmt::format("ros2: {} sent {}; refused ({} malformed so far)", topic_, what, refused_));
  }
  const auto now = Clock::now();
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!latest_.known[j]) {
      throw Error(fmt::format("ros2: {} has no joint '{}' (its latest JointState names: {})", topic_, joints_[j],
                              seen_names_.empty() ? std::string("none") : fmt::format("{}", fmt::join(seen_names_, ", "))));
    }
    const double age = Seconds(now - latest_.arrival[j]).count();
    if (age > stale_after_s) {
      throw Error(fmt::format("ros2: the joint state stream {} went quiet: joint '{}' last heard of {:.3f} s ago "
                              "(stale_after_s = {})",
                              topic_, joints_[j], age, stale_after_s));
    }
  }
  if (newest_stamp_s) *newest_stamp_s = latest_.newest_stamp_s;
  return latest_.positions;
}

std::string JointPositions::missing() const {
  std::lock_guard lock(mutex_);
  std::string out;
  for (std::size_t j = 0; j < joints_.size(); ++j)
    if (!latest_.known[j]) out += (out.empty() ? "" : ", ") + joints_[j];
  return out;
}

std::uint64_t JointPositions::refused() const {
  std::lock_guard lock(mutex_);
  return refused_;
}

Image image_from_ros(const dds::ros2_msg::Image& f, const std::string& topic) {
  const std::string& encoding = f.encoding();
  require(encoding == "rgb8" || encoding == "bgr8",
          fmt::format("ros2: {}: expected an image encoded 'rgb8' or 'bgr8', found '{}'", topic, encoding));
  require(f.width() > 0 && f.height() > 0 && f.width() <= 65536 && f.height() <= 65536,
          fmt::format("ros2: {}: a {}x{} image (expected 1 to 65536 pixels each way)", topic, f.width(), f.height()));
  const std::size_t row = static_cast<std::size_t>(f.width()) * 3;
  require(f.step() >= row, fmt::format("ros2: {}: a {}x{} {} image with step {} (a row needs at least {} bytes)",
                                       topic, f.width(), f.height(), encoding, f.step(), row));
  const std::size_t bytes = static_cast<std::size_t>(f.step()) * f.height();
  require(f.data().size() == bytes, fmt::format("ros2: {}: a {}x{} {} image with step {} needs {} bytes, found {}",
                                                topic, f.width(), f.height(), encoding, f.step(), bytes,
                                                f.data().size()));
  Image out;
  out.width = static_cast<int>(f.width());
  out.height = static_cast<int>(f.height());
  out.rgb.resize(row * f.height());
  const bool bgr = encoding == "bgr8";
  for (std::size_t y = 0; y < f.height(); ++y) {
    const std::uint8_t* in = f.data().data() + y * f.step();
    std::uint8_t* o = out.rgb.data() + y * row;
    if (!bgr) {
      std::copy(in, in + row, o);
      continue;
    }
    for (std::size_t x = 0; x < row; x += 3) {
      o[x] = in[x + 2];
      o[x + 1] = in[x + 1];
      o[x + 2] = in[x];
    }
  }
  return out;
}

Wrench wrench_from_ros(const dds::ros2_msg::WrenchStamped& s, const std::string& topic) {
  const auto& f = s.wrench().force();
  const auto& t = s.wrench().torque();
  const Wrench w{f.x(), f.y(), f.z(), t.x(), t.y(), t.z()};
  for (double v : w) require(std::isfinite(v), fmt::format("ros2: {}: a wrench value is not finite ({})", topic, v));
  return w;
}

}  // namespace cgda::ros2
