#include "teo_samples.h"

#include <algorithm>
#include <climits>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::teo {

std::vector<double> state_positions(const msg::JointState& state, const std::vector<std::string>& joints,
                                    const std::string& topic) {
  require(state.names().size() == state.positions().size(),
          fmt::format("teo: '{}': a state with {} names but {} positions", topic, state.names().size(),
                      state.positions().size()));
  std::vector<double> out;
  out.reserve(joints.size());
  for (const auto& joint : joints) {
    auto it = std::find(state.names().begin(), state.names().end(), joint);
    if (it == state.names().end()) {
      std::string names;
      for (const auto& n : state.names()) names += (names.empty() ? "" : ", ") + n;
      throw Error(fmt::format("teo: '{}' has no joint '{}' (its states name: {})", topic, joint, names));
    }
    const double v = state.positions()[static_cast<std::size_t>(it - state.names().begin())];
    require(std::isfinite(v), fmt::format("teo: '{}': joint '{}' position is not finite", topic, joint));
    out.push_back(v);
  }
  return out;
}

Wrench wrench_of(const msg::Wrench& v, const std::string& topic) {
  const Wrench out{v.fx(), v.fy(), v.fz(), v.tx(), v.ty(), v.tz()};
  for (double x : out) require(std::isfinite(x), fmt::format("teo: '{}': a wrench value is not finite", topic));
  return out;
}

Image image_of(const msg::Image& f, const std::string& topic) {
  require(f.encoding() == "rgb8", fmt::format("teo: '{}': expected encoding 'rgb8', found '{}'", topic, f.encoding()));
  // cgda::Image keeps its sides as int: a side beyond INT_MAX would turn
  // negative, and width * height * 3 of two such sides wraps in 64 bits.
  require(f.width() <= INT_MAX && f.height() <= INT_MAX,
          fmt::format("teo: '{}': a {}x{} frame is larger than a frame can be", topic, f.width(), f.height()));
  const std::size_t bytes = static_cast<std::size_t>(f.width()) * f.height() * 3;
  require(f.data().size() == bytes, fmt::format("teo: '{}': a {}x{} rgb8 frame needs {} bytes, found {}", topic,
                                                f.width(), f.height(), bytes, f.data().size()));
  Image image;
  image.width = static_cast<int>(f.width());
  image.height = static_cast<int>(f.height());
  image.rgb = f.data();
  return image;
}

}  // namespace cgda::teo
