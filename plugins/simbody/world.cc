#include "world.h"

#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"
#include "config_vectors.h"
#include "cgda/kinematics.h"

namespace cgda::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

LinkFrame link_frame(const Config& c) {
  LinkFrame f;
  f.link = c.get_string("link");
  f.offset.translation() = c.has("xyz") ? read_vec3(c, "xyz") : Eigen::Vector3d::Zero();
  if (c.has("rpy_deg")) {
    const Eigen::Vector3d rpy = read_vec3(c, "rpy_deg") * kDeg;
    f.offset.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  }
  return f;
}

}  // namespace

WorldDescription WorldDescription::load(const std::filesystem::path& file) {
  const Config c = Config::load(file);
  WorldDescription w;
  w.file = file;
  const std::string kind = c.get_choice("kind", "", {"paint", "iron"});
  w.kind = kind == "paint" ? WorldKind::paint : WorldKind::iron;

  const Config robot = c.section("robot");
  if (robot.has("root_offset_xyz")) w.root_offset = read_vec3(robot, "root_offset_xyz");
  if (auto init = robot.optional_section("initial_deg")) {
    for (const std::string& joint : init->keys()) w.initial_deg[joint] = init->get_number(joint, 0, -360, 360);
  }
  w.max_step_deg = robot.get_number("max_step_deg", 2.0, 0.01, 30);
  w.tool = link_frame(c.section("tool"));

  if (w.kind == WorldKind::paint) {
    w.wall = WallGeometry::from_config(c.section("wall"));
    w.camera = VirtualCamera::from_config(c.section("camera"));
    if (auto r = c.optional_section("reach")) {
      ReachCheck rc;
      rc.joints = r->get_strings("joints");
      rc.lower_deg = r->get_numbers("lower_deg");
      rc.upper_deg = r->get_numbers("upper_deg");
      rc.step_deg = r->get_number("step_deg", 2.0, 0.1, 30);
      if (rc.lower_deg.size() != rc.joints.size() || rc.upper_deg.size() != rc.joints.size())
        r->fail("", fmt::format("expected lower_deg and upper_deg with one value per joint ({}), found {} and {}",
                                rc.joints.size(), rc.lower_deg.size(), rc.upper_deg.size()));
      for (std::size_t i = 0; i < rc.joints.size(); ++i)
        if (!(rc.lower_deg[i] <= rc.upper_deg[i]))
          r->fail("lower_deg", fmt::format("expected lower <= upper for joint '{}', found [{}, {}]", rc.joints[i],
                                           rc.lower_deg[i], rc.upper_deg[i]));
      w.reach = rc;
    }
  } else {
    IronScene s;
    const Config board = c.section("board");
    s.board_top_z_m = board.get_number("top_z_m");
    s.stiffness_pa = board.get_number("stiffness_pa", 1e6, 1, 1e12);
    s.dissipation_s_per_m = board.get_number("dissipation_s_per_m", 0.5, 0, 100);
    s.friction = board.get_number("friction", 0.0, 0, 10);
    const Config iron = c.section("iron");
    s.sole_centre = read_vec3(iron, "sole_centre_xyz");
    s.sole_radius_m = iron.get_number("sole_radius_m", 0.03, 1e-3, 10);
    const Config sensor = c.section("sensor");
    s.sensor = link_frame(sensor);
    if (sensor.has("force_offset_n")) {
      s.sensor_force_offset = read_vec3(sensor, "force_offset_n");
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(s.sensor_force_offset[k]) || std::abs(s.sensor_force_offset[k]) > 1000)
          sensor.fail("force_offset_n", fmt::format("expected finite forces within +-1000 N, found {}",
                                                    s.sensor_force_offset[k]));
    }
    w.iron = s;
  }
  c.check_all_used();
  return w;
}

}  // namespace cgda::sim
