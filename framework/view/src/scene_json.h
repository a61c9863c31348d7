// The viewer's wire format of a scene (docs/viewer.md): one owner for what
// the page reads, whether a frame comes from a replay or from a live run.
#pragma once

#include <nlohmann/json.hpp>

#include "cgda/scene.h"

namespace cgda::view {

// {"joints", "tool", "links", "objects"}: positions in metres in the robot's
// root frame, poses as 16 numbers column-major (root <- shape).
nlohmann::json frame_json(const Scene& scene);
// {"width", "height", "fx", "cx", "cy", "pose"}, or null without a camera.
nlohmann::json camera_json(const Scene& scene);
// Links alone: the ghost arm of a move's target.
nlohmann::json links_json(const Scene& scene);

}  // namespace cgda::view
