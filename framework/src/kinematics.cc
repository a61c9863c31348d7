#include "cgda/kinematics.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <fstream>
#include <iostream>
#include <functional>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "cgda/error.h"
#include "cgda/input_file.h"
#include "text.h"

namespace cgda {
namespace {

// Limits on a URDF (docs/robustness.md): far beyond any robot's.
constexpr std::size_t kMaxUrdfJoints = 4096;
constexpr std::size_t kMaxXmlDepth = 64;

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

std::string joined(const std::vector<std::string>& names) {
  return fmt::format("{}", fmt::join(names, ", "));
}

// urdfdom says why it refused a file only through console_bridge, as a line
// of its own on stderr. While it parses, its messages are caught here, so
// that the error says why in cgda's words (and a message on a file it took
// is still shown, naming the file). console_bridge's handler is global:
// one parse at a time.
class UrdfdomMessages final : public console_bridge::OutputHandler {
 public:
  UrdfdomMessages() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~UrdfdomMessages() override { console_bridge::restorePreviousOutputHandler(); }
  UrdfdomMessages(const UrdfdomMessages&) = delete;
  UrdfdomMessages& operator=(const UrdfdomMessages&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN && said.size() < 8) said.push_back(internal::excerpt(text));
  }
  std::vector<std::string> said;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
};

// What a URDF author can do about what urdfdom said.
std::string hint_for(const std::vector<std::string>& said) {
  for (const std::string& s : said)
    if (s.find("limit") != std::string::npos)
      return "; a revolute or prismatic joint needs <limit lower=\"...\" upper=\"...\" effort=\"...\" "
             "velocity=\"...\"/> (a joint that turns freely is type=\"continuous\")";
  return "";
}

}  // namespace

Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

