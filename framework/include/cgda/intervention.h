// Scripted interventions: someone else changes the world mid-run (a person
// paints cells, moves the board, pushes a joint). The simulated robot and
// the DDS stand-in world read the same [[interventions]] tables.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cgda/config.h"

namespace cgda {

struct Intervention {
  std::optional<int> after_step;    // after the k-th motor execution (1-based)
  std::optional<double> at_time_s;  // or at t seconds after the world started
  std::string what;                 // passed to Simulator::intervene
  Config params;                    // the intervention's table
  std::string where;                // e.g. "paint.toml:40:1: table 'robot.interventions[0]'"
  bool done = false;
};

// The `interventions` array of tables of `config` (none if absent). Each
// needs `what` and exactly one of after_step, at_time_s; errors name the table.
std::vector<Intervention> read_interventions(const Config& config);

}  // namespace cgda
