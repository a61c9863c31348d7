// Object type "contact_sphere": a sphere that meets the other objects'
// contact shapes, typically fixed to a robot link: the iron's sole on the
// hand (`link = "r_wrist_pitch_link"`, `xyz` its centre in the link frame),
// a brush tip that should feel a table. What touches a sphere on the wrist
// sensor's link (or a link it carries) is what the sensor reads. No state;
// not drawn (the arm and what it holds are not drawn either).
#include "cgda/plugin.h"
#include "cgda/world_object.h"
#include "contact_material.h"

namespace cgda::objects {
namespace {

class ContactSphere final : public WorldObject {
 public:
  // Its keys, declared once (cgda/options.h); the placement keys are the
  // simulator's.
  struct Options {
    ContactSurface sphere;
    double radius_m = 0.03;
    void visit(Keys& keys) {
      keys("radius_m", radius_m, "the sphere's radius", {.min = 1e-3, .max = 10, .unit = "m"});
      visit_contact_material(keys, sphere);
    }
  };

  explicit ContactSphere(const Config& c) {
    const Options o = read_keys<Options>(c);
    sphere_ = o.sphere;
    sphere_.shape = ContactSurface::Shape::sphere;
    sphere_.radius_m = o.radius_m;
  }

  static PluginDescription describe() {
    PluginDescription d;
    d.summary = "a compliant sphere centred at the object's origin, e.g. an iron's sole fixed to the hand's link";
    describe_placement(d);
    const auto keys = declared_keys<Options>();
    d.keys.insert(d.keys.end(), keys.begin(), keys.end());
    return d;
  }

  std::vector<ContactSurface> contact_surfaces() const override { return {sphere_}; }

 private:
  ContactSurface sphere_;
};

}  // namespace
}  // namespace cgda::objects

CGDA_PLUGIN(WorldObject, cgda::objects::ContactSphere, "contact_sphere", "0.1.0")
