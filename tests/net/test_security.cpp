// DDS Security on motor_pid (loopback, domains 229-231): a secured split graph records what an
// unsecured one does; a participant without credentials sees no topic and gets no sample; the
// observer identity reads but may not write; tampered permissions and an expired certificate
// are refused at start by name; a packet capture shows no topic name or payload in clear.

#include <fastrtps/config.h>
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "netns.hpp"
#include "security.hpp"
#include "servoflow/runner.hpp"
#include "test_util.hpp"
#include "transport.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::slurp;

namespace {

const std::string kMotorPid = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("servoflow_sec_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path init_credentials(const fs::path& d) {
  fs::path sec = d / "sec";
  Child init({"security", "init", sec.string(), "--graph", kMotorPid}, (d / "init.txt").string());
  EXPECT_EQ(init.wait(), 0) << init.err();
  return sec;
}

TEST(Security, InitWritesPermissionsComputedFromTheGraph) {
  fs::path d = temp_dir("init");
  fs::path sec = init_credentials(d);
  for (const char* id : {"control", "rig", "all", "observer"}) {
    EXPECT_TRUE(fs::exists(sec / id / "cert.pem")) << id;
    EXPECT_TRUE(fs::exists(sec / id / "permissions.p7s")) << id;
  }
  EXPECT_EQ(fs::status(sec / "ca.key.pem").permissions() & fs::perms::others_read, fs::perms::none);
  const std::string rig = slurp(sec / "rig" / "permissions.xml");
  auto between = [](const std::string& s, const std::string& a, const std::string& b) {
    auto i = s.find(a);
    return i == std::string::npos ? std::string() : s.substr(i, s.find(b, i) - i);
  };
  const std::string pub = between(rig, "<publish>", "</publish>"), sub = between(rig, "<subscribe>", "</subscribe>");
  for (const char* t : {"sf/motor/voltage", "sf/motor/plant_state", "sf/motor/sensors", "sf/motor/estimate", "sf_sync/motor_pid"})
    EXPECT_NE(pub.find(std::string("<topic>") + t + "</topic>"), std::string::npos) << t << "\n" << rig;
  EXPECT_EQ(pub.find("sf/motor/command"), std::string::npos) << "the rig does not write the command";
  EXPECT_NE(sub.find("<topic>sf/motor/command</topic>"), std::string::npos) << rig;
  EXPECT_EQ(sub.find("sf/motor/reference"), std::string::npos) << "nor read the reference";
  const std::string obs = slurp(sec / "observer" / "permissions.xml");
  EXPECT_EQ(obs.find("<publish>"), std::string::npos) << obs;
  EXPECT_NE(obs.find("<subscribe><topics>"), std::string::npos) << obs;
  EXPECT_NO_THROW(servoflow::check_credentials(sec.string(), "rig"));
}

TEST(Security, SecuredSplitGraphRecordsTheSameAsUnsecured) {
  fs::path d = temp_dir("same");
  fs::path sec = init_credentials(d);
  const std::string domain = "229";
  {
    Child one({"run", kMotorPid, "--domain", domain, "--no-progress", "--duration", "3", "--record", (d / "one").string()});
    ASSERT_EQ(one.wait(), 0) << one.err();
  }
  Child rig({"run", kMotorPid, "--process", "rig", "--domain", domain, "--no-progress", "--duration", "3", "--security",
             sec.string(), "--record", (d / "rig").string()});
  Child ctl({"run", kMotorPid, "--process", "control", "--domain", domain, "--no-progress", "--duration", "3", "--security",
             sec.string(), "--record", (d / "control").string()});
  ASSERT_EQ(ctl.wait(), 0) << "control:\n" << ctl.err() << "\nrig:\n" << rig.err();
  ASSERT_EQ(rig.wait(), 0) << rig.err();
  int compared = 0;
  for (const char* proc : {"rig", "control"})
    for (const auto& e : fs::directory_iterator(d / proc)) {
      if (e.path().extension() != ".csv") continue;
      EXPECT_EQ(slurp(e.path()), slurp(d / "one" / e.path().filename())) << proc << "/" << e.path().filename();
      ++compared;
    }
  EXPECT_EQ(compared, 6);
}

// While a secured graph runs: an unsecured `servoflow topics` lists nothing and an unsecured
// reader of /motor/command matches no writer and gets no sample; the observer identity echoes
// it; the observer's writer of /motor/command is refused.
TEST(Security, WithoutCredentialsNothingIsSeenAndTheObserverOnlyReads) {
  fs::path d = temp_dir("eaves");
  fs::path sec = init_credentials(d);
  const std::string domain = "230";
  Child run({"run", kMotorPid, "--domain", domain, "--mode", "realtime", "--duration", "60", "--security", sec.string()});
  ASSERT_TRUE(run.wait_for("running 'motor_pid'")) << run.err();
  servoflow::Transport plain(230, "eavesdropper");
  servoflow::QosSpec q;
  auto reader = plain.make_reader("/motor/command", servoflow::MessageType::actuator_command, q);
  {
    Child topics({"topics", "--domain", domain}, (d / "plain.txt").string());
    ASSERT_EQ(topics.wait(), 0) << topics.err();
  }
  {
    Child echo({"echo", "/motor/command", "--domain", domain, "-n", "5", "--json", "--security", sec.string()},
               (d / "echo.txt").string());
    ASSERT_EQ(echo.wait(), 0) << echo.err();
  }
  servoflow::NetworkConfig observer;
  observer.security_dir = sec.string();
  observer.identity = "observer";
  servoflow::Transport obs(230, "servoflow/monitor/intruder", false, observer);
  std::string refused;
  try {
    obs.make_writer("/motor/command", servoflow::MessageType::actuator_command, q, "intruder", "V");
  } catch (const std::exception& e) {
    refused = e.what();
  }
  run.signal(SIGINT);
  EXPECT_EQ(run.wait(), 0) << run.err();
  // It lists at most its own process's reader: no participant or writer of the secured graph.
  EXPECT_EQ(slurp(d / "plain.txt").find("servoflow/motor_pid"), std::string::npos) << slurp(d / "plain.txt");
  EXPECT_EQ(slurp(d / "plain.txt").find("/motor/estimate"), std::string::npos) << slurp(d / "plain.txt");
  std::string echoed = slurp(d / "echo.txt");
  EXPECT_EQ(std::count(echoed.begin(), echoed.end(), '\n'), 5) << echoed;
  EXPECT_NE(echoed.find("\"source\":\"pid\""), std::string::npos) << echoed;
  servoflow::Slot<servoflow::ActuatorCommand> s;
  EXPECT_FALSE(reader->take_next(s)) << "an unauthenticated reader got a sample";
  EXPECT_EQ(reader->matched_writers(), 0);
  EXPECT_NE(refused.find("cannot create a writer for sf/motor/command"), std::string::npos) << refused;
}

TEST(Security, TamperedPermissionsAreRefusedAtStart) {
  fs::path d = temp_dir("tamper");
  fs::path sec = init_credentials(d);
  // Give the rig the right to write the command: edit the signed text, keep the signature.
  std::string p7s = slurp(sec / "rig" / "permissions.p7s");
  auto at = p7s.find("<topic>sf/motor/voltage</topic>");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, 31, "<topic>sf/motor/command</topic>");
  std::ofstream(sec / "rig" / "permissions.p7s", std::ios::trunc) << p7s;
  Child rig({"run", kMotorPid, "--process", "rig", "--domain", "231", "--no-progress", "--security", sec.string()});
  EXPECT_EQ(rig.wait(), 1);
  EXPECT_NE(rig.err().find("the signature of the permissions of 'rig'"), std::string::npos) << rig.err();
  EXPECT_NE(rig.err().find("was changed after it was signed"), std::string::npos) << rig.err();
}

