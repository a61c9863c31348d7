// Object type "rigid_box": a box centred at the object's origin, edges
// along its axes (a table, an obstacle). A sphere that presses on it (a
// contact_sphere: a tool, an iron's sole) meets Hertz contact with
// Hunt–Crossley dissipation, each face pushing as a half-space of the same
// material would, monotonically deeper through the box's whole thickness
// (the simbody plugin's multibody.cc); half-spaces and other boxes it does
// not meet. The camera sees it as one plain colour where it is in view and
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
  // Its keys, declared once (cgda/options.h); the placement keys are the
  // simulator's.
  struct Options {
    std::vector<double> size_m;
    std::vector<double> colour = {140, 100, 60};
    ContactSurface box;
    void visit(Keys& keys) {
      keys("size_m", size_m, "the box's edge lengths along its x, y, z",
           {.min = 1e-3, .max = 100, .unit = "m", .count = 3, .required = true});
      keys("colour", colour, "its colour in the camera image (red, green, blue)", {.min = 0, .max = 255, .count = 3});
      visit_contact_material(keys, box);
    }
  };

  explicit RigidBox(const Config& c) {
    const Options o = read_keys<Options>(c);
    box_ = o.box;
    box_.shape = ContactSurface::Shape::box;
    box_.half_extents_m = Eigen::Vector3d(o.size_m[0], o.size_m[1], o.size_m[2]) / 2;
    for (int k = 0; k < 3; ++k) colour_[k] = static_cast<std::uint8_t>(std::lround(o.colour[static_cast<std::size_t>(k)]));
  }

  static PluginDescription describe() {
    PluginDescription d;
    d.summary = "a rigid box that spheres press on with compliant contact (a table, an obstacle), drawn for the camera in one colour";
    describe_placement(d);
    const auto keys = declared_keys<Options>();
    d.keys.insert(d.keys.end(), keys.begin(), keys.end());
    return d;
  }

  std::vector<ContactSurface> contact_surfaces() const override { return {box_}; }
  // The viewer draws it in its camera colour.
  void shapes(std::span<const double>, std::vector<SceneShape>& out) const override {
    SceneShape s;
    s.kind = SceneShape::Kind::box;
    s.pose = box_.pose;
    s.half_extents = box_.half_extents_m;
    for (int k = 0; k < 3; ++k) s.rgb[static_cast<std::size_t>(k)] = colour_[k] / 255.0;
    out.push_back(std::move(s));
  }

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
