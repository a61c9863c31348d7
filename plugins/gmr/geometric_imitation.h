// Strategy "gmr": the paper's purely geometric baseline (§VI, Fig. 3 and 5,
// after Calinon et al. 2007). The demonstrated end-effector trajectories
// (x y z over time) are resampled to T points each over their normalised
// time, mapped into the simulated robot's frame (`mirror_y`, `align`), and a
// K-Gaussian mixture over (time, x, y, z) is fitted with OpenCV's EM;
// Gaussian Mixture Regression gives the mean path at T times. Position
// inverse kinematics of the world's tool frame over the genes turns each
// path point into genes, the previous point's solution starting the next;
// `moves` of them, evenly spaced along the path, are executed as motor
// executions. Offline and deterministic: no random number is drawn, so every
// seed gives the same run.
//
// RunResult: evaluations = IK iterations (damped least-squares steps, each
// one Jacobian) over all T path points, all reported with the first move;
// fitness = DTW discrepancy of the features perceived after each move
// against X. Move::fitness is the IK residual [m] of that move's path
// point; Move::predicted the path run in mental execution. Which goals were
// reached is the host's verdict (host_report.h).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/action_model.h"
#include "cgda/config.h"
#include "cgda/kinematics.h"
#include "cgda/strategy.h"
#include "gmr.h"
#include "inverse_kinematics.h"

namespace cgda::gmr {

// How the demonstrations' xyz are put into the simulated world.
struct Mapping {
  bool mirror_y = false;  // y -> -y (left arm to right arm, across the sagittal plane y = 0)
  bool align_wall = false;
  // align = "wall": the demonstrations' samples while they painted (the
  // time window of each in `painting`, as recorded) span a box in y, z that
  // is scaled and translated onto the wall's [y0, y1] x [z0, z1]; x is
  // translated so that their mean lies depth_m behind the wall's plane.
  double wall_x = 0;
  Eigen::Vector2d wall_y = Eigen::Vector2d::Zero(), wall_z = Eigen::Vector2d::Zero();
  double depth_m = 0.02;
  std::vector<std::pair<double, double>> painting;  // per demonstration: [start, end] [s]
};

// What the mapping found and did (for messages and the plot).
struct Alignment {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // p' = scale .* p + offset (after mirroring)
  Eigen::Vector2d box_y = Eigen::Vector2d::Zero(), box_z = Eigen::Vector2d::Zero();  // painting box before
  double mean_x = 0;
  int wall_samples = 0;
};

// Applies `mapping` to the demonstrations' xyz (in place) and returns the
// alignment used. A painting box of no extent, or a window per
// demonstration missing, is a cgda::Error.
Alignment map_demonstrations(std::vector<Demonstration>& demos, const Mapping& mapping);

// The time window in which a recording of the painted percentage grew: from
// its first sample above the first one's value to its first at the largest.
std::pair<double, double> painting_window(const Demonstration& painted);

class GeometricImitation final : public Strategy {
 public:
  explicit GeometricImitation(const Config& config);
  RunResult run(Context& context) override;
  static PluginDescription describe();

  // The mixture fitted to the mapped demonstrations and the regressed path
  // (T rows: x y z), computed at construction.
  const Mixture& mixture() const { return mixture_; }
  const Eigen::MatrixXd& path() const { return path_; }
  const std::vector<Demonstration>& demonstrations() const { return demos_; }
  const Alignment& alignment() const { return alignment_; }

 private:
  void write_plot(const Eigen::MatrixXd& reached) const;

  int k_ = 7;
  int t_ = 600;
  int moves_ = 0;  // 0: the action model's n
  Mapping mapping_;
  Alignment alignment_;
  std::vector<Demonstration> demos_;
  Mixture mixture_{{}};
  Eigen::MatrixXd path_;
  RobotModel model_;
  KinematicChain chain_;
  IkOptions ik_;
  std::optional<std::filesystem::path> plot_;
};

}  // namespace cgda::gmr
