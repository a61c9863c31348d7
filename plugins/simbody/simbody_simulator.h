// The "simbody" simulator plugin: TEO's mental model of itself and of a
// world of objects (docs/algorithms.md §4, §6). The robot is a Simbody multibody system
// built from the URDF (a Pin mobilizer per revolute joint, a linear stop at
// each joint's limits); the world's objects are plugins
// (cgda/world_object.h) that give it contact shapes, which meet through
// Simbody's compliant contact, and follow the tool, draw themselves for the
// camera, give features and world estimates. The arm is position
// controlled: a move follows the straight joint-space path to the (clamped)
// target, and the world changes along the whole path.
//
// The hot path of mental execution never realizes Simbody for the arm: the
// tool's path comes from the URDF chain (the same model, checked against
// Simbody in the tests), and only the wrist sensor's contact force realizes
// the Simbody state, once per evaluation.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "cgda/config.h"
#include "cgda/kinematics.h"
#include "cgda/plugin.h"
#include "cgda/options.h"
#include "cgda/simulator.h"
#include "world.h"

namespace cgda::sim {

struct Sight;

class SimbodySimulator final : public Simulator {
 public:
  // Config keys: `model` (URDF path), `world` (world toml path), optional
  // `check_reach` (bool, default true: the world's [reach] check).
  // Its keys, declared once (cgda/options.h).
  struct Options {
    std::filesystem::path model;
    std::filesystem::path world;
    bool check_reach = true;
    void visit(Keys& keys);
  };
  explicit SimbodySimulator(const Config& config);
  explicit SimbodySimulator(const Options& options);
  static PluginDescription describe();  // its config keys
  SimbodySimulator(const std::filesystem::path& model, const std::filesystem::path& world, bool check_reach = true);
  ~SimbodySimulator() override;
  SimbodySimulator(const SimbodySimulator&);
  SimbodySimulator& operator=(const SimbodySimulator&) = delete;

  const std::vector<std::string>& joint_names() const override;
  std::vector<std::pair<double, double>> joint_limits() const override;
  void reset() override;
  void sync(const SensorData& perceived) override;
  void move(std::span<const double> target) override;
  std::vector<double> joint_positions() const override { return q_; }
  // ee_x ee_y ee_z (the tool frame), then each object's features in world
  // order, then fx fy fz tx ty tz when the world has a wrist sensor.
  std::vector<std::string> feature_names() const override;
  void features(std::span<double> out) const override;
  void sense(const SensorRequest& request, SensorData& out) const override;
  SensorRequest provides() const override;
  // push_joint {joint, delta_deg}; any other is passed to the objects that
  // take it (`object = "name"` picks one of them).
  void intervene(const std::string& what, const Config& params) override;
  // The links as capsules along the URDF chain, the objects' shapes where
  // the state has them, the camera (simbody_scene.cc).
  Scene scene() const override;
  // The robot's links against the world's solids (WorldObject::solids(),
  // link_collisions.h), along every move's path.
  std::optional<Collision> collision() const override;
  std::unique_ptr<Simulator> clone() const override;
  bool copy_state_from(const Simulator& other) override;  // another SimbodySimulator of the same model and world

  // Beyond the interface, for tests and tools.
  const RobotModel& model() const;
  const WorldDescription& world() const;
  // The state of the object named `name` (cgda::Error if the world has none).
  std::span<const double> object_state(const std::string& name) const;
  Eigen::Vector3d tool_position() const;           // from the URDF chain (root frame of the demos)
  Eigen::Isometry3d tool_pose() const;             // the tool frame, the same way
  Eigen::Vector3d simbody_tool_position() const;   // the same point from the realized Simbody state
  Wrench wrench() const;                           // what the wrist sensor reads (zero without one)

  // A tool pressed straight into an object, away from the arm (cgda-probe
  // --press): the contact sphere of object `tool` (empty: the world's only
  // object fixed to a link with a contact sphere) pushed along minus the
  // outward normal (+z) of object `object`'s first contact shape, through
  // the centre of its top (a half-space's plane, a box's +z face, a
  // sphere's pole), to each depth [m] past first touch. The same contact
  // model as the arm's (a Multibody of the same shapes), with the sphere on
  // a body of its own held straight behind it (its holder, 1 m plus the
  // deepest depth away, never inside the object). The object is where the
  // current state has moved it. cgda::Error for an object that is not in
  // the world, fixed to a link or without a contact shape, and for a tool
  // without a contact sphere.
  struct PressSample {
    double depth_m = 0;
    double normal_n = 0;                                 // the force along the normal: > 0 pushes the tool out
    Eigen::Vector3d force_n = Eigen::Vector3d::Zero();  // the contact force on the tool, root axes
  };
  struct Press {
    std::string object, type, tool;
    double tool_radius_m = 0;
    Eigen::Vector3d top = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();  // root frame
    std::vector<PressSample> samples;
  };
  Press press(const std::string& object, std::span<const double> depths_m, const std::string& tool = "") const;

 private:
  struct Shared;
  void start_instance();  // this instance's state, at the shared world's start
  void check_reach() const;
  void check_start() const;
  void shifts(std::vector<Eigen::Vector3d>& out) const;
  void check_sights(const std::vector<Sight>& sights) const;
  void realize_contact() const;
  std::span<double> state_of(std::size_t object);
  std::span<const double> state_of(std::size_t object) const;

  std::shared_ptr<const Shared> shared_;
  std::vector<double> q_;
  std::vector<double> state_;  // every object's state, in world order
  struct SimbodyState;
  std::unique_ptr<SimbodyState> simbody_;  // per instance: SimTK::State + wrench cache
};

}  // namespace cgda::sim
