// DdsRobotOptions: the dds_robot driver's keys (describe(), from_config(),
// the joint limits from the URDF or a limits CSV), their check and the
// presets the registrations fill them with (dds_robot, teo), apart from the
// driver that streams commands (dds_robot.cc).
#include "dds_robot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "cgda/dds/robot_table.h"
#include "cgda/error.h"
#include "cgda/input_file.h"
#include "cgda/kinematics.h"

namespace cgda::dds_robot {

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) {
    field.erase(0, field.find_first_not_of(" \t\r"));
    field.erase(field.find_last_not_of(" \t\r") + 1);
    out.push_back(field);
  }
  return out;
}

// Joint -> (soft min, soft max) [rad] from a limits table like TEO's joint_limits.csv.
std::map<std::string, std::pair<double, double>> read_limits_csv(const std::filesystem::path& file) {
  std::istringstream in(read_input(file, "the joint limits file", kMaxModelBytes));
  std::string line;
  require(static_cast<bool>(std::getline(in, line)), fmt::format("{}:1: empty joint limits file", file.string()));
  const auto header = split_csv_line(line);
  auto column = [&](const std::string& name) {
    auto it = std::find(header.begin(), header.end(), name);
    require(it != header.end(), fmt::format("{}:1: expected a column '{}' in the header, found: {}", file.string(),
                                            name, line));
    return static_cast<std::size_t>(it - header.begin());
  };
  const auto joint = column("Joint"), lo = column("Soft Min"), hi = column("Soft Max");
  std::map<std::string, std::pair<double, double>> out;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto fields = split_csv_line(line);
    require(fields.size() > std::max({joint, lo, hi}),
            fmt::format("{}:{}: expected {} fields, found {}", file.string(), number, header.size(), fields.size()));
    try {
      out[fields[joint]] = {std::stod(fields[lo]), std::stod(fields[hi])};
    } catch (const std::exception&) {
      throw Error(fmt::format("{}:{}: expected numbers in 'Soft Min' and 'Soft Max', found '{}' and '{}'",
                              file.string(), number, fields[lo], fields[hi]));
    }
  }
  return out;
}

// Limits this close beyond the URDF's [rad] are the URDF's (a config rounds
// them outward to 6 decimals).
constexpr double kUrdfTolerance = 1e-6;

// The URDF's limits of `joint`; a joint the model does not have is an
// error at the part's `joints`.
std::pair<double, double> urdf_limits(const RobotModel& model, const Config& part, const std::string& joint) {
  const auto& names = model.joint_names();
  const auto it = std::find(names.begin(), names.end(), joint);
  if (it == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    part.fail("joints", fmt::format("joint '{}' is not a movable joint of the URDF {}; its joints: {}", joint,
                                    model.file().string(), list));
  }
  return model.joint_limits()[static_cast<std::size_t>(it - names.begin())];
}

}  // namespace

Preset Preset::generic() {
  return {"dds_robot", *dds::RobotLink::of_plugin("dds_robot"), "cgda_dds_robot",
          "Any robot over cgda's DDS topics (docs/topics.md): joint commands along a velocity-limited path per body "
          "part; state, wrench and camera streams. No robot's defaults: `name` is required"};
}

Preset Preset::teo() {
  return {"teo", *dds::RobotLink::of_plugin("teo"), "cgda_teo_driver",
          "The TEO humanoid over DDS: the dds_robot driver with TEO's settings (name \"teo\"): joint commands along "
          "a velocity-limited path per body part; state, wrench and camera streams"};
}

