#pragma once
// driver.serial_board: PWM duty to a motor-controller board over a serial line
// (docs/board-protocol.md), the hardware twin of driver.sim with unit 1.
//   input:  command (ActuatorCommand[n], 1: PWM fraction, sign = direction)
//   output: applied (ActuatorCommand[n], 1: the duty sent, after the wire's 1e-4 quantisation)
// Each step: read the line, check the link, then send one COMMAND frame. A command outside
// [min, max] never reaches the wire: the block faults (out_of_range: fault, the default) or
// clamps (out_of_range: clamp). Stale feedback (the FEEDBACK this command is computed from is
// older than feedback_timeout by the board's clock) or a hang-up sends zero and faults with a
// message naming the device and what was last received; the board's own watchdog
// (watchdog_timeout, sent in the CONFIG) zeroes the outputs if this process dies, and a trip is
// a warning. safe_state() sends zero (the runtime calls it when the command goes stale, see
// docs/safety.md). A lockstep graph, or a board that does not match (plugins/board_link), is
// refused before anything is sent. The connection is shared with estimator.serial_board on the same
// device (plugins/board_link). The port opens in activate(), never in configure(), so graphs
// check without hardware. step() does not allocate; it reads the monotonic clock because a wire
// timeout is wall time whatever the executor's clock (a board graph runs in realtime mode).

#include <array>
#include <memory>
#include <string>

#include "board_link.hpp"
#include "servoflow/block.hpp"

namespace servoflow {

class SerialBoardDriver : public Block {
 public:
  ~SerialBoardDriver() override;
  Role role() const override { return Role::driver; }
  void declare_params(ParamSchema& s) override;
  void configure(ConfigureContext& ctx) override;
  void activate() override;
  Status step(const StepContext& ctx) override;
  void safe_state() override;
  void deactivate() override;

 private:
  Status fail(const char* format, ...) __attribute__((format(printf, 2, 3)));
  void send_zero();
  void note_trips(std::int64_t now);

  std::string device_ = "/dev/ttyUSB0";
  int baud_ = 1000000;
  int channels_ = 1;
  double min_ = -1.0, max_ = 1.0;
  std::string out_of_range_ = "fault";
  double watchdog_timeout_ = 0.05;
  double feedback_timeout_ = 0.1;
  double connect_timeout_ = 1.0;
  int board_channels_ = 0;

  std::string node_;
  Logger* log_ = nullptr;
  std::shared_ptr<board::BoardLink> link_;
  bool active_ = false;
  std::int64_t activated_ns_ = 0;
  std::uint64_t trips_seen_ = 0;
  std::array<std::int16_t, board::kMaxBoardChannels> duty_{};
  std::array<char, 512> fault_{};
  Input<ActuatorCommand> command_;
  Output<ActuatorCommand> applied_;
};

}  // namespace servoflow
