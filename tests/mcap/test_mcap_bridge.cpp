// servoflow bridge, seen by Foxglove's own WebSocket client (@foxglove/ws-protocol in Node.js,
// foxglove_client.cjs): a realtime motor_pid run (DDS domain 220) recorded to CSV, the bridge on
// the same domain, the client subscribing to two topics; every message it decodes is a sample of
// the run's recording, with the same stamp, sequence number and values. The runs' drivers take a
// 5 s freshness bound: on a loaded CI machine a stalled loop would otherwise end the run early
// (docs/safety.md), and what is tested here is the bridge, not the loop.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <regex>

#include "mcap_test_util.hpp"
#include "servoflow/recording.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using namespace servoflow::test;

namespace {

YAML::Node run_client(const std::string& url, int count, const std::vector<std::string>& topics, std::string& err) {
  std::string cmd = std::string("NODE_PATH='") + SERVOFLOW_MCAP_NODE_PATH + "' '" + SERVOFLOW_NODE + "' '" +
                    SERVOFLOW_FOXGLOVE_CLIENT + "' " + url + " " + std::to_string(count);
  for (const auto& t : topics) cmd += " " + t;
  std::FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("popen failed: " + cmd);
  std::string out;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  if (::pclose(p) != 0) {
    err = out.substr(0, 2000);
    return {};
  }
  return YAML::Load(out);
}

// A WebSocket client that subscribes to every channel and then never reads: its socket's
// receive buffer is 4 KiB, so what the bridge sends it piles up in the bridge's queue for it.
class StalledClient {
 public:
  explicit StalledClient(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int small = 4096;
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect failed");
    send_all("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
             "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
             "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n");
    std::string head;
    char c;
    while (head.find("\r\n\r\n") == std::string::npos && ::read(fd_, &c, 1) == 1) head += c;
    if (head.rfind("HTTP/1.1 101", 0) != 0) throw std::runtime_error("handshake refused: " + head);
    std::string sub = "{\"op\":\"subscribe\",\"subscriptions\":[";
    for (int i = 1; i <= 6; ++i) sub += (i > 1 ? "," : "") + std::string("{\"id\":") + std::to_string(i) + ",\"channelId\":" + std::to_string(i) + "}";
    send_text(sub + "]}");
  }
  ~StalledClient() { ::close(fd_); }