RobotModel RobotModel::load(const std::filesystem::path& urdf_file) {
  const std::string xml = read_input(urdf_file, "the robot model (URDF)", kMaxModelBytes);
  // urdfdom parses with TinyXML 2.6, which steps over a UTF-8 sequence by
  // its lead byte's length: one cut short at the end of the text makes it
  // read past the buffer (found by the urdf fuzzer). XML is well-formed
  // UTF-8 here, so anything else is refused before TinyXML sees it.
  if (const auto bad = internal::first_invalid_utf8(xml)) {
    const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(*bad), '\n');
    throw Error(fmt::format("{}:{}: not a valid URDF: byte {} (0x{:02X}) is not UTF-8 (a URDF is XML in UTF-8)",
                            urdf_file.string(), line, *bad, static_cast<unsigned char>(xml[*bad])));
  }
  // TinyXML parses nested elements by recursion: 50 000 of them overflowed
  // the call stack. A URDF nests a few deep; past kMaxXmlDepth it is
  // refused before TinyXML sees it.
  if (const auto deep = internal::xml_nesting_beyond(xml, kMaxXmlDepth)) {
    const auto line = 1 + std::count(xml.begin(), xml.begin() + static_cast<std::ptrdiff_t>(*deep), '\n');
    throw Error(fmt::format("{}:{}: not a valid URDF: elements nested more than {} deep", urdf_file.string(), line,
                            kMaxXmlDepth));
  }
  urdf::ModelInterfaceSharedPtr urdf;
  std::vector<std::string> said;
  {
    UrdfdomMessages messages;
    urdf = urdf::parseURDF(xml);
    said = std::move(messages.said);
  }
  if (urdf == nullptr || urdf->getRoot() == nullptr) {
    if (said.empty())
      throw Error(fmt::format("{}: not a valid URDF (urdfdom could not parse it; expected a <robot> with links "
                              "and joints forming one tree)",
                              urdf_file.string()));
    throw Error(fmt::format("{}: not a valid URDF: urdfdom says: {}{}", urdf_file.string(), fmt::join(said, "; "),
                            hint_for(said)));
  }
  for (const std::string& s : said) std::cerr << urdf_file.string() << ": urdfdom: " << s << "\n";

  RobotModel model;
  model.file_ = urdf_file;
  model.root_ = urdf->getRoot()->name;
  const std::string file = urdf_file.string();
  // Depth-first from the root: parents before children, so the joint vector
  // runs along each chain from the trunk outwards. An explicit stack, not
  // recursion: a chain of 10 000 joints once overflowed the call stack.
  const auto enter = [&](const urdf::LinkConstSharedPtr& link, int parent_joint) {
    ModelLink l;
    l.name = link->name;
    l.parent_joint = parent_joint;
    if (link->inertial) {
      // urdfdom takes "nan", "inf" and "0.8kg" (read as 0) with a line of its
      // own on stderr: no such body goes on to the simulator.
      const auto& in_ = *link->inertial;
      require(std::isfinite(in_.mass) && in_.mass > 0,
              fmt::format("{}: link '{}': <mass value> must be a finite number of kg > 0, found {}", file,
                          link->name, in_.mass));
      require(std::isfinite(in_.ixx) && std::isfinite(in_.ixy) && std::isfinite(in_.ixz) && std::isfinite(in_.iyy) &&
                  std::isfinite(in_.iyz) && std::isfinite(in_.izz) && in_.ixx > 0 && in_.iyy > 0 && in_.izz > 0,
              fmt::format("{}: link '{}': <inertia> must be finite, with ixx, iyy, izz > 0 [kg m^2], found ixx {}, "
                          "iyy {}, izz {}",
                          file, link->name, in_.ixx, in_.iyy, in_.izz));
      l.mass = in_.mass;
      const Eigen::Isometry3d o = to_isometry(in_.origin);
      require(o.matrix().allFinite(),
              fmt::format("{}: link '{}': the <inertial> <origin> is not finite", file, link->name));
      l.com = o.translation();
      Eigen::Matrix3d i;
      i << in_.ixx, in_.ixy, in_.ixz, in_.ixy, in_.iyy, in_.iyz, in_.ixz, in_.iyz, in_.izz;
      l.inertia = o.linear() * i * o.linear().transpose();
    }
    // A <visual> or <collision> shape: box, cylinder or sphere; a mesh is
    // not taken (nullopt).
    const auto shape_of = [&](const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin,
                              const char* tag) -> std::optional<ModelVisual> {
      ModelVisual v;
      v.origin = to_isometry(origin);
      const auto bad = [&](const std::string& what) {
        return fmt::format("{}: link '{}': <{}> {}", file, link->name, tag, what);
      };
      require(v.origin.matrix().allFinite(), bad("<origin> is not finite"));
      const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
      switch (geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& d = static_cast<const urdf::Box&>(*geometry).dim;
          v.shape = ModelVisual::Shape::box, v.size = Eigen::Vector3d(d.x, d.y, d.z);
          require(positive(d.x) && positive(d.y) && positive(d.z),
                  bad(fmt::format("<box size> must be three finite lengths > 0 [m], found {} {} {}", d.x, d.y, d.z)));
          return v;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*geometry);
          v.shape = ModelVisual::Shape::cylinder, v.radius = c.radius, v.length = c.length;
          require(positive(c.radius) && positive(c.length),
                  bad(fmt::format("<cylinder> radius and length must be finite and > 0 [m], found {} and {}",
                                  c.radius, c.length)));
          return v;
        }
        case urdf::Geometry::SPHERE: {
          v.shape = ModelVisual::Shape::sphere, v.radius = static_cast<const urdf::Sphere&>(*geometry).radius;
          require(positive(v.radius), bad(fmt::format("<sphere radius> must be finite and > 0 [m], found {}", v.radius)));
          return v;
        }
        default:
          return std::nullopt;  // a mesh (docs/urdf.md)
      }
    };
    for (const auto& visual : link->visual_array) {
      if (!visual || !visual->geometry) continue;
      std::optional<ModelVisual> v = shape_of(visual->geometry, visual->origin, "visual");
      if (!v) continue;  // not drawn (docs/viewer.md)
      if (visual->material) {
        const auto& c = visual->material->color;
        if (std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && (c.r > 0 || c.g > 0 || c.b > 0))
          v->rgb = {std::clamp<double>(c.r, 0, 1), std::clamp<double>(c.g, 0, 1), std::clamp<double>(c.b, 0, 1)};
      }
      l.visuals.push_back(*v);
    }
    for (const auto& collision : link->collision_array) {
      if (!collision || !collision->geometry) continue;
      if (std::optional<ModelVisual> v = shape_of(collision->geometry, collision->origin, "collision"))
        l.collisions.push_back(*v);
      else
        l.collision_meshes = true;
    }
    model.links_.push_back(l);
  };
  struct Frame {
    urdf::LinkConstSharedPtr link;
    std::size_t next = 0;  // the next of its child joints to visit
  };
  std::vector<Frame> stack;
  enter(urdf->getRoot(), -1);
  stack.push_back({urdf->getRoot()});
  while (!stack.empty()) {
    if (stack.back().next == stack.back().link->child_joints.size()) {
      stack.pop_back();
      continue;
    }
    const urdf::JointSharedPtr j = stack.back().link->child_joints[stack.back().next++];
    require(model.joints_.size() < kMaxUrdfJoints,
            fmt::format("{}: not a robot model cgda takes: more than {} joints", file, kMaxUrdfJoints));
    ModelJoint mj;
    mj.name = j->name;
    mj.parent_link = j->parent_link_name;
    mj.child_link = j->child_link_name;
    mj.origin = to_isometry(j->parent_to_joint_origin_transform);
    // urdfdom reads "nan" and "inf" as numbers: no such pose goes on.
    require(mj.origin.matrix().allFinite(), fmt::format("{}: joint '{}': <origin> is not finite", file, j->name));
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        mj.movable = true;
        const Eigen::Vector3d axis(j->axis.x, j->axis.y, j->axis.z);
        require(axis.allFinite() && axis.norm() > 1e-9,
                fmt::format("{}: joint '{}' has a zero or non-finite axis", file, j->name));
        mj.axis = axis.normalized();
        mj.continuous = j->type == urdf::Joint::CONTINUOUS;
        if (mj.continuous) {
          // It turns freely; one turn either way reaches every angle, and
          // keeps the genes, the simulator and the drivers on finite bounds.
          mj.lower = -std::numbers::pi;
          mj.upper = std::numbers::pi;
        } else {
          require(j->limits != nullptr && std::isfinite(j->limits->lower) && std::isfinite(j->limits->upper) &&
                      j->limits->lower <= j->limits->upper,
                  fmt::format("{}: revolute joint '{}' needs <limit lower upper> with finite lower <= upper", file,
                              j->name));
          mj.lower = j->limits->lower;
          mj.upper = j->limits->upper;
        }
        mj.index = static_cast<int>(model.joint_names_.size());
        model.joint_names_.push_back(mj.name);
        break;
      }
      case urdf::Joint::FIXED:
        break;
      default: {
        const char* type = j->type == urdf::Joint::PRISMATIC ? "prismatic"
                           : j->type == urdf::Joint::FLOATING ? "floating"
                           : j->type == urdf::Joint::PLANAR   ? "planar"
                                                              : "unknown";
        throw Error(fmt::format("{}: joint '{}' is {}, which cgda does not take (it takes revolute, continuous and "
                                "fixed joints; docs/urdf.md): make it fixed, or model the motion with revolute "
                                "joints",
                                file, j->name, type));
      }
    }
    if (j->mimic)
      throw Error(fmt::format("{}: joint '{}' has a <mimic>, which cgda does not take (docs/urdf.md): every movable "
                              "joint is driven on its own; remove the <mimic> or make the joint fixed",
                              file, j->name));
    model.joints_.push_back(mj);
    const int here = static_cast<int>(model.joints_.size()) - 1;
    const urdf::LinkConstSharedPtr child = urdf->getLink(j->child_link_name);
    enter(child, here);
    stack.push_back({child});
  }
  return model;
}

