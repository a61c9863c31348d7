// Fuzz target: one sample off the wire. The first byte picks an IDL type,
// the rest is its serialized payload (encapsulation + CDR), decoded by the
// TopicDataType the project's readers register (cgda/dds/checked_type.h
// over cgda/dds/types.h), as Fast DDS decodes what any writer sends. Then what the project makes of it: the
// dds_robot driver's conversion into SensorData (joint positions, wrench, camera
// frame), the robot side's check of a command, and cgda-echo's JSON line.
#include <climits>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "cgda/dds/checked_type.h"
#include "cgda/dds/json.h"
#include "cgda/dds/robot_table.h"
#include "cgda/dds/types.h"
#include "cgda/error.h"
#include "dds_robot_samples.h"
#include "world_commands.h"

namespace {

namespace msg = cgda::msg;
using eprosima::fastrtps::rtps::SerializedPayload_t;

const std::vector<std::string> kJoints = {"r_shoulder_pitch", "r_shoulder_roll", "r_elbow_pitch"};

// Decodes `bytes` as a T; false when the type's deserialize refuses them.
template <class T>
bool decode(const std::uint8_t* bytes, std::size_t size, T& out) {
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, bytes, size);
  payload.length = static_cast<std::uint32_t>(size);
  cgda::dds::CheckedType<cgda::dds::PubSubType<T>> type;
  return type.deserialize(&payload, &out);
}

template <class T>
void echo(const T& sample) {
  cgda::dds::json_line(nlohmann::json(sample));  // as cgda-echo prints a sample
}

void sense(const msg::JointState& s) {
  try {
    const auto q = cgda::dds_robot::state_positions(s, kJoints, "teo/rightArm/state", "teo");
    if (q.size() != kJoints.size()) __builtin_trap();
  } catch (const cgda::Error&) {
  }
}

void sense(const msg::Wrench& w) {
  try {
    cgda::dds_robot::wrench_of(w, "teo/jr3/wrench", "teo");
  } catch (const cgda::Error&) {
  }
}

void sense(const msg::Image& f) {
  try {
    const cgda::Image image = cgda::dds_robot::image_of(f, "teo/camera/rgb", "teo");
    // What the feature plugins rely on (painted_area reads width * height pixels).
    if (image.width < 0 || image.height < 0 ||
        image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
      __builtin_trap();
  } catch (const cgda::Error&) {
  }
}

void sense(const msg::JointCommand& c) {
  cgda::dds::RobotPart part;
  part.name = "rightArm";
  part.joints = kJoints;
  cgda::dds::world::check_command(part, c);
}

template <class T>
void sense(const T&) {}

template <class T>
void run(const std::uint8_t* bytes, std::size_t size) {
  T sample;
  if (!decode(bytes, size, sample)) return;
  sense(sample);
  echo(sample);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t* bytes = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 8) {
    case 0: run<msg::JointState>(bytes, n); break;
    case 1: run<msg::JointCommand>(bytes, n); break;
    case 2: run<msg::Wrench>(bytes, n); break;
    case 3: run<msg::Image>(bytes, n); break;
    case 4: run<msg::FeatureVector>(bytes, n); break;
    case 5: run<msg::ExecutionProgress>(bytes, n); break;
    case 6: run<msg::RunSummary>(bytes, n); break;
    default: run<msg::ActionModel>(bytes, n); break;
  }
  return 0;
}
