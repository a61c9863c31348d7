// The participant QoS the framework builds (exposed for tests and for tools
// that create a Fast DDS participant themselves): see participant.h.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "cgda/dds/participant.h"

namespace cgda::dds {

// Localhost-only unless options.interfaces / options.peers add addresses.
// Invalid addresses are a cgda::Error naming the option and the value.
// With options.security, the DDS Security plugins are on (add_security_properties).
eprosima::fastdds::dds::DomainParticipantQos localhost_participant_qos(const ParticipantOptions& options);

// The participant properties that turn on Fast DDS's built-in DDS Security
// plugins (auth builtin.PKI-DH, access builtin.Access-Permissions, crypto
// builtin.AES-GCM-GMAC) with `files` as file: URIs (cgda/dds/security.h).
void add_security_properties(const SecurityFiles& files, eprosima::fastdds::dds::DomainParticipantQos& qos);

}  // namespace cgda::dds
