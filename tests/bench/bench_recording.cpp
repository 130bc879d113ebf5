// Recording cost (issue 15): the sample stream of graphs/examples/motor_pid.yaml, 10 s lockstep
// (six topics: reference, command, voltage, estimate at 1 kHz; plant_state and sensors at
// 10 kHz; one channel each, as the graph's ports are), written by
//   - the CSV recorder's formatting alone (field_values + append_number into a buffer),
//   - the CSV Recorder itself (formatting and files),
//   - McapWriter with CDR payloads: field by field or by the copying encoder, uncompressed with
//     and without CRCs, zstd, on the caller's thread or with the writer thread, to a file or to
//     /dev/null (the encoding without the file system),
// side by side in one process, medians of --repeat runs. With --with-run (DDS domain 217) the real
// graph is also run without recording and with --record, for scale. Asserts nothing.
//
//   build/bin/bench_recording [--repeat N] [--dir DIR] [--with-run]

#include <time.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mcap_writer.hpp"
#include "recorder.hpp"
#include "ros2_cdr.hpp"
#include "servoflow/runner.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using Clock = std::chrono::steady_clock;

namespace {

struct Topic {
  const char* name;
  MessageType type;
  std::int64_t period_ns;
  const char* source;
  const char* unit;
  std::unique_ptr<SlotBase> slot;
  std::vector<std::string> names{"0"};
};

std::vector<Topic> motor_pid_topics() {
  std::vector<Topic> t;
  auto add = [&](const char* name, MessageType type, std::int64_t period, const char* source, const char* unit) {
    Topic x{name, type, period, source, unit, nullptr};
    switch (type) {
      case MessageType::joint_state: { auto s = std::make_unique<Slot<JointState>>(); resize_message(s->value, 1, 0); x.slot = std::move(s); break; }
      case MessageType::actuator_command: { auto s = std::make_unique<Slot<ActuatorCommand>>(); resize_message(s->value, 1, 0); x.slot = std::move(s); break; }
      case MessageType::sensor_frame: { auto s = std::make_unique<Slot<SensorFrame>>(); resize_message(s->value, 1, 0); x.slot = std::move(s); break; }
      case MessageType::task_state: break;
    }
    t.push_back(std::move(x));
  };
  // In the graph's schedule order.
  add("/motor/reference", MessageType::joint_state, 1000000, "trajectory", "rad");
  add("/motor/command", MessageType::actuator_command, 1000000, "pid", "V");
  add("/motor/voltage", MessageType::actuator_command, 1000000, "driver", "V");
  add("/motor/plant_state", MessageType::joint_state, 100000, "plant", "rad");
  add("/motor/sensors", MessageType::sensor_frame, 100000, "plant", "1");
  add("/motor/estimate", MessageType::joint_state, 1000000, "estimator", "rad");
  return t;
}

// Full-precision values as a simulation produces them (the text's length depends on it).
void set_values(Topic& t, std::int64_t ns) {
  double x = static_cast<double>(ns) * 1e-9;
  switch (t.type) {
    case MessageType::joint_state: {
      auto& m = static_cast<Slot<JointState>&>(*t.slot).value;
      m.position[0] = 0.5 * std::sin(x) + 1e-3 * x;
      m.velocity[0] = 0.5 * std::cos(x);
      m.acceleration[0] = -0.5 * std::sin(x);
      m.effort[0] = 0.01 * std::cos(3 * x);
      break;
    }
    case MessageType::actuator_command: static_cast<Slot<ActuatorCommand>&>(*t.slot).value.value[0] = 12.0 * std::sin(2 * x); break;
    case MessageType::sensor_frame:
      static_cast<Slot<SensorFrame>&>(*t.slot).value.encoder_counts[0] = static_cast<std::int32_t>(4096 * std::sin(x));
      break;
    case MessageType::task_state: break;
  }
}

// Calls sink(topic index) for every sample of 10 s of the graph, in publish order; values are
// set before (that cost is in every case alike and measured alone as "stream only").
template <class F> std::size_t stream(std::vector<Topic>& topics, F&& sink) {
  std::size_t n = 0;
  for (std::int64_t t = 0; t <= 10'000'000'000; t += 100000)
    for (std::size_t i = 0; i < topics.size(); ++i) {
      Topic& x = topics[i];
      if (t % x.period_ns != 0) continue;
      x.slot->seq += 1;
      x.slot->stamp_ns = t;
      set_values(x, t);
      sink(i);
      ++n;
    }
  return n;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Result {
  std::string what;
  double ms, cpu_ms;  // wall time; CPU time of the calling thread (what a loop would pay)
  std::size_t samples;
  std::uint64_t bytes;
};

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

Result measure(const std::string& what, int repeat, const std::function<std::pair<std::size_t, std::uint64_t>()>& once) {
  std::vector<double> ms, cpu;
  std::pair<std::size_t, std::uint64_t> r{};
  for (int k = 0; k < repeat; ++k) {
    auto t0 = Clock::now();
    double c0 = thread_cpu_ms();
    r = once();
    cpu.push_back(thread_cpu_ms() - c0);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return {what, median(ms), median(cpu), r.first, r.second};
}

std::pair<std::size_t, std::uint64_t> csv_format_only(std::vector<Topic>& topics) {
  std::string out;
  std::vector<double> values;
  std::uint64_t bytes = 0;
  std::size_t n = stream(topics, [&](std::size_t i) {
    const Topic& x = topics[i];
    char buf[40];
    auto r = std::to_chars(buf, buf + sizeof buf, x.slot->stamp_ns);
    out.append(buf, r.ptr);
    field_values(x.type, *x.slot, values);
    for (double v : values) {
      out += ',';
      append_number(out, v);
    }
    out += '\n';
    if (out.size() > (1 << 16)) {
      bytes += out.size();
      out.clear();
    }
  });
  return {n, bytes + out.size()};
}

std::pair<std::size_t, std::uint64_t> csv_recorder(std::vector<Topic>& topics, const std::string& dir) {
  fs::remove_all(dir);
  Recorder rec(dir);
  std::vector<int> ids;
  for (const auto& t : topics) ids.push_back(rec.add_topic(t.name, t.type, 1, 0));
  std::size_t n = stream(topics, [&](std::size_t i) { rec.append(ids[i], *topics[i].slot); });
  rec.close();
  std::uint64_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir)) bytes += fs::file_size(e.path());
  return {n, bytes};
}

std::pair<std::size_t, std::uint64_t> mcap(std::vector<Topic>& topics, const std::string& file, const McapWriterOptions& opt,
                                           bool field_by_field = false) {
  McapWriter w;
  w.open(file, opt);
  w.write_metadata("servoflow.run", {{"graph", "motor_pid"}});
  std::vector<std::uint16_t> ch;
  std::vector<Ros2Encoder> enc;
  for (const auto& t : topics) {
    std::uint16_t s = w.add_schema(ros2_type_name(t.type), "ros2msg", ros2msg_definition(t.type));
    ch.push_back(w.add_channel(s, t.name, "cdr", {{"unit", t.unit}, {"source", t.source}}));
    enc.emplace_back(t.type);
  }
  std::size_t n = stream(topics, [&](std::size_t i) {
    const Topic& x = topics[i];
    auto t = static_cast<std::uint64_t>(x.slot->stamp_ns);
    Ros2SampleInfo info{x.slot->seq, x.slot->stamp_ns, x.source, x.unit, &x.names};
    ByteBuffer& b = w.begin_message(ch[i], static_cast<std::uint32_t>(x.slot->seq), t, t);
    if (field_by_field) encode_ros2(x.type, *x.slot, info, b);
    else enc[i].encode(*x.slot, info, b);
    w.end_message();
  });
  w.close();
  return {n, w.bytes_written()};
}

double run_graph_once_ms(const std::string& record_dir, const std::string& format) {
  RunOptions o;
  o.graph_file = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/examples/motor_pid.yaml";
  o.domain = 217;
  o.progress = false;
  o.record_dir = record_dir;
  o.record_format = format;
  RunReport r = run_graph(o);
  if (r.exit_code != 0) std::fprintf(stderr, "run failed: %s\n", r.message.c_str());
  return r.wall_s * 1e3;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 7;
  std::string dir = (fs::temp_directory_path() / "servoflow_bench_recording").string();
  bool with_run = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--with-run") with_run = true;
    else {
      std::printf("usage: bench_recording [--repeat N] [--dir DIR] [--with-run]\n"
                  "  the motor_pid recording stream (10 s lockstep) to CSV and MCAP, medians of N runs (7)\n");
      return a == "--help" || a == "-h" ? 0 : 2;
    }
  }
  fs::create_directories(dir);
  std::vector<Topic> topics = motor_pid_topics();
  std::vector<Result> results;
  McapWriterOptions plain;
  McapWriterOptions no_crc;
  no_crc.chunk_crc = no_crc.data_crc = false;
  McapWriterOptions zstd;
  zstd.compression = McapCompression::zstd;
  results.push_back(measure("stream only (values, no recording)", repeat, [&] { return std::pair<std::size_t, std::uint64_t>{stream(topics, [](std::size_t) {}), 0}; }));
  results.push_back(measure("CSV formatting (field_values + append_number)", repeat, [&] { return csv_format_only(topics); }));
  results.push_back(measure("CSV Recorder (formatting + files)", repeat, [&] { return csv_recorder(topics, dir + "/csv"); }));
  McapWriterOptions chunk_crc = no_crc;
  chunk_crc.chunk_crc = true;
  McapWriterOptions bg = chunk_crc, bg_zstd = chunk_crc;
  bg.background = bg_zstd.background = true;
  bg_zstd.compression = McapCompression::zstd;
  McapWriterOptions bg_null = no_crc;
  bg_null.background = true;
  results.push_back(measure("MCAP /dev/null, no CRCs, field by field", repeat, [&] { return mcap(topics, "/dev/null", no_crc, true); }));
  results.push_back(measure("MCAP /dev/null, no CRCs (copying encoder)", repeat, [&] { return mcap(topics, "/dev/null", no_crc); }));
  results.push_back(measure("MCAP /dev/null, chunk and data CRCs", repeat, [&] { return mcap(topics, "/dev/null", plain); }));
  results.push_back(measure("MCAP file, chunk and data CRCs", repeat, [&] { return mcap(topics, dir + "/run.mcap", plain); }));
  results.push_back(measure("MCAP file, chunk CRC", repeat, [&] { return mcap(topics, dir + "/run_chunkcrc.mcap", chunk_crc); }));
  results.push_back(measure("MCAP file, no CRCs", repeat, [&] { return mcap(topics, dir + "/run_nocrc.mcap", no_crc); }));
  results.push_back(measure("MCAP file, zstd 1, chunk and data CRCs", repeat, [&] { return mcap(topics, dir + "/run_zstd.mcap", zstd); }));
  results.push_back(measure("MCAP /dev/null, no CRCs, writer thread", repeat, [&] { return mcap(topics, "/dev/null", bg_null); }));
  results.push_back(measure("MCAP file, chunk CRC, writer thread", repeat, [&] { return mcap(topics, dir + "/run_bg.mcap", bg); }));
  results.push_back(measure("MCAP file, zstd 1, chunk CRC, writer thread", repeat, [&] { return mcap(topics, dir + "/run_bgz.mcap", bg_zstd); }));
  std::printf("motor_pid recording stream, 10 s lockstep, medians of %d runs (files in %s)\n", repeat, dir.c_str());
  std::printf("%-46s %8s %10s %8s %10s %8s %8s\n", "what", "wall ms", "ns/sample", "cpu ms", "ns/sample", "samples", "MB");
  double base = results[0].ms, base_cpu = results[0].cpu_ms;
  for (const auto& r : results) {
    bool is_base = r.what.rfind("stream", 0) == 0;
    auto per = [&](double ms, double b) { return (ms - (is_base ? 0 : b)) * 1e6 / static_cast<double>(r.samples); };
    std::printf("%-46s %8.2f %10.1f %8.2f %10.1f %8zu %8.2f\n", r.what.c_str(), r.ms, per(r.ms, base), r.cpu_ms, per(r.cpu_ms, base_cpu),
                r.samples, static_cast<double>(r.bytes) / 1e6);
  }
  std::printf("(ns/sample: the case's time less 'stream only', per sample; cpu: the calling thread's CPU time)\n");
  if (with_run) {
    // Interleaved (bare, CSV, MCAP, bare, ...) so a noisy moment hits all three alike.
    const int runs = std::max(3, repeat / 2);
    std::vector<double> bare, csv, mcap;
    for (int k = 0; k < runs; ++k) {
      bare.push_back(run_graph_once_ms("", "csv"));
      csv.push_back(run_graph_once_ms(dir + "/run_csv", "csv"));
      mcap.push_back(run_graph_once_ms(dir + "/run_mcap", "mcap"));
    }
    const double b = median(bare), c = median(csv), m = median(mcap);
    std::printf("servoflow run motor_pid.yaml (lockstep 10 s, domain 217), medians of %d: %.1f ms unrecorded, %.1f ms with "
                "--record (CSV) %.2fx, %.1f ms with --record --format mcap %.2fx\n", runs, b, c, c / b, m, m / b);
  }
  return 0;
}