 private:
  void send_all(const std::string& s) {
    if (::write(fd_, s.data(), s.size()) != static_cast<ssize_t>(s.size())) throw std::runtime_error("write failed");
  }
  void send_text(const std::string& text) {  // one masked text frame (RFC 6455: clients mask)
    std::string f;
    f += static_cast<char>(0x81);
    f += static_cast<char>(0x80 | 126);
    f += static_cast<char>(text.size() >> 8);
    f += static_cast<char>(text.size() & 0xff);
    const char mask[4] = {0x12, 0x34, 0x56, 0x78};
    f.append(mask, 4);
    for (std::size_t i = 0; i < text.size(); ++i) f += static_cast<char>(text[i] ^ mask[i % 4]);
    send_all(f);
  }
  int fd_ = -1;
};

TEST(FoxgloveBridge, ForwardsTheRunsSamplesToFoxglovesClient) {
  const std::string dir = output_dir("bridge_run");
  Child run({"run", SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml", "--mode", "realtime", "--duration", "8",
             "--domain", "220", "--no-progress", "--record", dir, "--set", "driver.max_age=5s"});
  ASSERT_TRUE(run.wait_for("t = 0 at monotonic")) << run.err();
  Child bridge({"bridge", "--domain", "220", "--port", "0"});
  ASSERT_TRUE(bridge.wait_for("(Ctrl-C to stop)")) << bridge.err();
  std::smatch m;
  const std::string banner = bridge.err();
  ASSERT_TRUE(std::regex_search(banner, m, std::regex("ws://127\\.0\\.0\\.1:([0-9]+)"))) << banner;
  std::string err;
  const YAML::Node out = run_client("ws://127.0.0.1:" + m[1].str(), 300, {"/motor/reference", "/motor/voltage"}, err);
  ASSERT_TRUE(out.IsMap()) << err << "\nbridge:\n" << bridge.err();
  bridge.signal(SIGINT);
  EXPECT_EQ(bridge.wait(), 0) << bridge.err();
  ASSERT_EQ(run.wait(), 0) << run.err();

  EXPECT_EQ(out["serverInfo"]["name"].as<std::string>(), "servoflow bridge, DDS domain 220");
  std::map<std::string, std::string> schema;
  for (const auto& c : out["channels"]) {
    EXPECT_EQ(c["encoding"].as<std::string>(), "cdr");
    EXPECT_EQ(c["schemaEncoding"].as<std::string>(), "ros2msg");
    schema[c["topic"].as<std::string>()] = c["schemaName"].as<std::string>();
  }
  EXPECT_EQ(schema.size(), 6u) << "every topic of motor_pid advertised";
  EXPECT_EQ(schema["/motor/voltage"], "servoflow_msgs/msg/ActuatorCommand");

  std::map<std::string, TopicRecording> rec;
  std::map<std::string, std::map<std::int64_t, std::size_t>> row_at;
  for (const char* t : {"/motor/reference", "/motor/voltage"}) {
    rec.emplace(t, read_topic(dir, t));
    for (std::size_t i = 0; i < rec.at(t).rows(); ++i) row_at[t][rec.at(t).t_ns[i]] = i;
  }
  std::map<std::string, int> checked;
  for (const auto& msg : out["messages"]) {
    const std::string topic = msg["topic"].as<std::string>();
    const YAML::Node v = msg["value"];
    const std::int64_t stamp = v["header"]["stamp"]["sec"].as<std::int64_t>() * 1000000000 +
                               v["header"]["stamp"]["nanosec"].as<std::int64_t>();
    SCOPED_TRACE(topic + " at " + std::to_string(stamp));
    EXPECT_EQ(u64(msg["timestamp"]), static_cast<std::uint64_t>(stamp));
    auto it = row_at[topic].find(stamp);
    ASSERT_NE(it, row_at[topic].end()) << "no recorded sample with this stamp";
    ASSERT_EQ(rec.at(topic).seq.size(), rec.at(topic).rows());
    EXPECT_EQ(u64(v["seq"]), rec.at(topic).seq[it->second]) << "the sample's sequence number as recorded";
    const MessageType type = topic == "/motor/voltage" ? MessageType::actuator_command : MessageType::joint_state;
    const std::vector<double> values = flatten(type, v);
    const TopicRecording& r = rec.at(topic);
    ASSERT_EQ(values.size(), r.values.size());
    for (std::size_t f = 0; f < values.size(); ++f) EXPECT_TRUE(same(values[f], r.values[f][it->second])) << r.fields[f];
    ++checked[topic];
  }
  EXPECT_EQ(checked["/motor/reference"], 300);
  EXPECT_EQ(checked["/motor/voltage"], 300);
}

// A client that stops reading loses messages (its queue is bounded at --queue-mb) while another
// client on the same bridge still gets its samples.
TEST(FoxgloveBridge, AStalledClientLosesMessagesAndSlowsNobody) {
  Child run({"run", SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml", "--mode", "realtime", "--duration", "8",
             "--domain", "220", "--no-progress", "--set", "driver.max_age=5s"});
  ASSERT_TRUE(run.wait_for("t = 0 at monotonic")) << run.err();
  Child bridge({"bridge", "--domain", "220", "--port", "0", "--queue-mb", "0.25"});
  ASSERT_TRUE(bridge.wait_for("channel 6:")) << bridge.err();
  std::smatch m;
  const std::string banner = bridge.err();
  ASSERT_TRUE(std::regex_search(banner, m, std::regex("ws://127\\.0\\.0\\.1:([0-9]+)"))) << banner;
  const int port = std::stoi(m[1].str());
  StalledClient stalled(port);
  std::string err;
  // 30000 samples of the 10 kHz plant state (3 s): meanwhile ~10 MB are meant for the stalled
  // client (all six topics, ~3.5 MB/s); loopback TCP absorbs ~3.4 MB of it (measured), its queue
  // 0.25 MB, and the rest is dropped.
  const YAML::Node out = run_client("ws://127.0.0.1:" + m[1].str(), 30000, {"/motor/plant_state"}, err);
  ASSERT_TRUE(out.IsMap()) << err << "\nbridge:\n" << bridge.err();
  EXPECT_EQ(out["received"]["/motor/plant_state"].as<int>(), 30000);
  bridge.signal(SIGINT);
  EXPECT_EQ(bridge.wait(), 0) << bridge.err();
  run.signal(SIGINT);
  EXPECT_EQ(run.wait(), 0) << run.err();
  // Two clients left: the Foxglove one dropped nothing, the stalled one lost messages.
  const std::string log = bridge.err();
  const std::regex left("messages sent, ([0-9]+) dropped");
  std::vector<unsigned long long> dropped;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), left); it != std::sregex_iterator(); ++it)
    dropped.push_back(std::stoull((*it)[1].str()));
  ASSERT_EQ(dropped.size(), 2u) << log;
  EXPECT_EQ(dropped[0], 0u) << log;
  EXPECT_GT(dropped[1], 0u) << log;
}

TEST(FoxgloveBridge, RefusesABadPortOrAddress) {
  Child port({"bridge", "--port", "70000"});
  EXPECT_EQ(port.wait(), 2) << port.err();
  Child bind({"bridge", "--domain", "220", "--bind", "not-an-address", "--port", "0"});
  EXPECT_EQ(bind.wait(), 2) << bind.err();
  EXPECT_NE(bind.err().find("--bind not-an-address: not an IP address"), std::string::npos) << bind.err();
}

}  // namespace
