#pragma once
// One connection to a motor-controller board, shared by the blocks of a process that use the same
// device (driver.serial_board sends COMMANDs, estimator.serial_board reads FEEDBACK).
//
// acquire_board_link(device, baud) returns the process's link for that device, creating it on
// first use; the registry holds it weakly, so it lives exactly as long as a block holds it.
// Configure time: each block claims its part of the board CONFIG (set_driver / set_estimator) and
// nothing is opened, so `servoflow check` and `servoflow plugins` work without hardware.
// Activation: the first activate() opens the port and runs the CONFIG handshake with the merged
// parts; later ones only count. The last deactivate() closes the port. All of this is on the
// executor's single thread; the registry itself is locked for safety.
// Errors: a conflicting claim (two drivers on one device, different channel counts or baud rates)
// throws std::invalid_argument; activate() throws std::runtime_error with the device and reason.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "board/board_client.hpp"

namespace servoflow::board {

struct EstimatorPart {
  std::string node;
  int channels = 1;
  int load_cells = 0;
  double feedback_hz = 1000;  // 0 = one FEEDBACK per COMMAND
  double overload = 0;        // calibrated units, 0 = off
  std::vector<double> load_cell_offset;  // raw counts
  std::vector<double> load_cell_scale;   // calibrated units per count
  int counts_per_rev = 0;     // what the estimator assumes; checked against the board's (0 = no check)
};

struct DriverPart {
  std::string node;
  int channels = 1;
  double watchdog_s = 0.05;
  int board_channels = 0;     // channels the board must report (0 = exactly `channels`)
};

class BoardLink {
 public:
  BoardLink(std::string device, int baud) : client_(std::move(device), baud) {}

  const std::string& device() const { return client_.device(); }
  int baud() const { return client_.baud(); }
  BoardClient& client() { return client_; }

  void set_driver(const DriverPart& part);
  void set_estimator(const EstimatorPart& part);
  void clear_driver(const std::string& node);
  void clear_estimator(const std::string& node);
  bool has_driver() const { return !driver_.node.empty(); }

  // The CONFIG the claims add up to (defaults for a missing part: 1 kHz feedback, 100 ms watchdog).
  ConfigMsg merged_config() const;
  // Opens and configures the board, then checks its CONFIG_ACK against the claims before any
  // COMMAND can be sent: channel count, encoder resolution, a watchdog longer than asked are
  // refused (std::runtime_error, the port closed); a shorter watchdog or a board that cannot
  // report its resolution are warnings (take_warnings()).
  void activate(double connect_timeout_s);
  void deactivate();
  bool active() const { return active_ > 0; }
  // Warnings of the last activation, for the first block that logs them.
  std::vector<std::string> take_warnings() { return std::move(warnings_); }
  // The FEEDBACK the estimator last turned into an estimate (board time, µs), so the driver can
  // judge the age of what its command was computed from; 0 = none yet (or no estimator).
  void note_consumed(std::uint64_t board_us) { consumed_us_ = board_us; }
  std::uint64_t consumed_us() const { return consumed_us_; }
  bool has_estimator() const { return !estimator_.node.empty(); }

 private:
  BoardClient client_;
  DriverPart driver_;
  EstimatorPart estimator_;
  int active_ = 0;
  std::vector<std::string> warnings_;
  std::uint64_t consumed_us_ = 0;
  void check_ack();
};

std::shared_ptr<BoardLink> acquire_board_link(const std::string& device, int baud);

// What the link last heard, for fault messages: "FEEDBACK #123 at board time 1.234567 s (command
// seq 120, status 0x0001) 0.104 s ago; rx ..." Formats into `out` (no allocation).
void describe_last_received(BoardClient& c, std::int64_t now_ns, char* out, std::size_t size);

}  // namespace servoflow::board
