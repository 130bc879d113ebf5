#pragma once
// Hosts for multi-host tests on one machine: Linux network namespaces joined by one Ethernet
// bridge. Each host gets loopback and an eth0 with 10.<net>.<subnet>.<i+1>/24; the bridge lives in
// a hub namespace of its own, so no address or interface of the test appears outside the
// namespaces it made. Everything is deleted by the destructor (also after a failed assertion);
// namespaces left by a killed test run are deleted by the next one. Needs root (CAP_SYS_ADMIN).

#include <string>
#include <vector>

namespace servoflow::test {

class NetNamespaces {
 public:
  struct Options {
    int hosts = 2;
    int subnet = 0;          // third byte of the addresses: unique per test keeps captures readable
    bool multicast = true;   // false: eth0 without MULTICAST and no multicast route
  };
  // `tag` names the namespaces (a few letters, unique per test: sft-<pid>-<tag>-<i>).
  NetNamespaces(const std::string& tag, const Options& options);
  ~NetNamespaces();
  NetNamespaces(const NetNamespaces&) = delete;
  NetNamespaces& operator=(const NetNamespaces&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }  // why the namespaces could not be made
  int hosts() const { return static_cast<int>(names_.size()); }
  const std::string& name(int host) const { return names_[static_cast<std::size_t>(host)]; }
  std::string address(int host) const;  // "10.231.<subnet>.<host+1>"
  // The argv prefix that runs a program on `host`: ip netns exec NAME.
  std::vector<std::string> exec(int host) const;
  // Pulls / plugs `host`'s cable: the bridge port goes down / up, so the host keeps its address
  // and routes and sees only the carrier go (as with an unplugged cable). false on failure.
  bool cable_out(int host);
  bool cable_in(int host);

 private:
  bool setup(const Options& o);
  void teardown();
  std::string prefix_;
  std::string hub_;
  std::vector<std::string> names_;
  int subnet_ = 0;
  std::string error_;
};

// Runs argv to completion; its stdout+stderr in `output`. Returns the exit code (127: not run).
int run_command(const std::vector<std::string>& argv, std::string* output = nullptr);

}  // namespace servoflow::test
