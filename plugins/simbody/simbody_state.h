// Private to the simbody plugin: what a SimbodySimulator holds, for the
// files that implement it (simbody_simulator.cc, and simbody_press.cc for
// the probe's press): the objects' slots, the state shared by clones, and
// each clone's Simbody state.
#pragma once

#include <cstddef>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "link_collisions.h"
#include "multibody.h"
#include "simbody_simulator.h"

namespace cgda::sim {

// The radius of a link drawn, and kept out of the world, as a capsule along
// the chain (a link without <collision> shapes).
constexpr double kLinkRadius = 0.025;  // [m]

// One object of the world as the simulator holds it.
struct ObjectSlot {
  const WorldObjectEntry* entry = nullptr;
  std::size_t offset = 0, size = 0;           // its part of the state vector
  std::size_t feature_offset = 0, features = 0;
  bool on_link = false;
  Eigen::Isometry3d root_to_object = Eigen::Isometry3d::Identity();  // fixed to the world
  KinematicChain chain;                                               // fixed to a link: root -> object
  int contact_body = -1;                                              // its world body in the multibody, if any
  bool watched = false;  // a camera sees it and reads its features: each frame must show all of it
  std::vector<std::string> interventions;
};

// Everything immutable after construction, shared by clones (each clone has
// its own joint vector, object states and Simbody state).
struct SimbodySimulator::Shared {
  RobotModel model;
  WorldDescription world;
  KinematicChain tool_chain;
  int tool_link = -1;
  std::vector<double> initial;
  std::vector<std::pair<double, double>> limits;
  std::vector<ObjectSlot> objects;
  std::vector<std::size_t> followers;  // objects that follow the tool
  std::vector<double> initial_state;
  std::vector<std::string> feature_names;
  std::size_t wrench_offset = 0;       // of fx in the features, when there is a sensor
  bool gives_estimates = false;
  std::size_t contact_bodies = 0;
  std::unique_ptr<Multibody> multibody;
  LinkCollisions collisions;  // the links against the world's solids
};

struct SimbodySimulator::SimbodyState {
  Multibody::State state;
  bool valid = false;
  Wrench wrench{};
  std::vector<Eigen::Vector3d> displacements;  // of each world body, reused
  // The camera's noise generator: this instance's own, part of its state
  // (VirtualCamera::noise_start()); unused without a noisy camera.
  std::mt19937_64 camera_noise;
  // The links against the world: the first contact since the state was
  // set, where it was, and the buffers of the check.
  LinkHit hit;
  std::vector<double> hit_joints;
  std::vector<Eigen::Vector3d> shifts;  // each object's displacement at a move's start
  LinkCollisions::Scratch scratch;
};

// The links against the world's solids (simbody_collisions.cc): those of
// the objects fixed to the world, what the links carry as part of them.
LinkCollisions world_collisions(const RobotModel& model, const WorldDescription& world,
                                const std::vector<ObjectSlot>& objects, int tool_link);

// An object's contact shape in a frame, as the multibody takes it.
MultibodySurface multibody_surface(const ContactSurface& c, const Eigen::Isometry3d& frame);

}  // namespace cgda::sim
