// The contact material keys every object type with a contact shape reads
// (stiffness_pa, dissipation_s_per_m, friction), so that they are spelled,
// ranged and defaulted alike: Simbody's ContactMaterial (Hertz stiffness,
// Hunt–Crossley dissipation, one friction coefficient for static and
// dynamic). The formula in the key's doc is Simbody's HertzCircular, which
// the simbody plugin's box contact follows too (one law for every shape).
#pragma once

#include "cgda/config.h"
#include "cgda/options.h"
#include "cgda/plugin.h"
#include "cgda/world_object.h"

namespace cgda::objects {

// Declared once (cgda/options.h): the defaults are ContactSurface's.
inline void visit_contact_material(Keys& keys, ContactSurface& s) {
  keys("stiffness_pa", s.stiffness_pa,
       "Hertz stiffness; two shapes combine as E = (s1^(2/3) s2^(2/3) / (s1^(2/3) + s2^(2/3)))^(3/2) and a sphere "
       "of radius r pressed x [m] into a flat face feels F = 4/3 E sqrt(r) x^1.5 N (configs/worlds/README.md)",
       {.min = 1, .max = 1e12, .unit = "Pa"});
  keys("dissipation_s_per_m", s.dissipation_s_per_m,
       "Hunt–Crossley dissipation c: the force is F (1 + 1.5 c v) at penetration speed v",
       {.min = 0, .max = 100, .unit = "s/m"});
  keys("friction", s.friction, "friction coefficient, static = dynamic", {.min = 0, .max = 10});
}

struct ContactMaterialKeys {
  ContactSurface surface;
  void visit(Keys& keys) { visit_contact_material(keys, surface); }
};

inline ContactSurface contact_material(const Config& c) { return read_keys<ContactMaterialKeys>(c).surface; }

inline void describe_contact_material(PluginDescription& d) {
  const auto keys = declared_keys<ContactMaterialKeys>();
  d.keys.insert(d.keys.end(), keys.begin(), keys.end());
}

// The keys the simulator reads of every [[objects]] table, whatever its type.
inline void describe_placement(PluginDescription& d) {
  d.keys.push_back({"type", "string", "", "", "the object type: this plugin's name", true});
  d.keys.push_back({"name", "string", "", "", "the object's name, unique in the world (default: the type)", false});
  d.keys.push_back({"xyz", "numbers", "[0, 0, 0]", "m", "the object's origin in the root frame (or the link's)", false});
  d.keys.push_back({"rpy_deg", "numbers", "[0, 0, 0]", "deg", "the object frame's roll, pitch, yaw", false});
  d.keys.push_back({"link", "string", "", "", "fixed to this robot link instead of the world", false});
}

}  // namespace cgda::objects