void DdsRobotOptions::check() const {
  require(!robot.empty(), fmt::format("{}: expected the robot's name (its topics' first segment), found none", plugin));
  require(!parts.empty(), fmt::format("{}: expected at least one body part ([[robot.parts]]), found none", plugin));
  check_keys(*this, plugin);
  std::map<std::string, std::string> seen;  // joint -> part
  for (const auto& part : parts) {
    require(!part.joints.empty(), fmt::format("{}: body part '{}' has no joints", plugin, part.name));
    require(part.lower.size() == part.joints.size() && part.upper.size() == part.joints.size(),
            fmt::format("{}: body part '{}': expected {} lower and upper limits (one per joint), found {} and {}",
                        plugin, part.name, part.joints.size(), part.lower.size(), part.upper.size()));
    for (std::size_t i = 0; i < part.joints.size(); ++i) {
      const auto& joint = part.joints[i];
      require(std::isfinite(part.lower[i]) && std::isfinite(part.upper[i]) && part.lower[i] <= part.upper[i],
              fmt::format("{}: joint '{}': expected finite limits with lower <= upper, found [{}, {}] rad", plugin,
                          joint, part.lower[i], part.upper[i]));
      auto [it, fresh] = seen.emplace(joint, part.name);
      require(fresh, fmt::format("{}: joint '{}' is listed in body parts '{}' and '{}'", plugin, joint, it->second,
                                 part.name));
    }
  }
}

void DdsRobotOptions::visit(Keys& k) {
  k("max_velocity", max_velocity, "the fastest any joint is commanded to move", {.min = 1e-6, .max = 10, .unit = "rad/s"});
  k("max_acceleration", max_acceleration,
    "the fastest any joint's commanded speed changes (the path speeds up and slows down)",
    {.min = 1e-3, .max = 1000, .unit = "rad/s^2"});
  k("command_period_s", command_period_s, "between two setpoints of the streamed path",
    {.min = 1e-3, .max = 1, .unit = "s"});
  k("tolerance", tolerance,
    "|state - target| that counts as \"there\" (and |velocity| [rad/s], when the robot reports velocities)",
    {.min = 1e-6, .max = 1, .unit = "rad"});
  k("settle_timeout_s", settle_timeout_s, "how long after the path's end the joints may take to get there",
    {.min = 1e-3, .max = 3600, .unit = "s"});
  k("stale_after_s", stale_after_s, "a state, wrench or camera stream older than this has gone quiet (an error)",
    {.min = 1e-3, .max = 3600, .unit = "s"});
  k("startup_timeout_s", startup_timeout_s, "for the robot side to show up, at the first motor execution or perception",
    {.min = 1e-3, .max = 3600, .unit = "s"});
}

PluginDescription DdsRobot::describe(const Preset& preset) {
  const std::string& name = preset.link.robot;
  PluginDescription out{
      preset.summary,
      {{"name", "string", name.empty() ? "" : fmt::format("\"{}\"", name), "",
        name.empty() ? "the robot's topic prefix: NAME/PART/state, NAME/PART/command, ... (no default: every robot "
                       "has its own)"
                     : "the robot's topic prefix: NAME/PART/state, NAME/PART/command, ...",
        name.empty()}},
      {}};
  // The robot link's keys (name, wrench, camera, parts) are cgda::dds::RobotLink's,
  // read as every DDS tool reads them; the rest are the driver's.
  for (KeySpec& key : declared_keys<DdsRobotOptions>()) out.keys.push_back(std::move(key));
  const std::vector<KeySpec> rest = {
      {"wrench", "string", fmt::format("\"{}\"", preset.link.wrench_sensor), "",
       "the force/torque sensor's topic segment (NAME/SENSOR/wrench); empty: none", false},
      {"camera", "string", fmt::format("\"{}\"", preset.link.camera), "",
       "the camera's topic segment (NAME/CAMERA/rgb); empty: none", false},
      {"limits_csv", "path", "", "",
       "a joint limits file (columns Joint, Soft Min, Soft Max [rad]) for parts without lower/upper", false},
      {"model", "path", "", "",
       "the robot's URDF: every limit must lie within its limits (1e-6 rad); its limits for parts "
       "without lower/upper or limits_csv",
       false},
      {"dds", "table", "", "", "the driver's DDS participant, keys as the config's [dds]", false},
      {"parts", "tables", "", "",
       "[[robot.parts]]: one per body part (name, joints, lower, upper), its own state and command topics", true},
  };
  out.keys.insert(out.keys.end(), rest.begin(), rest.end());
  return out;
}

