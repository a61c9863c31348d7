// The contact material keys every object type with a contact shape reads
// (stiffness_pa, dissipation_s_per_m, friction), so that they are spelled,
// ranged and defaulted alike: Simbody's ContactMaterial (Hertz stiffness,
// Hunt–Crossley dissipation, one friction coefficient for static and
// dynamic).
#pragma once

#include "cgda/config.h"
#include "cgda/plugin.h"
#include "cgda/world_object.h"

namespace cgda::objects {

inline ContactSurface contact_material(const Config& c) {
  ContactSurface s;
  s.stiffness_pa = c.get_number("stiffness_pa", 1e6, 1, 1e12);
  s.dissipation_s_per_m = c.get_number("dissipation_s_per_m", 0.5, 0, 100);
  s.friction = c.get_number("friction", 0.0, 0, 10);
  return s;
}

inline void describe_contact_material(PluginDescription& d) {
  d.keys.push_back({"stiffness_pa", "number", "1000000", "Pa", "contact stiffness (Hertz)", false});
  d.keys.push_back({"dissipation_s_per_m", "number", "0.5", "s/m", "contact dissipation (Hunt–Crossley)", false});
  d.keys.push_back({"friction", "number", "0", "", "friction coefficient, static = dynamic", false});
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
