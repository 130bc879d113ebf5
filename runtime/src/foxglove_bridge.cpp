// servoflow bridge: the Foxglove WebSocket protocol (foxglove.websocket.v1) over the live DDS
// topics of a domain, so Foxglove or Lichtblick shows a running graph. Every servoflow topic
// with a writer is advertised as a channel (CDR, the ros2msg schema of recording.md); a topic is
// read only while a client subscribes to it, with the monitors' best-effort observer QoS.
//
// Threads: asio runs the WebSocket side (handshakes, client requests); the calling thread reads
// DDS and sends. A client's queue is websocketpp's send buffer, bounded in bytes: a message that
// finds it over the limit is dropped for that client and counted, so a slow client never holds
// up the others, the bridge, or (it is an observer in another process) the graph.

#include <unistd.h>

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "monitor_internal.hpp"
#include "ros2_cdr.hpp"
#include "servoflow/monitor.hpp"
#include "servoflow/runner.hpp"
#include "transport.hpp"

namespace servoflow {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using Clock = std::chrono::steady_clock;
constexpr const char* kSubprotocol = "foxglove.websocket.v1";

struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  MessageType type = MessageType::joint_state;
  int subscribers = 0;                   // guarded by Bridge::mutex_
  std::unique_ptr<TopicReader> reader;   // the DDS thread's
  std::unique_ptr<SlotBase> slot;
  std::unique_ptr<Ros2Encoder> encoder;
  std::vector<std::string> names;
  ByteBuffer frame;
  std::uint64_t forwarded = 0;
};

struct Client {
  std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
  std::uint64_t sent = 0, dropped = 0;
  std::string name;
};

std::string advertise_json(const std::vector<const Channel*>& channels) {
  std::string j = "{\"op\":\"advertise\",\"channels\":[";
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = *channels[i];
    j += (i ? ",{" : "{");
    j += "\"id\":" + std::to_string(c.id) + ",\"topic\":";
    monitor::json_string(j, c.topic);
    j += ",\"encoding\":\"cdr\",\"schemaName\":";
    monitor::json_string(j, ros2_type_name(c.type));
    j += ",\"schemaEncoding\":\"ros2msg\",\"schema\":";
    monitor::json_string(j, ros2msg_definition(c.type));
    j += "}";
  }
  return j + "]}";
}

void print_client(const Client& c, const char* event) {
  std::fprintf(stderr, "client %s %s: %llu messages sent, %llu dropped (its queue was full)\n", c.name.c_str(), event,
               static_cast<unsigned long long>(c.sent), static_cast<unsigned long long>(c.dropped));
}

std::string status_json(int level, const std::string& message) {
  std::string j = "{\"op\":\"status\",\"level\":" + std::to_string(level) + ",\"message\":";
  monitor::json_string(j, message);
  return j + "}";
}

class Bridge {
 public:
  explicit Bridge(const BridgeOptions& opt)
      : opt_(opt), transport_(opt.domain, "servoflow/monitor/bridge", true, monitor::observer_network(opt)) {}

  int run();

 private:
  // WebSocket side (asio thread).
  bool validate(Handle h);
  void on_open(Handle h);
  void on_close(Handle h);
  void on_message(Handle h, WsServer::message_ptr m);
  void handle_request(Handle h, const YAML::Node& req);
  void send_text(Handle h, const std::string& text);
  // DDS side (calling thread).
  void rescan();
  void update_readers();
  bool forward(Channel& c);

  BridgeOptions opt_;
  Transport transport_;
  WsServer ws_;
  std::mutex mutex_;  // channels_ (the list and subscribers), clients_
  std::vector<std::unique_ptr<Channel>> channels_;
  std::map<Handle, Client, std::owner_less<Handle>> clients_;
};

bool Bridge::validate(Handle h) {
  WsServer::connection_ptr con = ws_.get_con_from_hdl(h);
  for (const auto& p : con->get_requested_subprotocols())
    if (p == kSubprotocol) {
      con->select_subprotocol(kSubprotocol);
      return true;
    }
  con->set_status(websocketpp::http::status_code::bad_request);
  con->set_body(std::string("servoflow bridge speaks the ") + kSubprotocol + " subprotocol only\n");
  return false;
}

void Bridge::send_text(Handle h, const std::string& text) {
  websocketpp::lib::error_code ec;
  ws_.send(h, text, websocketpp::frame::opcode::text, ec);
}

