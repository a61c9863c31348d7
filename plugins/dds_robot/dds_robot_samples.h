// The dds_robot driver's reading of one sample from the wire into cgda's plain
// types (cgda/sensors.h): a part's joint positions from a JointState, the
// wrist wrench, the camera frame. Free functions of the sample alone, so
// that a fuzz target (tests/fuzz) can feed them what any writer could send.
// A sample that cannot be read is a cgda::Error naming the topic, after
// `who` (the registered plugin, e.g. "dds_robot").
#pragma once

#include <string>
#include <vector>

#include <cgda/msg/image.h>
#include <cgda/msg/joint_state.h>
#include <cgda/msg/wrench.h>

#include "cgda/sensors.h"

namespace cgda::dds_robot {

// Why a sample is malformed: `cause`, a few fixed words that the driver
// counts dropped samples by ("with a position not finite"), and `text`,
// this sample's detail; both empty when it is fine. The subscriber drops
// such a sample, with a warning; the readers below refuse it.
struct SampleFault {
  std::string cause;
  std::string text;
};
SampleFault check_state(const std::vector<std::string>& joints, const msg::JointState& s);
SampleFault check_wrench(const msg::Wrench& w);
SampleFault check_image(const msg::Image& f);

// The positions [rad] of `joints`, in that order, matched by name in `state`.
std::vector<double> state_positions(const msg::JointState& state, const std::vector<std::string>& joints,
                                    const std::string& topic, const std::string& who);
// Forces [N] and torques [N m], every one finite.
Wrench wrench_of(const msg::Wrench& sample, const std::string& topic, const std::string& who);
// An rgb8 frame with width * height * 3 bytes.
Image image_of(const msg::Image& frame, const std::string& topic, const std::string& who);

}  // namespace cgda::dds_robot