// Fast DDS 2.9 aborts a secured client of a discovery server; servoflow refuses the pair at start
// with the reason (exit 1), for the graph runner and the monitors alike, instead of a SIGABRT.
TEST(Security, WithADiscoveryServerIsRefusedWithTheReasonOnFastDds29) {
#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR < 10
  fs::path d = temp_dir("discovery");
  fs::path sec = init_credentials(d);
  Child rig({"run", kMotorPid, "--process", "rig", "--domain", "231", "--no-progress", "--security", sec.string(),
             "--discovery-server", "127.0.0.1:11811"});
  EXPECT_EQ(rig.wait(), 1) << rig.err();
  EXPECT_NE(rig.err().find("DDS Security together with a discovery server needs Fast DDS 2.10"), std::string::npos)
      << rig.err();
  Child topics({"topics", "--domain", "231", "--security", sec.string(), "--discovery-server", "127.0.0.1:11811"});
  EXPECT_EQ(topics.wait(), 1) << topics.err();
  EXPECT_NE(topics.err().find("needs Fast DDS 2.10"), std::string::npos) << topics.err();
#else
  GTEST_SKIP() << "Fast DDS " FASTRTPS_VERSION_STR " may support it: make this a netns test of the pair";
#endif
}

TEST(Security, ExpiredCertificateIsRefusedAtStart) {
  fs::path d = temp_dir("expired");
  fs::path sec = init_credentials(d);
  // The rig again, by the same CA, valid from 10 days ago until yesterday.
  servoflow::write_credentials(sec.string(), "motor_pid", {{"rig", {"sf/motor/voltage"}, {"sf/motor/command"}}},
                               -10 * 86400, -86400);
  Child rig({"run", kMotorPid, "--process", "rig", "--domain", "231", "--no-progress", "--security", sec.string()});
  EXPECT_EQ(rig.wait(), 1);
  EXPECT_NE(rig.err().find("the certificate of 'rig'"), std::string::npos) << rig.err();
  EXPECT_NE(rig.err().find("expired on"), std::string::npos) << rig.err();
  Child unknown({"run", kMotorPid, "--process", "rig", "--domain", "231", "--security", (d / "nowhere").string()});
  EXPECT_EQ(unknown.wait(), 1);
  EXPECT_NE(unknown.err().find("is not a folder"), std::string::npos) << unknown.err();
}

