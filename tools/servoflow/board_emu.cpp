// `servoflow board-emu`: the board protocol's reference firmware (components/board) on a
// pseudo-terminal, driving simulated motors (components/motor) or the whole six-cable ICaSbot
// (components/plants/cable_robot_plant.hpp, configured from a robot file) in real time.
//
// Timing model, per direction: a frame occupies the line for size x 10 / baud s (8N1), frames
// queue behind each other, then --latency-ms is added; the board side's FEEDBACK backlog is
// capped at 50 ms (older frames are dropped and flagged, as a UART FIFO overflows). Physics is
// integrated lazily up to each event (command applied, watchdog, sample), so the duty is held
// exactly piecewise-constant between the instants the board changes it.
// stdout: the slave path, one line, flushed. stderr: events and, at exit or on SIGUSR1, a
// `stats:` line of key=value counters.

#include "board_emu.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdarg>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "board/board_firmware.hpp"
#include "board/frame_parser.hpp"
#include "board/serial_port.hpp"
#include "estimation/encoder.hpp"
#include "motor/dc_motor.hpp"
#include "motor/drum_motor.hpp"
#include "servoflow/sdk/params.hpp"
#include "servoflow/runner.hpp"
#include "../../plugins/common/cable_robot_plant_params.hpp"

namespace servoflow::tools {
namespace {

volatile sig_atomic_t g_stop = 0;
volatile sig_atomic_t g_report = 0;
extern "C" void on_stop(int) { g_stop = 1; }
extern "C" void on_report(int) { g_report = 1; }

std::int64_t mono_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

// One simulated actuator behind an output of the board.
class Channel {
 public:
  virtual ~Channel() = default;
  virtual void advance(double duty, double dt) = 0;  // duty fraction held over dt seconds
  virtual double angle() const = 0;                  // encoder shaft, rad
  virtual double load() const = 0;                   // what the load cell measures (N or N m)
};

// A geared DC motor (the two-link paper's, = graphs/examples/motor.yaml m1) fed duty x supply.
class DcMotorChannel : public Channel {
 public:
  DcMotorChannel(double supply, double load_torque) : motor_(motor::DcMotorParams{}), supply_(supply), load_(load_torque) {}
  void advance(double duty, double dt) override {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / 1e-4 - 1e-9)));
    const double h = dt / n;
    for (int i = 0; i < n; ++i) x_ = motor_.step(x_, duty * supply_, load_, h);
  }
  double angle() const override { return motor_.load_angle(x_); }
  double load() const override { return motor_.motor_torque(x_) / motor_.params().gear_ratio; }  // output-shaft torque

 private:
  motor::DcMotor motor_;
  motor::DcMotorState x_;
  double supply_, load_;
};

// An ICaSbot drum motor (Tables 2 and 3) lifting a hanging mass on its cable.
class DrumChannel : public Channel {
 public:
  DrumChannel(int index, double mass, double radius)
      : drum_(motor::icasbot_drum_motor_params(index % 6)), mass_(mass), radius_(radius) {}
  void advance(double duty, double dt) override {
    drum_.step(duty, mass_ * kG * radius_, dt, mass_ * radius_ * radius_);
  }
  double angle() const override { return drum_.state().angle; }
  double load() const override { return mass_ * (kG + radius_ * drum_.state().acceleration); }  // cable tension

 private:
  static constexpr double kG = 9.81;
  motor::DrumMotor drum_;
  double mass_, radius_;
};

// What the board's outputs drive and its inputs read: advance() holds the duties over dt, then
// the encoders and load cells show the state at the end.
class Rig {
 public:
  virtual ~Rig() = default;
  virtual void advance(const std::int16_t* wire_duty, double dt) = 0;
  virtual std::int64_t encoder(int i) const = 0;  // counts
  virtual double load(int j) const = 0;           // what load cell j measures (N or N m)
  virtual const char* warning() { return nullptr; }  // a new modelling problem to log, once
  virtual void jam(int /*channel*/) {}               // block a shaft from now on (--jam)
};

