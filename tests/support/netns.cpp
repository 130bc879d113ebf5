#include "netns.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <sstream>

extern char** environ;

namespace servoflow::test {

namespace {
const char* kIp = "/usr/sbin/ip";
constexpr const char* kNetPrefix = "10.231.";
}  // namespace

int run_command(const std::vector<std::string>& argv, std::string* output) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) return 127;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
  std::vector<std::string> args = argv;
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, cargs[0], &fa, nullptr, cargs.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  if (output) *output = out;
  if (rc != 0) return 127;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

namespace {

bool ip(const std::vector<std::string>& args, std::string& error) {
  std::vector<std::string> argv{kIp};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string out;
  if (run_command(argv, &out) == 0) return true;
  std::string cmd = "ip";
  for (const auto& a : args) cmd += " " + a;
  error = "`" + cmd + "` failed: " + out;
  return false;
}

// Namespaces of earlier runs whose process is gone (a SIGKILLed test leaves them).
void delete_stale() {
  std::string out;
  if (run_command({kIp, "netns", "list"}, &out) != 0) return;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::string name = line.substr(0, line.find(' '));
    if (name.rfind("sft-", 0) != 0) continue;
    pid_t pid = static_cast<pid_t>(std::atol(name.c_str() + 4));
    if (pid > 0 && kill(pid, 0) != 0 && errno == ESRCH) run_command({kIp, "netns", "del", name});
  }
}

}  // namespace

NetNamespaces::NetNamespaces(const std::string& tag, const Options& o) : subnet_(o.subnet) {
  if (geteuid() != 0) {
    error_ = "network namespaces need root (CAP_SYS_ADMIN); this test runs as uid " + std::to_string(geteuid());
    return;
  }
  delete_stale();
  prefix_ = "sft-" + std::to_string(getpid()) + "-" + tag;
  if (!setup(o)) {
    teardown();
    error_ = "cannot make network namespaces: " + error_;
  }
}

bool NetNamespaces::setup(const Options& o) {
  hub_ = prefix_ + "-hub";
  if (!ip({"netns", "add", hub_}, error_)) {
    hub_.clear();
    return false;
  }
  // Without snooping the bridge floods multicast to every port, as a plain switch does.
  if (!ip({"-n", hub_, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"}, error_) ||
      !ip({"-n", hub_, "link", "set", "br0", "up"}, error_))
    return false;
  for (int i = 0; i < o.hosts; ++i) {
    std::string ns = prefix_ + "-" + std::to_string(i);
    if (!ip({"netns", "add", ns}, error_)) return false;
    names_.push_back(ns);
    std::string port = "p" + std::to_string(i);
    if (!ip({"-n", ns, "link", "set", "lo", "up"}, error_) ||
        !ip({"link", "add", "eth0", "netns", ns, "type", "veth", "peer", "name", port, "netns", hub_}, error_) ||
        !ip({"-n", hub_, "link", "set", port, "master", "br0", "up"}, error_) ||
        !ip({"-n", ns, "addr", "add", address(i) + "/24", "dev", "eth0"}, error_) ||
        !ip({"-n", ns, "link", "set", "eth0", "multicast", o.multicast ? "on" : "off", "up"}, error_))
      return false;
    // Fast DDS's default discovery sends to 239.255.0.1: it needs a route for multicast.
    if (o.multicast && !ip({"-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0"}, error_)) return false;
  }
  return true;
}

NetNamespaces::~NetNamespaces() { teardown(); }

void NetNamespaces::teardown() {
  for (const auto& ns : names_) run_command({kIp, "netns", "del", ns});
  if (!hub_.empty()) run_command({kIp, "netns", "del", hub_});
  names_.clear();
  hub_.clear();
}

std::string NetNamespaces::address(int host) const {
  return kNetPrefix + std::to_string(subnet_) + "." + std::to_string(host + 1);
}

std::vector<std::string> NetNamespaces::exec(int host) const { return {kIp, "netns", "exec", name(host)}; }

bool NetNamespaces::cable_out(int host) {
  std::string e;
  return ip({"-n", hub_, "link", "set", "p" + std::to_string(host), "down"}, e);
}

bool NetNamespaces::cable_in(int host) {
  std::string e;
  return ip({"-n", hub_, "link", "set", "p" + std::to_string(host), "up"}, e);
}

}  // namespace servoflow::test
