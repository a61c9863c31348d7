// What the simbody suites share for posing TEO's right arm in a world: one
// copy of the joint vector the paper's three genes give.
#pragma once

#include <cmath>
#include <vector>

#include "simbody_simulator.h"

namespace cgda::sim::test {

inline constexpr double kDeg = M_PI / 180.0;

// The joint vector with the world's held joints at their initial values
// and three right-arm angles [deg]: shoulder pitch, shoulder roll, elbow
// pitch (joints 2, 3 and 5 of TEO's model).
inline std::vector<double> arm(const SimbodySimulator& sim, double sp_deg, double sr_deg, double ep_deg) {
  std::vector<double> q(sim.joint_names().size(), 0.0);
  for (const auto& [joint, deg] : sim.world().initial_deg) q[sim.model().joint_index(joint, "test")] = deg * kDeg;
  q[2] = sp_deg * kDeg;
  q[3] = sr_deg * kDeg;
  q[5] = ep_deg * kDeg;
  return q;
}

}  // namespace cgda::sim::test