// Independent actuators (--model dc_motor | drum), one per output, each with an encoder and
// (the first --motors of the load cells) a load cell.
class ChannelRig : public Rig {
 public:
  ChannelRig(const BoardEmuOptions& o) : encoder_({o.counts_per_rev, false}) {
    for (int i = 0; i < o.motors; ++i) {
      if (o.model == "drum")
        channels_.push_back(std::make_unique<DrumChannel>(i, o.mass, o.drum_radius));
      else
        channels_.push_back(std::make_unique<DcMotorChannel>(o.supply_voltage, o.load_torque));
    }
  }
  void advance(const std::int16_t* wire_duty, double dt) override {
    for (std::size_t i = 0; i < channels_.size(); ++i)
      if (!jammed_[i]) channels_[i]->advance(board::duty_from_wire(wire_duty[i]), dt);  // a jammed shaft stays put
  }
  std::int64_t encoder(int i) const override { return encoder_.quantise(channels_[static_cast<std::size_t>(i)]->angle()); }
  void jam(int channel) override {
    if (channel >= 0 && static_cast<std::size_t>(channel) < jammed_.size()) jammed_[static_cast<std::size_t>(channel)] = true;
  }
  double load(int j) const override {
    return static_cast<std::size_t>(j) < channels_.size() ? channels_[static_cast<std::size_t>(j)]->load() : 0.0;
  }

 private:
  estimation::Encoder encoder_;
  std::vector<std::unique_ptr<Channel>> channels_;
  std::vector<bool> jammed_ = std::vector<bool>(16, false);
};

// The six-cable ICaSbot (--model icasbot): plants::CableRobotPlant, the model plant.cable_robot
// simulates, with its parameters read from the robot file by the plant block's own binding
// (plugins/common/cable_robot_plant_params.hpp) as graphs/icasbot/parabola.yaml's plant node does:
// the drums are coupled through the platform, encoder i counts drum i (counts_per_rev of the robot
// file) and load cell j reads cable j's tension with the robot file's noise. Starts at rest at the
// reference pose (every drum angle 0, so the counts start at 0).
class IcasbotRig : public Rig {
 public:
  explicit IcasbotRig(const plants::CableRobotPlantParams& p, const kinematics::Vector6d& start) : plant_(p) {
    plant_.reset(start);
    if (plant_.state().slack) throw std::invalid_argument("the robot file's reference pose has a slack cable at rest");
  }
  void advance(const std::int16_t* wire_duty, double dt) override {
    kinematics::Vector6d u;
    for (int i = 0; i < 6; ++i) u[i] = board::duty_from_wire(wire_duty[i]);
    plant_.step(u, dt);
  }
  std::int64_t encoder(int i) const override { return plant_.sensors().encoder_counts[static_cast<std::size_t>(i)]; }
  double load(int j) const override { return j < 6 ? plant_.sensors().load_cell_tension[j] : 0.0; }
  const char* warning() override {
    const plants::CableRobotPlantState& s = plant_.state();
    if (s.slack && !slack_logged_) {
      slack_logged_ = true;
      std::snprintf(text_, sizeof text_, "a cable went slack (min tension %.4f N at rig time %.3f s): the rigid-cable "
                    "model no longer holds, the rig's state is not trustworthy from here", s.tension.minCoeff(), s.time);
      return text_;
    }
    if (s.fk_failed && !fk_logged_) {
      fk_logged_ = true;
      std::snprintf(text_, sizeof text_, "forward kinematics did not converge (residual %.3g m at rig time %.3f s)",
                    s.fk_residual, s.time);
      return text_;
    }
    return nullptr;
  }

 private:
  plants::CableRobotPlant plant_;
  bool slack_logged_ = false, fk_logged_ = false;
  char text_[200] = {};
};

// The plant.cable_robot parameters of parabola.yaml's plant node, from the robot file's keys;
// plus the load cells' true calibration (raw = offset + T / scale), which the robot file records
// for the host's estimator.serial_board as well.
struct IcasbotConfig {
  plants::CableRobotPlantParams plant;
  kinematics::Vector6d start;
  std::vector<double> lc_offset, lc_scale;
};

