// servoflow discovery: a Fast DDS discovery server (what `fastdds discovery -i ID -l ADDR -p PORT`
// runs), so a graph can span hosts where multicast does not reach.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <csignal>
#include <sstream>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "monitor_internal.hpp"
#include "servoflow/network.hpp"
#include "transport.hpp"

namespace fdds = eprosima::fastdds::dds;

namespace servoflow {

int run_discovery_server(const DiscoveryServerOptions& opt) {
  DiscoveryServerAddress a;
  try {
    a = parse_discovery_server(opt.listen);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: --listen: %s\n", e.what());
    return kExitUsage;
  }
  if (opt.id < 0 || opt.id > 255) {
    std::fprintf(stderr, "error: --id %d: expected 0..255\n", opt.id);
    return kExitUsage;
  }
  monitor::SignalScope signals;
  fdds::DomainParticipantQos pqos = fdds::PARTICIPANT_QOS_DEFAULT;
  pqos.name("servoflow/discovery");
  auto& dc = pqos.wire_protocol().builtin.discovery_config;
  dc.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::SERVER;
  // The server also pings its clients and peers on this period (default 450 ms).
  dc.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 100000000);
  dc.leaseDuration_announcementperiod = eprosima::fastrtps::Duration_t(0, 200000000);
  std::istringstream(discovery_server_prefix(opt.id)) >> pqos.wire_protocol().prefix;
  eprosima::fastrtps::rtps::Locator_t loc;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, a.ip);
  loc.port = a.port;
  pqos.wire_protocol().builtin.metatrafficUnicastLocatorList.push_back(loc);
  pqos.transport().use_builtin_transports = false;
  pqos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* p = factory->create_participant(0, pqos);
  if (!p) {
    std::fprintf(stderr, "error: cannot start a discovery server on %s:%u (is the address one of this host's, and the "
                         "port free?)\n", a.ip.c_str(), a.port);
    return kExitError;
  }
  std::fprintf(stderr, "discovery server %d listening on %s:%u (Ctrl-C to stop)\n", opt.id, a.ip.c_str(), a.port);
  while (!monitor::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  factory->delete_participant(p);
  return kExitOk;
}

}  // namespace servoflow
