#pragma once
// The Fast DDS QoS the transport gives its participant, writers and readers: separate so that the
// benchmark's raw Fast DDS ping-pong uses exactly the same settings as the project's hop.

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <string>

#include "transport.hpp"

namespace servoflow {

// Name, announcements, UDP transport, discovery servers (a super client when `super_client`),
// DDS Security properties (after check_credentials) and the servoflow.host property.
eprosima::fastdds::dds::DomainParticipantQos participant_qos(const std::string& name, bool super_client,
                                                              const NetworkConfig& net);
eprosima::fastdds::dds::DataWriterQos writer_qos(eprosima::fastdds::dds::Publisher* pub, const QosSpec& q);
eprosima::fastdds::dds::DataReaderQos reader_qos(eprosima::fastdds::dds::Subscriber* sub, const QosSpec& q);

}  // namespace servoflow
