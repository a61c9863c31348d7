#include "inverse_kinematics.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "cgda/error.h"

namespace cgda::gmr {

InverseKinematics::InverseKinematics(KinematicChain chain, const GeneMap& genes,
                                     const std::vector<std::string>& model_joints, IkOptions options)
    : chain_(std::move(chain)), genes_(&genes), model_size_(static_cast<int>(model_joints.size())),
      options_(options) {
  for (const auto& name : genes.joint_names()) {
    const auto it = std::find(model_joints.begin(), model_joints.end(), name);
    to_model_.push_back(it == model_joints.end() ? -1 : static_cast<int>(it - model_joints.begin()));
  }
  for (const auto& g : genes.genes()) {
    const auto it = std::find(model_joints.begin(), model_joints.end(), g.joint);
    require(it != model_joints.end(),
            fmt::format("gmr: the genes drive joint '{}', which the robot model does not have", g.joint));
  }
}

Eigen::Vector3d InverseKinematics::position(const Eigen::VectorXd& genes_deg) const {
  const std::vector<double> joints = genes_->to_joints(genes_deg);
  std::vector<double> q(static_cast<std::size_t>(model_size_), 0.0);
  for (std::size_t i = 0; i < joints.size() && i < to_model_.size(); ++i)
    if (to_model_[i] >= 0) q[static_cast<std::size_t>(to_model_[i])] = joints[i];
  return chain_.position(q);
}

IkSolution InverseKinematics::solve(const Eigen::Vector3d& target, const Eigen::VectorXd& start_genes_deg) const {
  const Bounds bounds = genes_->bounds();
  const int n = genes_->size();
  require(start_genes_deg.size() == n,
          fmt::format("gmr: IK started from {} genes, the gene map has {}", start_genes_deg.size(), n));
  auto clamp = [&](Eigen::VectorXd& g) {
    for (int i = 0; i < n; ++i) g(i) = std::clamp(g(i), bounds.lower(i), bounds.upper(i));
  };
  IkSolution s;
  s.genes_deg = start_genes_deg;
  clamp(s.genes_deg);
  s.reached = position(s.genes_deg);
  s.error_m = (target - s.reached).norm();
  constexpr double h = 1e-3;  // [deg], central differences
  const double lambda2 = options_.damping * options_.damping;
  while (s.error_m > options_.tolerance_m && s.iterations < options_.max_iterations) {
    ++s.iterations;
    Eigen::MatrixXd jac(3, n);  // [m / rad]
    for (int i = 0; i < n; ++i) {
      Eigen::VectorXd a = s.genes_deg, b = s.genes_deg;
      a(i) += h;
      b(i) -= h;
      jac.col(i) = (position(a) - position(b)) / (2 * h * M_PI / 180.0);
    }
    const Eigen::Vector3d e = target - s.reached;
    const Eigen::Matrix3d jjt = jac * jac.transpose() + lambda2 * Eigen::Matrix3d::Identity();
    Eigen::VectorXd step = jac.transpose() * jjt.ldlt().solve(e) * (180.0 / M_PI);
    const double largest = step.cwiseAbs().maxCoeff();
    if (largest > options_.max_step_deg) step *= options_.max_step_deg / largest;
    Eigen::VectorXd next = s.genes_deg + step;
    clamp(next);
    const Eigen::Vector3d reached = position(next);
    const double error = (target - reached).norm();
    if (error >= s.error_m) {
      // A step that does not help (a bound, or too long for the curvature):
      // halve it a few times, else stop where we are.
      bool better = false;
      for (int half = 0; half < 6 && !better; ++half) {
        step *= 0.5;
        next = s.genes_deg + step;
        clamp(next);
        const Eigen::Vector3d r = position(next);
        const double err = (target - r).norm();
        if (err < s.error_m) {
          s.genes_deg = next;
          s.reached = r;
          s.error_m = err;
          better = true;
        }
      }
      if (!better) break;
      continue;
    }
    s.genes_deg = next;
    s.reached = reached;
    s.error_m = error;
  }
  return s;
}

}  // namespace cgda::gmr
