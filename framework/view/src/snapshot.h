// A still image of a replay's frame (cgda-view --snapshot): the same
// shapes the page draws, projected by a pinhole camera that looks at the
// whole scene from behind the robot's right shoulder, painted far to near
// with OpenCV. No browser is needed to make the documentation's pictures.
#pragma once

#include <string>
#include <vector>

#include "replay.h"

namespace cgda::view {

struct SnapshotOptions {
  int width = 960, height = 720;
  int frame = -1;  // -1: the last
};

// The PNG's bytes.
std::vector<unsigned char> snapshot_png(const Replay& replay, const SnapshotOptions& options);

}  // namespace cgda::view
