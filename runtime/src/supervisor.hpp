#pragma once
// The runtime's safety supervision of drivers (docs/safety.md), used by the executor:
//   - freshness: an input's sample is stale when it is older than its bound (max_age): in this
//     process by the run's clock (stamps), from another process by the local arrival time on
//     this host's monotonic clock (DDS deadline and MANUAL_BY_TOPIC liveliness back it up and
//     say which writer stopped); a loop that stalled for longer than a driver's bound makes that
//     driver's inputs stale too, however fresh their stamps look;
//   - guards: saturation, stall and following error on a driver's applied output
//     (components/safety holds the maths).
// The executor decides what follows (safe state, stop, hold). Nothing here allocates per tick;
// texts are built only when something is wrong.

#include <cstdint>
#include <memory>
#include <string>

#include "graph_spec.hpp"
#include "safety/following_error_guard.hpp"
#include "safety/saturation_guard.hpp"
#include "safety/stall_guard.hpp"
#include "servoflow/messages.hpp"

namespace servoflow {

// Who writes an input, for the stale message.
struct WriterInfo {
  std::string node, process, host;  // process "" = this process
  std::string dds;                  // "participant @ host" of the DDS writers seen, remote only
};

// One input's state when it was judged stale.
struct StaleFacts {
  std::string reader_node, port, topic;
  std::int64_t max_age_ns = 0;
  bool max_age_default = false;
  bool remote = false;
  std::uint64_t seq = 0;            // of the last sample
  std::int64_t stamp_ns = 0;        // its writer's stamp (run time of its writer)
  std::int64_t age_ns = 0;          // in-process: run time since the stamp; remote: since arrival
  std::int64_t heard_at_ns = 0;     // remote: arrival, as time of this run (may be < 0: before the start)
  std::int64_t now_ns = 0;          // time of this run when judged
  int alive_writers = -1, not_alive_writers = -1, matched_writers = -1;  // remote: DDS statuses
  std::int64_t deadlines_missed = 0;
  WriterInfo writer;
  std::string ended;                // "completed" / "failed": the writer's process said so on exit
};
std::string stale_message(const StaleFacts& f);

// A loop that stalled past a driver's bound.
struct GapFacts {
  std::string driver;
  std::int64_t gap_ns = 0, skipped_ticks = 0, base_period_ns = 0;
  std::int64_t max_age_ns = 0;
  std::string port, topic, writer_node;
  std::string host;
  std::int64_t now_ns = 0;
};
std::string gap_message(const GapFacts& f);

// The guards of one driver node, built from its graph spec.
class DriverGuards {
 public:
  DriverGuards(const GuardsSpec& spec, std::string node, int channels, std::int64_t period_ns);
  // After each step of the driver: its applied output and, when the graph names them and they
  // have data, the guards' measured/reference states. Returns false and sets `fault` on a trip.
  bool update(double t, const ActuatorCommand& applied, const JointState* stall_measured, const JointState* reference,
              const JointState* follow_measured, std::string& fault);

  const GuardsSpec& spec() const { return spec_; }

 private:
  GuardsSpec spec_;
  std::string node_;
  std::unique_ptr<safety::SaturationGuard> saturation_;
  std::unique_ptr<safety::StallGuard> stall_;
  std::unique_ptr<safety::FollowingErrorGuard> following_;
  double period_s_;
};

std::string ms_text(std::int64_t ns);  // "12.3 ms"

}  // namespace servoflow