std::vector<std::pair<double, double>> RobotModel::joint_limits() const {
  std::vector<std::pair<double, double>> out;
  for (const auto& j : joints_)
    if (j.movable) out.emplace_back(j.lower, j.upper);
  return out;
}

int RobotModel::joint_index(const std::string& name, const std::string& what) const {
  for (std::size_t i = 0; i < joint_names_.size(); ++i)
    if (joint_names_[i] == name) return static_cast<int>(i);
  throw Error(fmt::format("{}: joint '{}' is not a movable joint of the robot model {} (its joints: {})", what,
                          name, file_.string(), joined(joint_names_)));
}

int RobotModel::link_index(const std::string& name, const std::string& what) const {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
    names.push_back(links_[i].name);
  }
  throw Error(fmt::format("{}: link '{}' is not in the robot model {} (its links: {})", what, name,
                          file_.string(), joined(names)));
}

KinematicChain RobotModel::chain(const std::string& link, const Eigen::Isometry3d& tool,
                                 const Eigen::Isometry3d& base) const {
  int l = link_index(link, "tool frame");
  std::vector<KinematicChain::Step> steps;
  while (links_[l].parent_joint >= 0) {
    const ModelJoint& j = joints_[links_[l].parent_joint];
    steps.push_back({j.origin, j.axis, j.index});
    l = link_index(j.parent_link, "chain");
  }
  std::reverse(steps.begin(), steps.end());
  return KinematicChain(std::move(steps), base, tool);
}