void Bridge::on_open(Handle h) {
  WsServer::connection_ptr con = ws_.get_con_from_hdl(h);
  std::string info = "{\"op\":\"serverInfo\",\"name\":";
  monitor::json_string(info, "servoflow bridge, DDS domain " + std::to_string(opt_.domain));
  info += ",\"capabilities\":[],\"supportedEncodings\":[],\"metadata\":{},\"sessionId\":\"" +
          std::to_string(getpid()) + "\"}";
  send_text(h, info);
  std::vector<const Channel*> all;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clients_[h].name = con->get_remote_endpoint();
    for (const auto& c : channels_) all.push_back(c.get());
    if (!all.empty()) send_text(h, advertise_json(all));  // under the lock: the list may grow meanwhile
  }
  std::fprintf(stderr, "client %s connected\n", con->get_remote_endpoint().c_str());
}

void Bridge::on_close(Handle h) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = clients_.find(h);
  if (it == clients_.end()) return;
  for (const auto& [sub, ch] : it->second.subscriptions) channels_[ch - 1]->subscribers -= 1;
  print_client(it->second, "left");
  clients_.erase(it);
}

void Bridge::on_message(Handle h, WsServer::message_ptr m) {
  if (m->get_opcode() != websocketpp::frame::opcode::text) {
    send_text(h, status_json(2, "this bridge accepts no binary client messages (no clientPublish)"));
    return;
  }
  try {
    handle_request(h, YAML::Load(m->get_payload()));
  } catch (const std::exception& e) {
    send_text(h, status_json(2, std::string("bad request: ") + e.what()));
  }
}

void Bridge::handle_request(Handle h, const YAML::Node& req) {
  const std::string op = req["op"].as<std::string>("");
  std::lock_guard<std::mutex> lock(mutex_);
  Client& client = clients_[h];
  if (op == "subscribe") {
    for (const auto& s : req["subscriptions"]) {
      const auto sub = s["id"].as<std::uint32_t>(), ch = s["channelId"].as<std::uint32_t>();
      if (ch == 0 || ch > channels_.size()) {
        send_text(h, status_json(2, "no channel " + std::to_string(ch)));
      } else if (client.subscriptions.emplace(sub, ch).second) {
        channels_[ch - 1]->subscribers += 1;
      }
    }
  } else if (op == "unsubscribe") {
    for (const auto& s : req["subscriptionIds"]) {
      auto it = client.subscriptions.find(s.as<std::uint32_t>());
      if (it == client.subscriptions.end()) continue;
      channels_[it->second - 1]->subscribers -= 1;
      client.subscriptions.erase(it);
    }
  } else {
    send_text(h, status_json(1, "operation '" + op + "' is not supported by this bridge"));
  }
}

// New servoflow topics with a writer become channels, advertised to every client.
void Bridge::rescan() {
  std::set<std::string> known;
  std::vector<std::unique_ptr<Channel>> found;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& c : channels_) known.insert(c->topic);
  }
  for (const auto& e : transport_.discovered()) {
    const std::string topic = Transport::graph_topic_name(e.topic);
    MessageType type;
    if (!e.writer || topic.empty() || known.count(topic) || !Transport::message_type_of(e.type, type)) continue;
    known.insert(topic);
    auto c = std::make_unique<Channel>();
    c->topic = topic;
    c->type = type;
    found.push_back(std::move(c));
  }
  if (found.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const Channel*> fresh;
  for (auto& c : found) {
    c->id = static_cast<std::uint32_t>(channels_.size() + 1);
    fresh.push_back(c.get());
    std::fprintf(stderr, "channel %u: %s (%s)\n", c->id, c->topic.c_str(), ros2_type_name(c->type));
    channels_.push_back(std::move(c));
  }
  const std::string adv = advertise_json(fresh);
  for (const auto& [h, client] : clients_) send_text(h, adv);
}

// A reader exists exactly while a channel has subscribers.
void Bridge::update_readers() {
  std::vector<Channel*> open, close;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& c : channels_) {
      if (c->subscribers > 0 && !c->reader) open.push_back(c.get());
      if (c->subscribers == 0 && c->reader) close.push_back(c.get());
    }
  }
  for (Channel* c : open) {
    c->slot = monitor::make_slot(c->type);
    c->encoder = std::make_unique<Ros2Encoder>(c->type);
    c->reader = transport_.make_reader(c->topic, c->type, monitor::observer_qos());
  }
  for (Channel* c : close) c->reader.reset();
}