IcasbotConfig read_icasbot(const BoardEmuOptions& o) {
  CableRobotPlantParamsBinding binding;
  std::vector<double> offset, scale;
  ParamSchema schema;
  binding.declare(schema);
  schema.add("load_cell_offset", &offset, "raw ADC counts at zero load, per cable");
  schema.add("load_cell_scale", &scale, "N per count, per cable");
  char substep[64];
  std::snprintf(substep, sizeof substep, "%.17g", o.substep);
  std::string yaml = "substep: " + std::string(substep) + "\n" +
                     "load_cell_offset: ${load_cells.offset}\nload_cell_scale: ${load_cells.scale}\n";
  for (const auto& [key, value] : robot_file_plant_params())
    yaml += key + ": " + (key == "counts_per_rev" && o.counts_per_rev_given ? std::to_string(o.counts_per_rev) : value) + "\n";
  if (!o.motor_model.empty()) yaml += "motor_model: " + o.motor_model + "\n";
  bind_params_from_yaml(schema, yaml, o.robot, "board-emu --model icasbot");
  IcasbotConfig c;
  c.plant = binding.build();
  c.start = binding.initial(c.plant);
  if (offset.size() != 6 || scale.size() != 6)
    throw std::invalid_argument(o.robot + ": load_cells.offset and load_cells.scale need 6 entries each (one per cable), got " +
                                std::to_string(offset.size()) + " and " + std::to_string(scale.size()));
  for (double k : scale)
    if (!(k > 0)) throw std::invalid_argument(o.robot + ": load_cells.scale entries must be > 0 (N per count)");
  c.lc_offset = o.lc_offset_given ? std::vector<double>(6, o.lc_offset) : offset;
  c.lc_scale = o.lc_scale_given ? std::vector<double>(6, o.lc_scale) : scale;
  return c;
}

struct Pending {
  std::uint64_t due_us;
  std::size_t size;
  std::uint8_t bytes[board::kMaxFrameSize];
};

class Emulator {
 public:
  explicit Emulator(const BoardEmuOptions& o) : Emulator(o, o.model == "icasbot" ? read_icasbot(o) : IcasbotConfig{}) {}
  Emulator(const BoardEmuOptions& o, IcasbotConfig c)
      : o_(o), rng_(o.seed),
        fw_(capabilities(o, o.model == "icasbot" ? c.plant.encoder_counts_per_rev : o.counts_per_rev)) {
    const int cells = fw_.capabilities().load_cells;
    if (o.model == "icasbot") {
      rig_ = std::make_unique<IcasbotRig>(c.plant, c.start);
      lc_offset_ = c.lc_offset;
      lc_scale_ = c.lc_scale;
      lc_offset_.resize(static_cast<std::size_t>(std::max(cells, 6)), o.lc_offset);
      lc_scale_.resize(static_cast<std::size_t>(std::max(cells, 6)), o.lc_scale);
    } else {
      rig_ = std::make_unique<ChannelRig>(o);
      lc_offset_.assign(static_cast<std::size_t>(cells), o.lc_offset);
      lc_scale_.assign(static_cast<std::size_t>(cells), o.lc_scale);
    }
  }

