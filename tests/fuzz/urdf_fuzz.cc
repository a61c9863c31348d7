// Fuzz target: the URDF loader (cgda::RobotModel, framework/src/kinematics.cc,
// over urdfdom), then what the simulator and the features ask of a model:
// limits, and the chain to every link evaluated at q = 0.
#include <cmath>
#include <cstdint>
#include <vector>

#include "cgda/error.h"
#include "cgda/kinematics.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = cgda::fuzz::write_file("robot.urdf", cgda::fuzz::as_text(data, size));
  try {
    const cgda::RobotModel model = cgda::RobotModel::load(file);
    const auto limits = model.joint_limits();
    if (limits.size() != model.joint_names().size()) __builtin_trap();
    // A model loaded holds finite numbers only (NaN is refused at the edge).
    for (const cgda::ModelJoint& j : model.joints())
      if (!j.origin.matrix().allFinite() || !j.axis.allFinite() || !std::isfinite(j.lower) || !std::isfinite(j.upper))
        __builtin_trap();
    for (const cgda::ModelLink& l : model.links())
      if (!std::isfinite(l.mass) || !l.com.allFinite() || !l.inertia.allFinite()) __builtin_trap();
    const std::vector<double> q(model.joint_names().size(), 0.0);
    for (const cgda::ModelLink& link : model.links()) {
      const auto chain = model.chain(link.name, Eigen::Isometry3d::Identity());
      chain.position(q);
      chain.sweep(q, q).position(0.5);
    }
  } catch (const cgda::Error&) {
  }
  return 0;
}
