// Genes to joints (docs/algorithms.md §5): which joints the genes drive, in which order,
// with sign, offset and bounds in degrees; every other joint holds a
// configured value.
//   joint = held value for undriven joints
//   joint = deg2rad(sign * gene + offset_deg) for driven ones
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "cgda/config.h"
#include "cgda/optimizer.h"

namespace cgda {

struct GeneJoint {
  std::string joint;
  double sign = 1;          // +1 or -1
  double offset_deg = 0;
  double lower_deg = -15;   // gene bounds
  double upper_deg = 100;
};

class GeneMap {
 public:
  GeneMap() = default;
  // [genes] table: `joints = [{joint, sign, offset_deg, lower_deg, upper_deg}, ...]`
  // and `hold = { joint = deg, ... }`; joint names checked against `joint_names`.
  GeneMap(const Config& genes, const std::vector<std::string>& joint_names);
  GeneMap(std::vector<GeneJoint> genes, std::vector<std::string> joint_names,
          std::vector<double> hold_rad);

  int size() const { return static_cast<int>(genes_.size()); }  // DoF
  const std::vector<GeneJoint>& genes() const { return genes_; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  Bounds bounds() const;  // degrees, per gene
  // Narrows every gene's bounds to what its joint's limits [rad] allow (the
  // paper's [-15, 100] deg exceeds some of TEO's joints) and returns one
  // warning per gene whose bounds move by more than 1e-6 deg; a bound within
  // 1e-6 deg of its limit is set to the limit silently. Bounds entirely
  // outside the limits throw, and so does a held value outside its joint's
  // limits (a hold_deg the robot could never reach).
  std::vector<std::string> clamp_to(const std::vector<std::pair<double, double>>& limits_rad);
  // Full joint vector [rad] for one DoF-sized slice of genes [deg].
  void to_joints(std::span<const double> genes_deg, std::span<double> joints_rad) const;
  std::vector<double> to_joints(std::span<const double> genes_deg) const;
  // The same for genes as an optimizer holds them.
  std::vector<double> to_joints(const Eigen::VectorXd& genes_deg) const {
    return to_joints(std::span<const double>(genes_deg.data(), static_cast<std::size_t>(genes_deg.size())));
  }
  // The inverse: the genes [deg] of a perceived pose (joint names and [rad],
  // any order, a superset allowed), each clamped to its bounds (a perceived
  // pose may sit a hair outside them). A gene's joint missing is an error.
  Eigen::VectorXd from_joints(const std::vector<std::string>& names, std::span<const double> joints_rad) const;
  const std::vector<double>& hold() const { return hold_rad_; }  // joints when no gene drives them

 private:
  std::vector<GeneJoint> genes_;
  std::vector<std::string> joint_names_;
  std::vector<int> index_;        // joint index of each gene
  std::vector<double> hold_rad_;  // full vector of held values
  // Per joint, where its held value was configured ("FILE:LINE:COL: key
  // 'genes.hold_deg.x'"); empty for a joint held at 0 by default.
  std::vector<std::string> hold_where_;
};

}  // namespace cgda
