#include "world_robot.h"

#include <cmath>

#include "cgda/kinematics.h"
#include "config_vectors.h"

namespace cgda::sim {

LinkFrame LinkFrame::from_config(const Config& c) {
  LinkFrame f;
  f.link = c.get_string("link");
  f.offset.translation() = c.has("xyz") ? read_vec3(c, "xyz") : Eigen::Vector3d::Zero();
  if (c.has("rpy_deg")) {
    const Eigen::Vector3d rpy = read_vec3(c, "rpy_deg") * (M_PI / 180.0);
    f.offset.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  }
  return f;
}

WorldRobot WorldRobot::from_config(const Config& world) {
  WorldRobot r;
  if (auto robot = world.optional_section("robot"); robot && robot->has("root_offset_xyz"))
    r.root_offset = read_vec3(*robot, "root_offset_xyz");
  r.tool = LinkFrame::from_config(world.section("tool"));
  return r;
}

}  // namespace cgda::sim