  int run() {
    master_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (master_ < 0 || grantpt(master_) != 0 || unlockpt(master_) != 0) {
      std::fprintf(stderr, "board-emu: cannot create a pseudo-terminal: %s\n", std::strerror(errno));
      return kExitError;
    }
    const std::string path = ptsname(master_);
    // Holding the slave open keeps the pty alive between host sessions (a reader that closes or is
    // killed must not make the board vanish) and lets us put it in raw mode before anyone opens it.
    slave_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (slave_ < 0 || !board::SerialPort::make_raw(slave_, o_.baud)) {
      std::fprintf(stderr, "board-emu: cannot set up %s: %s\n", path.c_str(), std::strerror(errno));
      return kExitError;
    }
    std::printf("%s\n", path.c_str());
    std::fflush(stdout);
    log("board-emu: %d %s motor(s), %d load cell(s) on %s at %d baud; drop %g, corrupt %g, latency %g ms, seed %llu",
        o_.motors, o_.model.c_str(), fw_.capabilities().load_cells, path.c_str(), o_.baud, o_.drop, o_.corrupt,
        o_.latency_ms, static_cast<unsigned long long>(o_.seed));

    start_ns_ = mono_ns();
    const std::uint64_t stall_at = o_.stall_after >= 0 ? static_cast<std::uint64_t>(o_.stall_after * 1e6) : UINT64_MAX;
    const std::uint64_t gone_at = o_.disconnect_after >= 0 ? static_cast<std::uint64_t>(o_.disconnect_after * 1e6) : UINT64_MAX;
    bool stall_logged = false, jammed = o_.jam.empty();
    const std::uint64_t jam_at = static_cast<std::uint64_t>(std::max(0.0, o_.jam_after) * 1e6);
    while (!g_stop) {
      std::uint64_t now = now_us();
      if (!jammed && now >= jam_at) {
        advance_to(jam_at);
        for (int ch : o_.jam) rig_->jam(ch);
        jammed = true;
        log("board-emu: t=%.6f s: jammed channel(s) %s (--jam): their shafts no longer move", now * 1e-6, jam_list().c_str());
      }
      if (now >= gone_at) {
        log("board-emu: t=%.6f s: disconnecting (--disconnect-after %g s)", now * 1e-6, o_.disconnect_after);
        break;
      }
      const bool stalled = now >= stall_at;
      if (stalled && !stall_logged) {
        log("board-emu: t=%.6f s: stalled (--stall-after %g s): no more output, input ignored", now * 1e-6, o_.stall_after);
        stall_logged = true;
      }
      if (g_report) {
        g_report = 0;
        report("stats");
      }
      read_host(now, stalled);
      if (!stalled) {
        deliver_due(now);
        advance_to(now);
        fw_.update(now);
        track_outputs(now, "watchdog");
        if (fw_.feedback_due(now)) fw_.send_feedback(sample(), now);
        track_outputs(now, "overload");
        collect_output(now);
        events();
      }
      write_due(now);

      std::uint64_t wake = now + 10000;
      if (!stalled) wake = std::min(wake, fw_.next_deadline_us());
      if (!h2b_.empty()) wake = std::min(wake, h2b_.front().due_us);
      if (!b2h_.empty()) wake = std::min(wake, b2h_.front().due_us);
      wake = std::min({wake, stall_at, gone_at});
      now = now_us();
      const std::uint64_t wait = wake > now ? wake - now : 0;
      timespec ts{static_cast<time_t>(wait / 1000000), static_cast<long>(wait % 1000000) * 1000};
      pollfd p{master_, POLLIN, 0};
      ppoll(&p, 1, &ts, nullptr);
    }
    report("exit");
    ::close(slave_);
    ::close(master_);
    return kExitOk;
  }

