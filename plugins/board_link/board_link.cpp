#include "board_link.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>

namespace servoflow::board {
namespace {

std::mutex g_mutex;
std::map<std::string, std::weak_ptr<BoardLink>>& registry() {
  static std::map<std::string, std::weak_ptr<BoardLink>> r;
  return r;
}

// Symlinks (/dev/serial/by-id/...) and the target they name are one board.
std::string key_of(const std::string& device) {
  std::error_code ec;
  auto p = std::filesystem::weakly_canonical(device, ec);
  return ec ? device : p.string();
}

}  // namespace

std::shared_ptr<BoardLink> acquire_board_link(const std::string& device, int baud) {
  std::lock_guard<std::mutex> lock(g_mutex);
  const std::string key = key_of(device);
  auto& slot = registry()[key];
  if (auto link = slot.lock()) {
    if (link->baud() != baud)
      throw std::invalid_argument("board " + device + " is already used at " + std::to_string(link->baud()) +
                                  " baud by another block of this process; both must use the same baud");
    return link;
  }
  auto link = std::make_shared<BoardLink>(device, baud);
  slot = link;
  return link;
}

void BoardLink::set_driver(const DriverPart& part) {
  if (!driver_.node.empty() && driver_.node != part.node)
    throw std::invalid_argument("board " + device() + " already has a driver (node '" + driver_.node +
                                "'); one driver per board");
  if (!estimator_.node.empty() && estimator_.channels != part.channels)
    throw std::invalid_argument("board " + device() + ": driver has " + std::to_string(part.channels) +
                                " channels but estimator '" + estimator_.node + "' has " +
                                std::to_string(estimator_.channels) + "; they must agree");
  driver_ = part;
}

void BoardLink::set_estimator(const EstimatorPart& part) {
  if (!estimator_.node.empty() && estimator_.node != part.node)
    throw std::invalid_argument("board " + device() + " already has an estimator (node '" + estimator_.node +
                                "'); one estimator per board");
  if (!driver_.node.empty() && driver_.channels != part.channels)
    throw std::invalid_argument("board " + device() + ": estimator has " + std::to_string(part.channels) +
                                " channels but driver '" + driver_.node + "' has " + std::to_string(driver_.channels) +
                                "; they must agree");
  estimator_ = part;
}

void BoardLink::clear_driver(const std::string& node) {
  if (driver_.node == node) driver_ = DriverPart{};
}
void BoardLink::clear_estimator(const std::string& node) {
  if (estimator_.node == node) estimator_ = EstimatorPart{};
}

ConfigMsg BoardLink::merged_config() const {
  ConfigMsg c;
  const bool est = !estimator_.node.empty();
  c.channels = static_cast<std::uint8_t>(est ? estimator_.channels : driver_.channels);
  c.watchdog_ms = static_cast<std::uint16_t>(has_driver() ? std::lround(driver_.watchdog_s * 1000) : 100);
  c.feedback_hz = static_cast<std::uint16_t>(est ? std::lround(estimator_.feedback_hz) : 1000);
  if (est) {
    c.load_cells = static_cast<std::uint8_t>(estimator_.load_cells);
    c.overload = static_cast<float>(estimator_.overload);
    for (int i = 0; i < estimator_.load_cells; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      c.load_cell_offset[k] = k < estimator_.load_cell_offset.size()
                                  ? static_cast<std::int32_t>(std::lround(estimator_.load_cell_offset[k])) : 0;
      c.load_cell_scale[k] = k < estimator_.load_cell_scale.size() ? static_cast<float>(estimator_.load_cell_scale[k]) : 1.0f;
    }
  }
  return c;
}

void BoardLink::activate(double connect_timeout_s) {
  if (active_++ > 0) return;
  warnings_.clear();
  consumed_us_ = 0;
  try {
    client_.open();
    client_.configure(merged_config(), connect_timeout_s);
    check_ack();
  } catch (...) {
    active_ = 0;
    client_.close();
    throw;
  }
}

// The board's own account of itself against what the graph assumes, before anything moves.
void BoardLink::check_ack() {
  const ConfigAckMsg& a = client_.ack();
  const std::string refused = "; refused before any COMMAND was sent";
  const std::string who_drives = driver_.node.empty() ? "estimator '" + estimator_.node + "'" : "driver '" + driver_.node + "'";
  const int graph_channels = driver_.node.empty() ? estimator_.channels : driver_.channels;
  const int expected = driver_.board_channels > 0 ? driver_.board_channels : graph_channels;
  if (!driver_.node.empty() && a.board_channels != expected)
    throw std::runtime_error("board " + device() + " has " + std::to_string(a.board_channels) + " channels, " + who_drives +
                             (driver_.board_channels > 0 ? " expects a board with " + std::to_string(expected)
                                                         : " drives " + std::to_string(graph_channels)) +
                             " (set the driver's board_channels to use the first channels of a larger board)" + refused);
  if (!estimator_.node.empty() && estimator_.counts_per_rev > 0) {
    if (a.version < 2) {
      warnings_.push_back("board " + device() + " speaks protocol " + std::to_string(a.version) +
                          ": it does not report its encoder resolution, so counts_per_rev " +
                          std::to_string(estimator_.counts_per_rev) + " of estimator '" + estimator_.node +
                          "' is not checked");
    } else {
      for (int i = 0; i < estimator_.channels && i < a.board_channels; ++i) {
        const std::uint32_t board = a.counts_per_rev[static_cast<std::size_t>(i)];
        if (board == 0 || board == static_cast<std::uint32_t>(estimator_.counts_per_rev)) continue;
        char ratio[32];
        std::snprintf(ratio, sizeof ratio, "%.3g", static_cast<double>(estimator_.counts_per_rev) / board);
        throw std::runtime_error("board " + device() + " channel " + std::to_string(i) + " counts " + std::to_string(board) +
                                 " per revolution, estimator '" + estimator_.node + "' assumes counts_per_rev " +
                                 std::to_string(estimator_.counts_per_rev) + " (every angle would be off by a factor " +
                                 ratio + ")" + refused);
      }
    }
  }
  if (!driver_.node.empty()) {
    const long asked = std::lround(driver_.watchdog_s * 1000);
    if (a.watchdog_ms > asked)
      throw std::runtime_error("board " + device() + " applied a watchdog of " + std::to_string(a.watchdog_ms) +
                               " ms, longer than the " + std::to_string(asked) + " ms driver '" + driver_.node +
                               "' asked for (a board may only shorten it)" + refused);
    if (a.watchdog_ms < asked)
      warnings_.push_back("board " + device() + " shortened the watchdog from " + std::to_string(asked) + " ms to " +
                          std::to_string(a.watchdog_ms) + " ms: a host tick later than that stops the motors");
  }
}

void BoardLink::deactivate() {
  if (active_ == 0 || --active_ > 0) return;
  client_.poll(BoardClient::monotonic_ns());  // pushes out a pending zero command
  client_.close();
}

void describe_last_received(BoardClient& c, std::int64_t now_ns, char* out, std::size_t size) {
  if (!c.has_feedback()) {
    std::snprintf(out, size, "no FEEDBACK received since the CONFIG_ACK; rx %llu bytes, %llu frames, %llu CRC errors",
                  static_cast<unsigned long long>(c.rx_stats().bytes_in),
                  static_cast<unsigned long long>(c.rx_stats().frames),
                  static_cast<unsigned long long>(c.rx_stats().crc_errors));
    return;
  }
  const FeedbackMsg& f = c.feedback();
  std::snprintf(out, size,
                "last FEEDBACK (#%llu, counter %u) at board time %.6f s, command seq %u of %u sent, status 0x%04x, "
                "sampled %.3f s ago by the board's clock, read %.3f s ago; rx %llu frames, %llu CRC errors, %llu "
                "discarded bytes",
                static_cast<unsigned long long>(c.stats().feedback), f.counter, f.time_us * 1e-6, f.last_command_seq,
                c.last_command_seq(), f.status, c.feedback_age_ns(now_ns) * 1e-9, (now_ns - c.feedback_ns()) * 1e-9,
                static_cast<unsigned long long>(c.rx_stats().frames),
                static_cast<unsigned long long>(c.rx_stats().crc_errors),
                static_cast<unsigned long long>(c.rx_stats().discarded_bytes));
}

}  // namespace servoflow::board
