// The participant QoS the framework builds (exposed for tests and for tools
// that create a Fast DDS participant themselves): see participant.h.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "cgda/dds/participant.h"

namespace cgda::dds {

// Localhost-only unless options.interfaces / options.peers add addresses.
// Invalid addresses are a cgda::Error naming the option and the value.
eprosima::fastdds::dds::DomainParticipantQos localhost_participant_qos(const ParticipantOptions& options);

}  // namespace cgda::dds
