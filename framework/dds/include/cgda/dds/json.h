// The project's DDS types as JSON (nlohmann::json, found by ADL), one object
// per sample, for cgda-echo and tools: field names as in the IDL, stamps as
// {"sec", "nanosec"}. Images give their size and a byte count, not the pixels.
#pragma once

#include <nlohmann/json.hpp>

#include "cgda/dds/types.h"

namespace cgda::msg {

void to_json(nlohmann::json& j, const Time& v);
void to_json(nlohmann::json& j, const JointState& v);
void to_json(nlohmann::json& j, const JointCommand& v);
void to_json(nlohmann::json& j, const Wrench& v);
void to_json(nlohmann::json& j, const Image& v);
void to_json(nlohmann::json& j, const FeatureVector& v);
void to_json(nlohmann::json& j, const ExecutionProgress& v);
void to_json(nlohmann::json& j, const FinalFeature& v);
void to_json(nlohmann::json& j, const RunSummary& v);
void to_json(nlohmann::json& j, const ActionModel& v);
void to_json(nlohmann::json& j, const MoveTarget& v);
void to_json(nlohmann::json& j, const WorldState& v);

}  // namespace cgda::msg

namespace cgda::dds {

// One sample as one line of JSON, as cgda-echo prints it. Strings come from
// any writer: bytes that are not UTF-8 print as U+FFFD instead of throwing
// (nlohmann's default; found by the cdr fuzz target, docs/robustness.md).
std::string json_line(const nlohmann::json& j);

}  // namespace cgda::dds