// Sends what the channel's reader has (at most a batch) to every client subscribed to it.
bool Bridge::forward(Channel& c) {
  if (!c.reader) return false;
  SampleMeta meta;
  int n = 0;
  for (; n < 256 && c.reader->take_next(*c.slot, &meta); ++n) {
    int size = 0, aux = 0;
    monitor::sizes_of(c.type, *c.slot, size, aux);
    if (c.type == MessageType::joint_state && static_cast<int>(c.names.size()) != size) c.names = default_channel_names(size);
    // Message data: opcode 1, u32 subscription id, u64 timestamp (the sample's stamp), the CDR.
    c.frame.clear();
    std::uint8_t* head = c.frame.extend(13);
    head[0] = 1;
    const auto stamp = static_cast<std::uint64_t>(std::max<std::int64_t>(c.slot->stamp_ns, 0));
    std::memcpy(head + 5, &stamp, 8);
    meta.source[sizeof meta.source - 1] = '\0';
    Ros2SampleInfo info{c.slot->seq, c.slot->stamp_ns, meta.source, "", c.names.empty() ? nullptr : &c.names};
    c.encoder->encode(*c.slot, info, c.frame);
    ++c.forwarded;
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [h, client] : clients_)
      for (const auto& [sub, ch] : client.subscriptions) {
        if (ch != c.id) continue;
        websocketpp::lib::error_code ec;
        WsServer::connection_ptr con = ws_.get_con_from_hdl(h, ec);
        if (ec || con->get_buffered_amount() > opt_.client_queue_bytes) {
          ++client.dropped;
          continue;
        }
        std::memcpy(c.frame.data() + 1, &sub, 4);
        con->send(c.frame.data(), c.frame.size(), websocketpp::frame::opcode::binary);
        ++client.sent;
      }
  }
  return n > 0;
}

int Bridge::run() {
  ws_.clear_access_channels(websocketpp::log::alevel::all);
  ws_.clear_error_channels(websocketpp::log::elevel::all);
  ws_.init_asio();
  ws_.set_reuse_addr(true);
  // A fixed kernel send buffer (autotuning grows it to several MB on loopback): with the queue
  // limit it bounds what a stalled client holds, and TCP_NODELAY sends each message at once.
  ws_.set_socket_init_handler([](Handle, websocketpp::lib::asio::ip::tcp::socket& s) {
    websocketpp::lib::asio::error_code e;
    s.set_option(websocketpp::lib::asio::socket_base::send_buffer_size(256 << 10), e);
    s.set_option(websocketpp::lib::asio::ip::tcp::no_delay(true), e);
  });
  ws_.set_validate_handler([this](Handle h) { return validate(h); });
  ws_.set_open_handler([this](Handle h) { on_open(h); });
  ws_.set_close_handler([this](Handle h) { on_close(h); });
  ws_.set_fail_handler([](Handle) {});
  ws_.set_message_handler([this](Handle h, WsServer::message_ptr m) { on_message(h, m); });
  websocketpp::lib::error_code ec;
  websocketpp::lib::asio::error_code aec;
  const auto address = websocketpp::lib::asio::ip::make_address(opt_.bind, aec);
  if (aec) {
    std::fprintf(stderr, "error: --bind %s: not an IP address\n", opt_.bind.c_str());
    return kExitUsage;
  }
  ws_.listen(websocketpp::lib::asio::ip::tcp::endpoint(address, static_cast<unsigned short>(opt_.port)), ec);
  if (!ec) ws_.start_accept(ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot listen on %s:%d: %s\n", opt_.bind.c_str(), opt_.port, ec.message().c_str());
    return kExitError;
  }
  const auto local = ws_.get_local_endpoint(aec);
  std::fprintf(stderr, "bridge: ws://%s:%u (%s), DDS domain %d (Ctrl-C to stop)\n", opt_.bind.c_str(), local.port(),
               kSubprotocol, opt_.domain);
  std::thread io([this] { ws_.run(); });
  auto next_scan = Clock::now();
  while (!monitor::stop_requested()) {
    if (Clock::now() >= next_scan) {
      rescan();
      next_scan = Clock::now() + std::chrono::milliseconds(500);
    }
    update_readers();
    bool any = false;
    for (std::size_t i = 0;; ++i) {
      Channel* c = nullptr;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (i >= channels_.size()) break;
        c = channels_[i].get();
      }
      any = forward(*c) || any;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ws_.stop_listening(ec);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [h, client] : clients_) {
      print_client(client, "at stop");
      ws_.close(h, websocketpp::close::status::going_away, "bridge stopping", ec);
    }
    clients_.clear();
  }
  ws_.stop();
  io.join();
  return kExitOk;
}

}  // namespace

int bridge_topics(const BridgeOptions& opt) {
  if (opt.port < 0 || opt.port > 65535) {
    std::fprintf(stderr, "error: --port %d: expected 0..65535\n", opt.port);
    return kExitUsage;
  }
  monitor::yield_cpu_to_graph(opt.nice);
  monitor::SignalScope signals;
  Bridge bridge(opt);
  return bridge.run();
}

}  // namespace servoflow
