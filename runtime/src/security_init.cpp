// servoflow security init: the permissions of each process computed from the graph, then the
// credentials written by security.cpp.

#include <cstdio>
#include <map>
#include <set>

#include "graph_spec.hpp"
#include "security.hpp"
#include "servoflow/network.hpp"
#include "transport.hpp"

namespace servoflow {

GraphSpec load_for_run(const GraphOptions& opt);

namespace {

std::vector<std::string> sorted(const std::set<std::string>& s) { return {s.begin(), s.end()}; }

// A process may publish exactly the topics its nodes write and subscribe to those its nodes read
// (plus the lockstep start channel of its graph); the observer may subscribe to every servoflow
// topic and publish nothing.
std::vector<IdentityGrant> grants_of(const GraphSpec& g) {
  std::map<std::string, std::set<std::string>> pub, sub;
  const std::string sync = "sf_sync/" + g.name;
  for (const auto& [proc, members] : g.processes) {
    pub[proc].insert(sync);
    sub[proc].insert(sync);
  }
  for (const NodeSpec& n : g.nodes) {
    const std::string proc = g.process_of(n.name);
    for (const std::string& p : {std::string("all"), proc}) {
      if (p.empty()) continue;
      for (const auto& o : n.outputs) pub[p].insert(Transport::dds_topic_name(o.topic));
      for (const auto& i : n.inputs) sub[p].insert(Transport::dds_topic_name(i.topic));
    }
  }
  std::vector<IdentityGrant> out;
  std::set<std::string> names{"all"};
  for (const auto& [proc, members] : g.processes) names.insert(proc);
  for (const auto& name : names) out.push_back({name, sorted(pub[name]), sorted(sub[name])});
  out.push_back({"observer", {}, {"sf/*"}});
  return out;
}

}  // namespace

int security_init(const SecurityInitOptions& opt) {
  GraphSpec g;
  try {
    g = load_for_run(opt);
  } catch (const GraphError& e) {
    std::fputs(e.what(), stderr);
    return kExitError;
  }
  bool reserved = false;
  for (const auto& [proc, members] : g.processes) reserved = reserved || proc == "observer" || proc == "all";
  if (reserved) {
    std::fprintf(stderr, "error: security init: a process named 'observer' or 'all' would share its identity's name\n");
    return kExitUsage;
  }
  std::vector<IdentityGrant> grants = grants_of(g);
  try {
    write_credentials(opt.dir, g.name, grants, -3600, static_cast<long long>(opt.days) * 86400);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitError;
  }
  std::printf("%s: CA ca.cert.pem (key ca.key.pem: keep it private), governance.p7s\n", opt.dir.c_str());
  for (const auto& gr : grants)
    std::printf("  %-12s %s  publish %zu, subscribe %zu topic(s)\n", gr.name.c_str(),
                identity_subject(g.name, gr.name).c_str(), gr.publish.size(), gr.subscribe.size());
  return kExitOk;
}

}  // namespace servoflow