// tcpdump on loopback, filtered to domain 231's ports: the unsecured run shows its topic and type
// names in clear (so the check can fail); the secured one shows no type name, and topic names
// only inside the permission documents, which the authentication handshake carries signed but
// not encrypted (DDS Security's builtin PKI-DH: the peer checks them before any key exchange).
TEST(Security, CaptureShowsNoTopicNameOrTypeInClear) {
  if (servoflow::test::run_command({"/usr/bin/tcpdump", "--version"}) != 0) GTEST_SKIP() << "tcpdump not installed";
  fs::path d = temp_dir("capture");
  fs::path sec = init_credentials(d);
  // Domain 231: ports 7400 + 250 * 231 = 65150 and up.
  auto capture = [&](const std::string& name, const std::vector<std::string>& extra) {
    fs::path pcap = d / (name + ".pcap");
    Child dump(Child::Program{"/usr/bin/tcpdump"},
               {"-i", "lo", "-U", "-w", pcap.string(), "udp", "portrange", "65150-65535"});
    EXPECT_TRUE(dump.wait_for("listening on")) << dump.err();
    std::vector<std::string> args{"run", kMotorPid, "--process", "rig", "--domain", "231", "--duration", "1", "--no-progress"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<std::string> cargs = args;
    cargs[3] = "control";
    Child rig(args), ctl(cargs);
    EXPECT_EQ(ctl.wait(), 0) << ctl.err();
    EXPECT_EQ(rig.wait(), 0) << rig.err();
    dump.signal(SIGINT);
    dump.wait();
    return slurp(pcap);
  };
  std::string clear = capture("clear", {});
  std::string secured = capture("secured", {"--security", sec.string()});
  auto outside_grants = [](const std::string& cap, const std::string& text) {
    int n = 0;
    for (auto at = cap.find(text); at != std::string::npos; at = cap.find(text, at + 1))
      n += at < 7 || cap.compare(at - 7, 7, "<topic>") != 0;
    return n;
  };
  EXPECT_GT(outside_grants(clear, "sf/motor/command"), 0) << "the unsecured capture has the topic name";
  EXPECT_NE(clear.find("servoflow::msg::ActuatorCommand"), std::string::npos) << "and the type name";
  EXPECT_GT(secured.size(), 10000u) << "the secured run sent something";
  for (const char* text : {"sf/motor", "sf_sync"})
    EXPECT_EQ(outside_grants(secured, text), 0) << text << " in clear outside a permissions document";
  for (const char* text : {"servoflow::msg", "JointState", "ActuatorCommand"})
    EXPECT_EQ(secured.find(text), std::string::npos) << text << " in clear in the secured capture";
}

}  // namespace
