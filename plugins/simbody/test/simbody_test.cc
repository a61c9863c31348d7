#include <gtest/gtest.h>

#include "simbody_simulator.h"

namespace cgda::sim {
namespace {
const std::filesystem::path kConfigs = std::filesystem::path(CGDA_SOURCE_DIR) / "configs";

TEST(SimbodyPaint, Loads) {
  SimbodySimulator sim(kConfigs / "teo/teo.urdf", kConfigs / "worlds/paint.toml");
  EXPECT_EQ(sim.joint_names().size(), 8u);
}
}  // namespace
}  // namespace cgda::sim
