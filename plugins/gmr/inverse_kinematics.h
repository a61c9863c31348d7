// Position inverse kinematics of the tool frame over the genes (docs/algorithms.md §5):
// damped least squares on the URDF chain (cgda::KinematicChain), the
// Jacobian by central differences of forward kinematics, every step clamped
// to the genes' bounds. The genes drive a few joints; the others hold their
// GeneMap values, as in every motor execution.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgda/genes.h"
#include "cgda/kinematics.h"

namespace cgda::gmr {

struct IkOptions {
  double tolerance_m = 1e-3;  // done when the tool is this close to the target
  int max_iterations = 100;   // per target
  double damping = 0.05;      // lambda of (J J^T + lambda^2 I) [m]
  double max_step_deg = 10;   // largest gene change per iteration
};

struct IkSolution {
  Eigen::VectorXd genes_deg;
  Eigen::Vector3d reached;  // tool position at genes_deg
  double error_m = 0;       // |reached - target|
  int iterations = 0;       // damped least-squares steps taken (one Jacobian each)
};

class InverseKinematics {
 public:
  // `model_joints`: the chain's joint vector order (RobotModel::joint_names());
  // every joint the genes drive must be in it (else cgda::Error).
  InverseKinematics(KinematicChain chain, const GeneMap& genes, const std::vector<std::string>& model_joints,
                    IkOptions options = {});

  Eigen::Vector3d position(const Eigen::VectorXd& genes_deg) const;  // forward kinematics
  IkSolution solve(const Eigen::Vector3d& target, const Eigen::VectorXd& start_genes_deg) const;

 private:
  KinematicChain chain_;
  const GeneMap* genes_;
  std::vector<int> to_model_;  // GeneMap joint i -> model joint index, -1 if the model lacks it
  int model_size_ = 0;
  IkOptions options_;
};

}  // namespace cgda::gmr
