// The project's DDS types (generated from idl/*.idl) and, per type, the
// Fast DDS TopicDataType Publisher<T>/Subscriber<T> use by default.
#pragma once

#include <cgda/msg/action_model.h>
#include <cgda/msg/action_modelPubSubTypes.h>
#include <cgda/msg/emergency_stop.h>
#include <cgda/msg/emergency_stopPubSubTypes.h>
#include <cgda/msg/execution_progress.h>
#include <cgda/msg/execution_progressPubSubTypes.h>
#include <cgda/msg/feature_vector.h>
#include <cgda/msg/feature_vectorPubSubTypes.h>
#include <cgda/msg/image.h>
#include <cgda/msg/imagePubSubTypes.h>
#include <cgda/msg/joint_command.h>
#include <cgda/msg/joint_commandPubSubTypes.h>
#include <cgda/msg/joint_state.h>
#include <cgda/msg/joint_statePubSubTypes.h>
#include <cgda/msg/move_target.h>
#include <cgda/msg/move_targetPubSubTypes.h>
#include <cgda/msg/run_summary.h>
#include <cgda/msg/run_summaryPubSubTypes.h>
#include <cgda/msg/stamp.h>
#include <cgda/msg/wrench.h>
#include <cgda/msg/wrenchPubSubTypes.h>
#include <cgda/msg/world_state.h>
#include <cgda/msg/world_statePubSubTypes.h>

namespace cgda::dds {

// PubSubTypeOf<T>::type is the generated TopicDataType of T. A third-party
// type passes its own as Publisher<T, ItsPubSubType>.
template <class T> struct PubSubTypeOf;
#define CGDA_DDS_PUBSUB(T)                      \
  template <> struct PubSubTypeOf<msg::T> {     \
    using type = msg::T##PubSubType;            \
  }
CGDA_DDS_PUBSUB(JointState);
CGDA_DDS_PUBSUB(JointCommand);
CGDA_DDS_PUBSUB(MoveTarget);
CGDA_DDS_PUBSUB(WorldState);
CGDA_DDS_PUBSUB(Wrench);
CGDA_DDS_PUBSUB(Image);
CGDA_DDS_PUBSUB(FeatureVector);
CGDA_DDS_PUBSUB(ExecutionProgress);
CGDA_DDS_PUBSUB(RunSummary);
CGDA_DDS_PUBSUB(ActionModel);
CGDA_DDS_PUBSUB(EmergencyStop);
#undef CGDA_DDS_PUBSUB

template <class T>
using PubSubType = typename PubSubTypeOf<T>::type;

// The DDS type name other vendors see, e.g. "cgda::msg::JointState".
template <class T, class PubSub = PubSubType<T>>
std::string type_name() {
  return PubSub().getName();
}

}  // namespace cgda::dds
