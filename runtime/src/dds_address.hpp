#pragma once
// DDS domain ids and discovery server addresses: what the graph loader and the CLI check before
// any participant exists (std + POSIX only, so the loader's fuzz target needs nothing else).

#include <arpa/inet.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace servoflow {

// Fast DDS 2.9's default port mapping has ports for domain ids 0..232 only.
constexpr int kMaxDomainId = 232;
constexpr std::uint16_t kDefaultDiscoveryPort = 11811;

// A discovery server's unicast address, "IPv4[:PORT]" (PORT default 11811).
struct DiscoveryServerAddress {
  std::string ip;
  std::uint16_t port = kDefaultDiscoveryPort;
  int id = 0;  // the server's GUID prefix is derived from it (as `fastdds discovery -i ID` does)
};

// Throws std::invalid_argument saying what was expected.
inline DiscoveryServerAddress parse_discovery_server(const std::string& text) {
  DiscoveryServerAddress a;
  std::string host = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    host = text.substr(0, colon);
    const std::string port = text.substr(colon + 1);
    char* end = nullptr;
    long p = std::strtol(port.c_str(), &end, 10);
    if (port.empty() || *end != '\0' || p < 1 || p > 65535)
      throw std::invalid_argument("discovery server '" + text + "': port '" + port + "' is not a number 1..65535");
    a.port = static_cast<std::uint16_t>(p);
  }
  in_addr ip{};
  if (inet_pton(AF_INET, host.c_str(), &ip) != 1)
    throw std::invalid_argument("discovery server '" + text + "': expected IPv4[:PORT] (e.g. 10.0.0.1:" +
                                std::to_string(kDefaultDiscoveryPort) + "); '" + host + "' is not an IPv4 address");
  a.ip = host;
  return a;
}

// The GUID prefix of server `id`: Fast DDS's well-known base with the id in its third byte.
inline std::string discovery_server_prefix(int id) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "44.53.%02x.5f.45.50.52.4f.53.49.4d.41", id & 0xff);
  return buf;
}

}  // namespace servoflow
