#pragma once
// Graphs across hosts: a Fast DDS discovery server, and the DDS Security credentials of a graph.
// Entry points of the CLI's `discovery` and `security init` commands (see docs/distributed.md).

#include <string>

#include "servoflow/runner.hpp"

namespace servoflow {

struct DiscoveryServerOptions {
  std::string listen;  // IPv4[:PORT] the server listens on (PORT default 11811)
  int id = 0;          // server id; its GUID prefix is the one `fastdds discovery -i ID` uses
};
// Runs a discovery server until SIGINT/SIGTERM; exit code.
int run_discovery_server(const DiscoveryServerOptions& options);

struct SecurityInitOptions : GraphOptions {
  std::string dir;  // output folder; an existing CA in it is kept, everything else rewritten
  int days = 365;   // validity of the identities
};
// Writes the CA, the governance, one identity per process of the graph, "all" (the graph in one
// process) and "observer" (monitoring, subscribe only), with permissions computed from the graph;
// prints what it wrote. Exit code.
int security_init(const SecurityInitOptions& options);

}  // namespace servoflow