KinematicChain::KinematicChain(std::vector<Step> steps, Eigen::Isometry3d base, Eigen::Isometry3d tool)
    : steps_(std::move(steps)), base_(base), tool_(tool) {}

Eigen::Isometry3d KinematicChain::pose(std::span<const double> q) const {
  Eigen::Isometry3d t = base_;
  for (const Step& s : steps_) {
    t = t * s.origin;
    if (s.index >= 0) t.rotate(Eigen::AngleAxisd(q[s.index], s.axis));
  }
  return t * tool_;
}

KinematicChain::Sweep KinematicChain::sweep(std::span<const double> from, std::span<const double> to) const {
  Sweep sw;
  int first = -1, last = -1;
  for (int k = 0; k < static_cast<int>(steps_.size()); ++k) {
    const int i = steps_[k].index;
    if (i >= 0 && from[i] != to[i]) {
      if (first < 0) first = k;
      last = k;
    }
  }
  if (first < 0) {
    sw.fixed_tip_ = pose(from).translation();
    return sw;
  }
  sw.fixed_ = false;
  // Everything before the first moving joint's rotation.
  Eigen::Isometry3d t = base_;
  for (int k = 0; k < first; ++k) {
    t = t * steps_[k].origin;
    if (steps_[k].index >= 0) t.rotate(Eigen::AngleAxisd(from[steps_[k].index], steps_[k].axis));
  }
  sw.before_ = t * steps_[first].origin;
  for (int k = first; k <= last; ++k) {
    const Step& s = steps_[k];
    if (s.index < 0 || from[s.index] == to[s.index]) continue;
    Sweep::Moving m{s.axis, from[s.index], to[s.index] - from[s.index], Eigen::Isometry3d::Identity()};
    // From this joint's rotated frame to the next moving joint's frame (its origin included).
    Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
    int n = k + 1;
    for (; n <= last; ++n) {
      const Step& sn = steps_[n];
      a = a * sn.origin;
      if (sn.index >= 0 && from[sn.index] != to[sn.index]) break;
      if (sn.index >= 0) a.rotate(Eigen::AngleAxisd(from[sn.index], sn.axis));
    }
    m.after = a;
    sw.moving_.push_back(m);
  }
  // Tool point in the last moving joint's rotated frame.
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  for (int k = last + 1; k < static_cast<int>(steps_.size()); ++k) {
    a = a * steps_[k].origin;
    if (steps_[k].index >= 0) a.rotate(Eigen::AngleAxisd(from[steps_[k].index], steps_[k].axis));
  }
  sw.tip_ = (a * tool_).translation();
  return sw;
}

Eigen::Vector3d KinematicChain::Sweep::position(double s) const {
  if (fixed_) return fixed_tip_;
  // Accumulate right to left: p is the tool point expressed in successively
  // earlier frames, so each moving joint costs one rotation and one transform.
  Eigen::Vector3d p = tip_;
  for (auto it = moving_.rbegin(); it != moving_.rend(); ++it) {
    if (it != moving_.rbegin()) p = it->after * p;
    p = Eigen::AngleAxisd(it->from + s * it->delta, it->axis) * p;
  }
  return before_ * p;
}

}  // namespace cgda
