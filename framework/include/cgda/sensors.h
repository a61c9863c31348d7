// What the robot (or a simulated world) perceives: plain data, SI units, no
// DDS or OpenCV types, so that every plugin kind can share it.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cgda {

// An 8-bit RGB image, row-major, 3 bytes a pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // width * height * 3
};

// Force [N] and torque [N m] in the sensor frame: Fx Fy Fz Tx Ty Tz.
using Wrench = std::array<double, 6>;

// Estimates of world state that feature plugins derive from the sensors and
// a simulator can be synced to, keyed by name, e.g. "painted_cells" -> 64
// values of 0/1 in row-major wall order.
using WorldEstimate = std::map<std::string, std::vector<double>>;

// What a reader of SensorData asks a simulator to sense besides the joints
// (always given): a feature plugin declares it (Feature::needs()), so that
// mental execution renders a camera image only when a feature reads one.
// The same struct says what a simulator can give (Simulator::provides()):
// the host checks every feature's needs against it when it assembles a run.
struct SensorRequest {
  bool wrench = false;  // the wrist force/torque sensor
  bool image = false;   // the camera
  bool world = false;   // world estimates from the simulator's own state (mind only)

  static SensorRequest all() { return {true, true, true}; }
  SensorRequest& operator|=(const SensorRequest& o) {
    wrench = wrench || o.wrench;
    image = image || o.image;
    world = world || o.world;
    return *this;
  }
  // Everything `need` asks for is in this.
  bool covers(const SensorRequest& need) const {
    return (wrench || !need.wrench) && (image || !need.image) && (world || !need.world);
  }
};

struct SensorData {
  double time_s = 0;                      // when it was sensed
  std::vector<std::string> joint_names;   // model joint names
  std::vector<double> joint_positions;    // [rad], same order
  std::optional<Wrench> wrench;           // wrist force/torque sensor
  std::optional<Image> image;             // camera looking at the work space
  WorldEstimate world;                    // filled by feature plugins
};

}  // namespace cgda
