// Object type "rigid_box": a box centred at the object's origin, edges
// along its axes (a table, an obstacle). What presses on it meets compliant
// contact; the camera sees it as one plain colour where it is in view and
// nearer than the rest. No state: it stays where the world file puts it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "cgda/plugin.h"
#include "cgda/world_object.h"
#include "config_vectors.h"
#include "contact_material.h"

namespace cgda::objects {
namespace {

class RigidBox final : public WorldObject {
 public:
  explicit RigidBox(const Config& c) : box_(contact_material(c)) {
    box_.shape = ContactSurface::Shape::box;
    const Eigen::Vector3d size = sim::read_vec3(c, "size_m");
    for (int k = 0; k < 3; ++k)
      if (!(size[k] >= 1e-3 && size[k] <= 100))
        c.fail("size_m", fmt::format("expected sizes within [0.001, 100] m, found {}", size[k]));
    box_.half_extents_m = size / 2;
    if (c.has("colour")) {
      const std::vector<double> rgb = c.get_numbers("colour");
      if (rgb.size() != 3 || std::any_of(rgb.begin(), rgb.end(), [](double v) { return !(v >= 0 && v <= 255); }))
        c.fail("colour", fmt::format("expected 3 values within [0, 255] (red, green, blue), found {}", rgb.size()));
      for (int k = 0; k < 3; ++k) colour_[k] = static_cast<std::uint8_t>(std::lround(rgb[static_cast<std::size_t>(k)]));
    }
  }

  static PluginDescription describe() {
    PluginDescription d;
    d.summary = "a rigid box with compliant contact (a table, an obstacle), drawn for the camera in one colour";
    describe_placement(d);
    d.keys.push_back({"size_m", "numbers", "", "m", "the box's edge lengths along its x, y, z", true});
    d.keys.push_back({"colour", "numbers", "[140, 100, 60]", "", "its colour in the camera image (RGB, 0-255)", false});
    describe_contact_material(d);
    return d;
  }

  std::vector<ContactSurface> contact_surfaces() const override { return {box_}; }

  // Per pixel, the ray's entry into the box (slab method, object frame).
  void draw(const CameraView& camera, std::span<const double>, Image& image,
            std::vector<double>& depth) const override {
    const Eigen::Vector3d o = camera.camera_to_object.translation();
    const Eigen::Matrix3d r = camera.camera_to_object.linear();
    const Eigen::Vector3d& h = box_.half_extents_m;
    for (int row = 0; row < camera.height; ++row) {
      for (int col = 0; col < camera.width; ++col) {
        const Eigen::Vector3d d =
            r * Eigen::Vector3d((col + 0.5 - camera.cx) / camera.fx, (row + 0.5 - camera.cy) / camera.fx, 1.0);
        double enter = 0, leave = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3 && enter <= leave; ++k) {
          if (d[k] == 0) {
            if (std::abs(o[k]) > h[k]) leave = -1;
            continue;
          }
          double a = (-h[k] - o[k]) / d[k], b = (h[k] - o[k]) / d[k];
          if (a > b) std::swap(a, b);
          enter = std::max(enter, a);
          leave = std::min(leave, b);
        }
        const std::size_t pixel = static_cast<std::size_t>(row) * camera.width + col;
        if (!(enter <= leave) || !(enter < depth[pixel])) continue;
        std::copy(colour_, colour_ + 3, &image.rgb[pixel * 3]);
        depth[pixel] = enter;
      }
    }
  }

 private:
  ContactSurface box_;
  std::uint8_t colour_[3] = {140, 100, 60};
};

}  // namespace
}  // namespace cgda::objects

CGDA_PLUGIN(WorldObject, cgda::objects::RigidBox, "rigid_box", "0.1.0")