 private:
  static board::BoardCapabilities capabilities(const BoardEmuOptions& o, int counts_per_rev) {
    board::BoardCapabilities c;
    c.channels = o.motors;
    c.load_cells = o.load_cells < 0 ? o.motors : o.load_cells;
    c.baud = o.baud;
    c.max_watchdog_ms = o.watchdog_ms;
    c.max_feedback_hz = o.feedback_hz;
    c.firmware_id = 0x00E10002;  // "emulator, protocol 2"
    for (int i = 0; i < o.motors; ++i) c.counts_per_rev[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(counts_per_rev);
    return c;
  }

  __attribute__((format(printf, 2, 3))) void log(const char* format, ...) {
    if (o_.quiet) return;
    va_list args;
    va_start(args, format);
    std::vfprintf(stderr, format, args);
    va_end(args);
    std::fputc('\n', stderr);
  }

  std::uint64_t now_us() const { return static_cast<std::uint64_t>((mono_ns() - start_ns_) / 1000); }
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

  // Drop or damage a frame on the wire; false = dropped.
  bool impair(std::uint8_t* bytes, std::size_t size, std::uint64_t& dropped, std::uint64_t& corrupted) {
    if (o_.drop > 0 && uniform() < o_.drop) {
      ++dropped;
      return false;
    }
    if (o_.corrupt > 0 && uniform() < o_.corrupt) {
      const std::size_t at = static_cast<std::size_t>(rng_() % size);
      bytes[at] ^= static_cast<std::uint8_t>(1 + rng_() % 255);
      ++corrupted;
    }
    return true;
  }

  // Host -> board: frame the host's bytes (the pty itself is lossless), impair them, and queue
  // their arrival at the board after the line time and latency.
  void read_host(std::uint64_t now, bool stalled) {
    std::uint8_t buf[4096];
    while (true) {
      const ssize_t n = ::read(master_, buf, sizeof buf);
      if (n <= 0) break;  // EAGAIN; EIO cannot happen while we hold the slave
      if (stalled) continue;
      wire_.feed(buf, static_cast<std::size_t>(n), [&](const board::FrameView& f) {
        Pending p;
        p.size = f.size + board::kFrameOverhead;
        std::memcpy(p.bytes, f.payload - board::kHeaderSize, p.size);
        ++h2b_frames_;
        if (!impair(p.bytes, p.size, h2b_dropped_, h2b_corrupted_)) return;
        h2b_free_us_ = std::max<double>(h2b_free_us_, static_cast<double>(now)) + board::wire_time_us(p.size, o_.baud);
        p.due_us = static_cast<std::uint64_t>(h2b_free_us_ + 1000.0 * o_.latency_ms);
        h2b_.push_back(p);
      });
    }
  }

  void deliver_due(std::uint64_t now) {
    while (!h2b_.empty() && h2b_.front().due_us <= now) {
      const Pending& p = h2b_.front();
      advance_to(p.due_us);
      fw_.receive(p.bytes, p.size, p.due_us);
      if (p.size > board::kHeaderSize && p.bytes[4] == static_cast<std::uint8_t>(board::MsgType::command)) ++h2b_commands_;
      for (int i = 0; i < o_.motors; ++i) {
        const int v = fw_.outputs()[static_cast<std::size_t>(i)];
        max_duty_ = std::max(max_duty_, std::abs(v));
        if (std::abs(v) > std::abs(peak_duty_[static_cast<std::size_t>(i)])) peak_duty_[static_cast<std::size_t>(i)] = v;
      }
      track_outputs(p.due_us, p.bytes[4] == static_cast<std::uint8_t>(board::MsgType::config) ? "config" : "command");
      if (fw_.feedback_due(p.due_us)) fw_.send_feedback(sample(), p.due_us);  // sync mode
      collect_output(now);
      h2b_.pop_front();
    }
  }

  // How long the board held its last non-zero outputs unchanged before they went to zero, and
  // what zeroed them: a host that goes safe itself shows a hold of about its freshness bound, a
  // host that died one of the watchdog timeout.
  void track_outputs(std::uint64_t now, const char* cause) {
    const auto& out = fw_.outputs();
    bool any = false, changed = false;
    for (int i = 0; i < o_.motors; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      any = any || out[k] != 0;
      changed = changed || out[k] != last_out_[k];
    }
    if (!changed) return;
    if (!any) {
      last_hold_us_ = now - last_change_us_;
      last_zero_by_ = cause;
    }
    last_change_us_ = now;
    last_out_ = out;
  }

  std::string jam_list() const {
    std::string s;
    for (int ch : o_.jam) s += (s.empty() ? "" : ",") + std::to_string(ch);
    return s;
  }

  void advance_to(std::uint64_t t_us) {
    if (t_us <= physics_us_) return;
    const double dt = (t_us - physics_us_) * 1e-6;
    rig_->advance(fw_.outputs().data(), dt);
    physics_us_ = t_us;
    if (const char* w = rig_->warning()) log("board-emu: t=%.6f s: rig: %s", t_us * 1e-6, w);
  }

  board::SensorSample sample() {
    board::SensorSample s;
    for (int i = 0; i < o_.motors; ++i)
      s.encoder[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(static_cast<std::uint32_t>(rig_->encoder(i)));
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int j = 0; j < fw_.capabilities().load_cells; ++j) {
      const std::size_t k = static_cast<std::size_t>(j);
      const double counts = lc_offset_[k] + rig_->load(j) / lc_scale_[k] + (o_.lc_noise > 0 ? o_.lc_noise * noise(rng_) : 0.0);
      s.load_cell[k] = static_cast<std::int32_t>(std::clamp(std::round(counts), -8388608.0, 8388607.0));  // 24-bit ADC
    }
    return s;
  }

  // Board -> host: impair and queue behind the line.
  void collect_output(std::uint64_t now) {
    Pending p;
    while (fw_.pop_frame(p.bytes, sizeof p.bytes, p.size)) {
      ++b2h_frames_;
      const double start = std::max<double>(b2h_free_us_, static_cast<double>(now));
      if (start - static_cast<double>(now) > 50000.0) {  // the line is 50 ms behind: the FIFO overflows
        fw_.note_tx_dropped();
        ++line_overflow_;
        continue;
      }
      if (!impair(p.bytes, p.size, b2h_dropped_, b2h_corrupted_)) continue;
      b2h_free_us_ = start + board::wire_time_us(p.size, o_.baud);
      p.due_us = static_cast<std::uint64_t>(b2h_free_us_ + 1000.0 * o_.latency_ms);
      b2h_.push_back(p);
    }
  }

  void write_due(std::uint64_t now) {
    while (!b2h_.empty() && b2h_.front().due_us <= now) {
      const Pending& p = b2h_.front();
      const ssize_t n = ::write(master_, p.bytes, p.size);
      if (n < 0 || static_cast<std::size_t>(n) < p.size) ++pty_full_;  // nobody reads: the bytes fall on the floor
      b2h_.pop_front();
    }
  }

  void events() {
    board::FirmwareEvent e;
    while (fw_.pop_event(e)) {
      log("board-emu: t=%.6f s: %s: %s", e.time_us * 1e-6, board::event_kind_name(e.kind), e.text.data());
      if (e.kind == board::FirmwareEvent::Kind::watchdog_tripped) ++trips_logged_;
    }
  }

  void report(const char* what) {
    const board::ParserStats& r = fw_.rx_stats();
    const board::HeartbeatMsg h = fw_.counters(now_us());
    std::fprintf(stderr,
                 "board-emu: %s: time_s=%.3f h2b_frames=%llu h2b_dropped=%llu h2b_corrupted=%llu rx_frames=%llu "
                 "rx_crc_errors=%llu rx_header_errors=%llu rx_discarded=%llu b2h_frames=%llu b2h_dropped=%llu "
                 "b2h_corrupted=%llu line_overflow=%llu pty_full=%llu watchdog_trips=%u commands_rejected=%u "
                 "max_duty=%d h2b_commands=%llu last_hold_ms=%.3f last_zero_by=%s",
                 what, now_us() * 1e-6, ull(h2b_frames_), ull(h2b_dropped_), ull(h2b_corrupted_), ull(r.frames),
                 ull(r.crc_errors), ull(r.header_errors + r.oversize), ull(r.discarded_bytes), ull(b2h_frames_),
                 ull(b2h_dropped_), ull(b2h_corrupted_), ull(line_overflow_), ull(pty_full_), h.watchdog_trips,
                 h.commands_rejected, max_duty_, ull(h2b_commands_), last_hold_us_ * 1e-3, last_zero_by_);
    // Per channel: the encoder now and the largest-magnitude duty ever applied, signed (wire units).
    for (int i = 0; i < o_.motors; ++i)
      std::fprintf(stderr, " encoder.%d=%lld peak_duty.%d=%d", i, static_cast<long long>(rig_->encoder(i)), i,
                   peak_duty_[static_cast<std::size_t>(i)]);
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
  static unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

  const BoardEmuOptions& o_;
  std::mt19937_64 rng_;
  board::BoardFirmware fw_;
  std::unique_ptr<Rig> rig_;
  std::vector<double> lc_offset_, lc_scale_;  // true load-cell calibration, per cell
  board::FrameParser wire_;
  std::deque<Pending> h2b_, b2h_;
  double h2b_free_us_ = 0, b2h_free_us_ = 0;
  std::uint64_t physics_us_ = 0;
  std::int64_t start_ns_ = 0;
  int master_ = -1, slave_ = -1;
  std::uint64_t h2b_frames_ = 0, h2b_dropped_ = 0, h2b_corrupted_ = 0;
  std::uint64_t b2h_frames_ = 0, b2h_dropped_ = 0, b2h_corrupted_ = 0;
  std::uint64_t line_overflow_ = 0, pty_full_ = 0, trips_logged_ = 0;
  int max_duty_ = 0;  // largest |duty| any output was set to (wire units)
  std::uint64_t h2b_commands_ = 0;  // COMMAND frames that reached the firmware (valid or not)
  std::array<std::int16_t, board::kMaxBoardChannels> last_out_{};
  std::uint64_t last_change_us_ = 0, last_hold_us_ = 0;
  const char* last_zero_by_ = "none";
  std::array<int, board::kMaxBoardChannels> peak_duty_{};  // per output, signed
};

}  // namespace

CLI::App* add_board_emu_command(CLI::App& app, BoardEmuOptions& o) {
  auto* c = app.add_subcommand("board-emu",
                               "emulate a motor-controller board on a pseudo-terminal (prints its path on stdout)");
  c->footer(
      "The board speaks docs/board-protocol.md and simulates its motors in real time. Its first stdout line is the "
      "device to use:\n"
      "  servoflow board-emu --counts-per-rev 4096 > emu.out &   # then: dev=$(head -1 emu.out)\n"
      "  servoflow run graphs/examples/motor_pid.yaml --variant hw --mode realtime \\\n"
      "      --set board.device=$dev\n"
      "The ICaSbot rig, for graphs/icasbot/parabola.yaml --variant hw:\n"
      "  servoflow board-emu --model icasbot --robot graphs/icasbot/robot.yaml > emu.out &\n"
      "SIGUSR1 prints the counters (stats: key=value ...); SIGINT/SIGTERM end it.");
  c->add_option("--motors", o.motors, "outputs with an encoder (and a load cell) each (icasbot: 6)")
      ->check(CLI::Range(1, 16))
      ->each([&o](const std::string&) { o.motors_given = true; });
  c->add_option("--model", o.model, "dc_motor: the two-link paper's geared motor at duty x --supply-voltage; "
                                    "drum: an ICaSbot drum motor (Tables 2, 3) lifting --mass; "
                                    "icasbot: the whole six-cable ICaSbot of --robot (drums coupled through the platform, "
                                    "load cells reading the cable tensions)")
      ->check(CLI::IsMember({"dc_motor", "drum", "icasbot"}));
  c->add_option("--robot", o.robot, "icasbot: the robot file (geometry, platform, motors, encoders, load_cells), "
                                    "read as plant.cable_robot reads it, e.g. graphs/icasbot/robot.yaml")
      ->check(CLI::ExistingFile);
  c->add_option("--motor-model", o.motor_model, "icasbot: the drum motors as plant.cable_robot's motor_model: "
                                                "table_inverse (Table 3 inverted) | physical (geared DC motors, "
                                                "drum_motors_physical of --robot)")
      ->check(CLI::IsMember({"table_inverse", "physical"}));
  c->add_option("--substep", o.substep, "icasbot: largest integration step of the rig, s (parabola.yaml's plant: 0.5 ms)")
      ->check(CLI::Range(1e-6, 0.01));
  c->add_option("--baud", o.baud, "line rate: paces both directions (8N1) and bounds the FEEDBACK rate")
      ->check([](const std::string& s) {
        return board::SerialPort::baud_supported(std::atoi(s.c_str())) ? std::string() : "unsupported baud rate " + s;
      });
  c->add_option("--watchdog-ms", o.watchdog_ms, "longest watchdog timeout a CONFIG may set (longer ones are clamped)")
      ->check(CLI::Range(1, 10000));
  c->add_option("--feedback-hz", o.feedback_hz, "fastest FEEDBACK rate a CONFIG may set (faster ones are clamped)")
      ->check(CLI::Range(1, 10000));
  c->add_option("--drop", o.drop, "probability that a frame is lost, each direction")->check(CLI::Range(0.0, 1.0));
  c->add_option("--corrupt", o.corrupt, "probability that a frame has one byte damaged, each direction")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--latency-ms", o.latency_ms, "extra one-way delay, each direction")->check(CLI::Range(0.0, 10000.0));
  c->add_option("--stall-after", o.stall_after, "seconds until the board hangs: no output, input ignored");
  c->add_option("--disconnect-after", o.disconnect_after, "seconds until the board goes away (the pty closes)");
  c->add_option("--jam", o.jam, "block this channel's shaft (a stalled motor: its encoder stops; repeatable)")
      ->check(CLI::Range(0, 15));
  c->add_option("--jam-after", o.jam_after, "seconds until the --jam channels are blocked (default 0: from the start)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--seed", o.seed, "seed of the drop/corrupt/noise generator");
  c->add_option("--load-cells", o.load_cells, "load cells (default: one per motor)")->check(CLI::Range(0, 16));
  c->add_option("--counts-per-rev", o.counts_per_rev,
                "encoder counts per revolution of the output shaft (icasbot: default the robot file's)")
      ->check(CLI::Range(1, 1 << 30))
      ->each([&o](const std::string&) { o.counts_per_rev_given = true; });
  c->add_option("--supply-voltage", o.supply_voltage, "dc_motor: volts at full duty");
  c->add_option("--load-torque", o.load_torque, "dc_motor: constant load torque at the output, N m");
  c->add_option("--mass", o.mass, "drum: hanging mass per cable, kg");
  c->add_option("--drum-radius", o.drum_radius, "drum: radius the cable winds on, m")->check(CLI::PositiveNumber);
  c->add_option("--lc-scale", o.lc_scale, "true load-cell sensitivity, N (or N m) per count (icasbot: default the "
                                          "robot file's load_cells.scale, per cable)")
      ->check(CLI::PositiveNumber)
      ->each([&o](const std::string&) { o.lc_scale_given = true; });
  c->add_option("--lc-offset", o.lc_offset, "true load-cell zero, counts (icasbot: default the robot file's load_cells.offset)")
      ->each([&o](const std::string&) { o.lc_offset_given = true; });
  c->add_option("--lc-noise", o.lc_noise, "load-cell noise, counts RMS")->check(CLI::NonNegativeNumber);
  c->add_flag("--quiet", o.quiet, "no event log on stderr (the stats line is still printed)");
  c->add_flag("--fifo", o.fifo, "run at SCHED_FIFO priority 70 (needs CAP_SYS_NICE): keeps the board's timing on a loaded host");
  return c;
}

int run_board_emu(const BoardEmuOptions& options) {
  BoardEmuOptions o = options;
  if (o.load_cells > 16) return kExitUsage;
  if (o.model == "icasbot") {
    if (o.robot.empty()) {
      std::fprintf(stderr, "board-emu: --model icasbot needs --robot FILE (e.g. graphs/icasbot/robot.yaml)\n");
      return kExitUsage;
    }
    if (o.motors_given && o.motors != 6) {
      std::fprintf(stderr, "board-emu: --model icasbot has 6 motors (got --motors %d)\n", o.motors);
      return kExitUsage;
    }
    o.motors = 6;
  } else if (!o.robot.empty() || !o.motor_model.empty()) {
    std::fprintf(stderr, "board-emu: --%s is for --model icasbot only (got --model %s)\n",
                 o.robot.empty() ? "motor-model" : "robot", o.model.c_str());
    return kExitUsage;
  }
  for (int ch : o.jam)
    if (ch >= o.motors || o.model == "icasbot") {
      std::fprintf(stderr, "board-emu: --jam %d: %s\n", ch,
                   o.model == "icasbot" ? "jamming is for --model dc_motor or drum" : "no such channel (see --motors)");
      return kExitUsage;
    }
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sa.sa_handler = on_report;
  sigaction(SIGUSR1, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
  if (o.fifo) {
    sched_param sp{};
    sp.sched_priority = 70;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      std::fprintf(stderr, "board-emu: SCHED_FIFO refused (%s); running at normal priority\n", std::strerror(errno));
  }
  try {
    Emulator e(o);
    return e.run();
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "board-emu: %s\n", ex.what());
    return kExitError;
  }
}

}  // namespace servoflow::tools
