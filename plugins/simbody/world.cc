#include "world.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "cgda/plugin.h"
#include "config_vectors.h"

namespace cgda::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

ReachCheck reach_check(const Config& r) {
  ReachCheck rc;
  rc.joints = r.get_strings("joints");
  rc.lower_deg = r.get_numbers("lower_deg");
  rc.upper_deg = r.get_numbers("upper_deg");
  rc.step_deg = r.get_number("step_deg", 2.0, 0.1, 30);
  if (rc.lower_deg.size() != rc.joints.size() || rc.upper_deg.size() != rc.joints.size())
    r.fail("", fmt::format("expected lower_deg and upper_deg with one value per joint ({}), found {} and {}",
                           rc.joints.size(), rc.lower_deg.size(), rc.upper_deg.size()));
  for (std::size_t i = 0; i < rc.joints.size(); ++i)
    if (!(rc.lower_deg[i] <= rc.upper_deg[i]))
      r.fail("lower_deg", fmt::format("expected lower <= upper for joint '{}', found [{}, {}]", rc.joints[i],
                                      rc.lower_deg[i], rc.upper_deg[i]));
  return rc;
}

ForceSensor force_sensor(const Config& s) {
  ForceSensor f;
  f.frame = LinkFrame::from_config(s);
  if (s.has("force_offset_n")) {
    f.force_offset = read_vec3(s, "force_offset_n");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(f.force_offset[k]) || std::abs(f.force_offset[k]) > 1000)
        s.fail("force_offset_n", fmt::format("expected finite forces within +-1000 N, found {}", f.force_offset[k]));
  }
  return f;
}

// The keys every [[objects]] table has, whatever its type; the plugin reads the rest.
WorldObjectEntry object_entry(const Config& t, const PluginLoader& loader) {
  WorldObjectEntry e;
  e.where = t.where();
  e.type = t.get_string("type");
  e.name = t.get_string("name", "");
  e.link = t.get_string("link", "");
  e.tool_contact = t.get_bool("tool_contact", false);
  if (t.has("xyz")) e.pose.translation() = read_vec3(t, "xyz");
  if (t.has("rpy_deg")) {
    const Eigen::Vector3d rpy = read_vec3(t, "rpy_deg") * kDeg;
    e.pose.linear() = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  }
  try {
    e.object = loader.create<WorldObject>(e.type, t);
  } catch (const Error& error) {
    // An error in the object's own keys already names its place in this
    // file; any other (no such type, a rejected library) is about `type`,
    // and the loader's message lists the object types found and the paths
    // searched.
    if (std::string(error.what()).find(t.source()) != std::string::npos) throw;
    t.fail("type", error.what());
  }
  return e;
}

}  // namespace

WorldDescription WorldDescription::load(const std::filesystem::path& file) {
  const Config c = Config::load(file);
  WorldDescription w;
  w.file = file;
  w.robot = WorldRobot::from_config(c);
  if (auto robot = c.optional_section("robot")) {
    if (auto init = robot->optional_section("initial_deg")) {
      for (const std::string& joint : init->keys()) w.initial_deg[joint] = init->get_number(joint, 0, -360, 360);
    }
    w.max_step_deg = robot->get_number("max_step_deg", 2.0, 0.01, 30);
  }
  if (auto camera = c.optional_section("camera")) w.camera = VirtualCamera::from_config(*camera);
  if (auto sensor = c.optional_section("sensor")) w.sensor = force_sensor(*sensor);
  if (auto reach = c.optional_section("reach")) w.reach = reach_check(*reach);

  std::vector<std::filesystem::path> paths;
  if (auto plugins = c.optional_section("plugins")) {
    for (const std::string& p : plugins->get_strings("paths")) {
      const std::filesystem::path path(p);
      paths.push_back(path.is_absolute() ? path : file.parent_path() / path);
    }
  }
  const PluginLoader loader(paths);
  std::map<std::string, int> per_type;
  for (const Config& t : c.has("objects") ? c.get_tables("objects") : std::vector<Config>{}) {
    WorldObjectEntry e = object_entry(t, loader);
    ++per_type[e.type];
    w.objects.push_back(std::move(e));
  }
  // Default names: the type, numbered when the world holds several of it.
  std::map<std::string, int> seen;
  std::set<std::string> names;
  for (WorldObjectEntry& e : w.objects) {
    if (e.name.empty()) e.name = per_type[e.type] == 1 ? e.type : fmt::format("{}{}", e.type, ++seen[e.type]);
    if (!names.insert(e.name).second)
      throw Error(fmt::format("{}: key 'name': expected a name no other object of the world has, found '{}' twice",
                              e.where, e.name));
  }
  c.check_all_used();
  return w;
}

}  // namespace cgda::sim
