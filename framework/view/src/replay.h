// A finished run played back in the mental simulation (cgda-view --report):
// the config's simulator, from its initial state, makes each of the
// report's moves in turn, with the config's scripted interventions after
// the steps they name, and a frame is taken along every move. No DDS and no
// robot: what is drawn is what the simulator computes of those moves.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cgda/host.h"
#include "cgda/scene.h"

namespace cgda::view {

struct ReplayOptions {
  int frames_per_move = 8;     // frames along each move, its end included
  bool camera_images = true;   // a PNG of the world's camera per frame
};

struct Replay {
  nlohmann::json document;              // GET /api/replay (docs/viewer.md)
  std::vector<std::string> camera_png;  // per frame; empty where the world has no camera
  std::vector<Scene> scenes;            // per frame
  std::vector<std::string> warnings;    // what could not be replayed as it ran
};

// What the page knows of the action before any frame (GET /api/replay,
// and a live stream's first message): the config, the action's goals and
// units, the joints, the world's camera; `steps` and `frames` empty.
nlohmann::json action_document(const Host& host, const std::vector<std::string>& joint_names, const Scene& start);

// The report of cgda-host --report, checked for what a replay reads: every
// error is a cgda::Error naming the file and the key.
nlohmann::json read_report(const std::filesystem::path& file);

// `report` from read_report(), made by a run of the action `host` was built
// from (a report of another action, or with moves of another joint count,
// is a cgda::Error).
Replay build_replay(const Host& host, const nlohmann::json& report, const std::string& report_name,
                    const ReplayOptions& options = {});

}  // namespace cgda::view
