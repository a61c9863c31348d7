#include "dds_robot_samples.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include <fmt/format.h>

#include "cgda/dds/wire_text.h"
#include "cgda/error.h"

namespace cgda::dds_robot {

SampleFault check_state(const std::vector<std::string>& joints, const msg::JointState& s) {
  if (s.names().size() != s.positions().size())
    return {"with names and positions of different lengths",
            fmt::format("a state with {} names but {} positions", s.names().size(), s.positions().size())};
  if (!s.velocities().empty() && s.velocities().size() != s.names().size())
    return {"with names and velocities of different lengths",
            fmt::format("a state with {} names but {} velocities", s.names().size(), s.velocities().size())};
  for (const auto& joint : joints) {
    const auto it = std::find(s.names().begin(), s.names().end(), joint);
    if (it == s.names().end())
      return {"without a joint of the part",
              fmt::format("a state without joint '{}' ({} joints)", joint, s.names().size())};
    if (!std::isfinite(s.positions()[static_cast<std::size_t>(it - s.names().begin())]))
      return {"with a position not finite", fmt::format("a state where joint '{}' position is not finite", joint)};
  }
  return {};
}

SampleFault check_wrench(const msg::Wrench& w) {
  for (double x : {w.fx(), w.fy(), w.fz(), w.tx(), w.ty(), w.tz()})
    if (!std::isfinite(x)) return {"with a value not finite", "a wrench value is not finite"};
  return {};
}

SampleFault check_image(const msg::Image& f) {
  if (f.encoding() != "rgb8")
    return {"not rgb8", fmt::format("expected encoding 'rgb8', found '{}'", dds::wire_text(f.encoding(), 20))};
  // cgda::Image keeps its sides as int: a side beyond INT_MAX would turn
  // negative, and width * height * 3 of two such sides wraps in 64 bits.
  if (f.width() > INT_MAX || f.height() > INT_MAX)
    return {"larger than a frame can be", fmt::format("a {}x{} frame is larger than a frame can be", f.width(),
                                                      f.height())};
  const std::size_t bytes = static_cast<std::size_t>(f.width()) * f.height() * 3;
  if (f.width() == 0 || f.height() == 0 || f.data().size() != bytes)
    return {"whose bytes are not width x height x 3",
            fmt::format("a {}x{} rgb8 frame needs {} bytes, found {}", f.width(), f.height(), bytes, f.data().size())};
  return {};
}

std::vector<double> state_positions(const msg::JointState& state, const std::vector<std::string>& joints,
                                    const std::string& topic, const std::string& who) {
  require(state.names().size() == state.positions().size(),
          fmt::format("{}: '{}': a state with {} names but {} positions", who, topic, state.names().size(),
                      state.positions().size()));
  std::vector<double> out;
  out.reserve(joints.size());
  for (const auto& joint : joints) {
    auto it = std::find(state.names().begin(), state.names().end(), joint);
    if (it == state.names().end()) {
      std::string names;
      for (const auto& n : state.names()) names += (names.empty() ? "" : ", ") + dds::wire_text(n);
      names = dds::wire_text(names, 400);
      throw Error(fmt::format("{}: '{}' has no joint '{}' (its states name: {})", who, topic, joint, names));
    }
    const double v = state.positions()[static_cast<std::size_t>(it - state.names().begin())];
    require(std::isfinite(v), fmt::format("{}: '{}': joint '{}' position is not finite", who, topic, joint));
    out.push_back(v);
  }
  return out;
}

Wrench wrench_of(const msg::Wrench& v, const std::string& topic, const std::string& who) {
  const std::string why = check_wrench(v).text;
  require(why.empty(), fmt::format("{}: '{}': {}", who, topic, why));
  return Wrench{v.fx(), v.fy(), v.fz(), v.tx(), v.ty(), v.tz()};
}

Image image_of(const msg::Image& f, const std::string& topic, const std::string& who) {
  const std::string why = check_image(f).text;
  require(why.empty(), fmt::format("{}: '{}': {}", who, topic, why));
  Image image;
  image.width = static_cast<int>(f.width());
  image.height = static_cast<int>(f.height());
  image.rgb = f.data();
  return image;
}

}  // namespace cgda::dds_robot