DdsRobotOptions DdsRobotOptions::from_config(const Config& config, const Preset& preset) {
  DdsRobotOptions o;
  o.plugin = preset.plugin;
  Keys keys(config);
  o.visit(keys);
  if (auto dds = config.optional_section("dds")) o.dds = dds::ParticipantOptions::from_config(*dds);
  o.dds.name = o.dds.name == "cgda" ? preset.participant : o.dds.name;

  // Name, parts, wrench and camera as cgda-world reads them; the driver
  // reads only the streams named (no wrench or camera by default), and has
  // a robot's name only from its preset (teo's).
  const dds::RobotLink link = dds::RobotLink::from_config(config, preset.link);
  o.robot = link.robot;
  o.wrench_sensor = link.wrench_sensor;
  o.camera = link.camera;

  std::optional<std::map<std::string, std::pair<double, double>>> csv;
  if (config.has("limits_csv")) csv = read_limits_csv(config.get_path("limits_csv"));
  // The robot's URDF (what the mental model moves): limits are checked
  // against it, so that the driver never commands beyond the model.
  std::optional<RobotModel> model;
  if (config.has("model")) {
    const auto file = config.get_path("model");
    try {
      model = RobotModel::load(file);
    } catch (const Error& e) {
      config.fail("model", e.what());
    }
  }
  for (const auto& linked : link.parts) {
    const Config& t = linked.table;
    BodyPart part;
    part.name = linked.name;
    part.joints = linked.joints;
    if (t.has("lower") || t.has("upper")) {
      part.lower = t.get_numbers("lower");
      part.upper = t.get_numbers("upper");
      if (part.lower.size() != part.joints.size() || part.upper.size() != part.joints.size()) {
        t.fail(part.lower.size() != part.joints.size() ? "lower" : "upper",
               fmt::format("expected {} limits [rad] (one per joint), found {} lower and {} upper",
                           part.joints.size(), part.lower.size(), part.upper.size()));
      }
    } else if (csv) {
      for (const auto& joint : part.joints) {
        auto it = csv->find(joint);
        if (it == csv->end()) {
          t.fail("joints", fmt::format("joint '{}' has no row in limits_csv '{}'", joint,
                                       config.get_path("limits_csv").string()));
        }
        part.lower.push_back(it->second.first);
        part.upper.push_back(it->second.second);
      }
    } else if (model) {
      for (const auto& joint : part.joints) {
        const auto [lo, hi] = urdf_limits(*model, t, joint);
        part.lower.push_back(lo);
        part.upper.push_back(hi);
      }
    } else {
      t.fail("lower", "expected joint limits: lower and upper [rad] here, or limits_csv or model in the robot table");
    }
    if (model) {
      const bool own = t.has("lower") || t.has("upper");
      for (std::size_t i = 0; i < part.joints.size() && i < part.lower.size() && i < part.upper.size(); ++i) {
        // Plain names, not a structured binding: clang 14 cannot capture one in a lambda.
        const auto urdf = urdf_limits(*model, t, part.joints[i]);
        const double lo = urdf.first, hi = urdf.second;
        const auto refuse = [&](const char* key, const char* which, double v, double limit) {
          const std::string what =
              fmt::format("joint '{}': {} limit {} rad lies beyond the URDF's {} rad ({}, allowed [{}, {}] rad); a "
                          "limit outside the model's is refused",
                          part.joints[i], which, v, limit, model->file().string(), lo, hi);
          if (own) t.fail(fmt::format("{}[{}]", key, i), what);
          config.fail("limits_csv", what);
        };
        if (part.lower[i] < lo - kUrdfTolerance) refuse("lower", "lower", part.lower[i], lo);
        if (part.upper[i] > hi + kUrdfTolerance) refuse("upper", "upper", part.upper[i], hi);
      }
    }
    o.parts.push_back(std::move(part));
  }
  try {
    o.check();
  } catch (const Error& e) {
    config.fail("parts", e.what());
  }
  return o;
}

}  // namespace cgda::dds_robot
