// `servoflow replay`: a lockstep run of motor_pid replayed with nodes replaced by their own
// recordings is reproduced byte for byte; a controller with halved gains replayed open loop on
// the recorded plant commands exactly half (PID is linear in its gains and halving is exact in
// binary floating point), checked with the compare code; and bad recordings get clear errors.
// DDS domains 133-135 (the recorded runs; replays publish nothing).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "servoflow/compare.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;

namespace {

const std::string kMotorPid = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/examples/motor_pid.yaml";
const std::string kTwoLink = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/two_link/hybrid.yaml";

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "replay" / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

// A 1.2 s lockstep run of motor_pid: the cosine move starts at 0.5 s, so every block acts.
fs::path record_motor_pid(const std::string& name, int domain) {
  fs::path dir = out_dir(name);
  test::Child c({"run", kMotorPid, "--duration", "1.2", "--domain", std::to_string(domain), "--record", dir.string(),
                 "--no-progress"});
  EXPECT_EQ(c.wait(), 0) << c.err();
  return dir;
}

struct Result {
  int rc;
  std::string err;
};

Result replay(const std::vector<std::string>& args) {
  std::vector<std::string> all{"replay"};
  all.insert(all.end(), args.begin(), args.end());
  all.push_back("--no-progress");
  test::Child c(all);
  const int rc = c.wait();
  return {rc, c.err()};
}

std::vector<std::string> csvs(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(Replay, LockstepRunWithNodesReplacedByTheirRecordingIsReproducedByteForByte) {
  const fs::path a = record_motor_pid("bytes/a", 133);
  ASSERT_EQ(csvs(a).size(), 6u);
  // Each set of replaced nodes: the plant (10 kHz, a feedback loop opened at its input), the
  // driver (its final safe-state sample comes from the recording too), controller and
  // estimator together, and the source.
  const std::vector<std::vector<std::string>> sets{{"plant"}, {"driver"}, {"pid", "estimator"}, {"trajectory"}};
  int k = 0;
  for (const auto& set : sets) {
    const fs::path b = out_dir("bytes/b" + std::to_string(k++));
    std::vector<std::string> args{a.string(), kMotorPid, "--record", b.string()};
    for (const auto& n : set) {
      args.push_back("--replace");
      args.push_back(n);
    }
    const Result r = replay(args);
    ASSERT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.err.find("replay: replaced: " + set.front()), std::string::npos) << r.err;
    ASSERT_EQ(csvs(b), csvs(a));
    for (const auto& f : csvs(a)) EXPECT_EQ(test::slurp(b / f), test::slurp(a / f)) << f << " replacing " << set.front();
  }
  // The replaced node really is not run: a driver's recording scaled by 1/2 is what the replay
  // applies (every stamp, seq and value), and the plant, which runs, answers it differently.
  const fs::path scaled = out_dir("bytes/scaled");
  fs::copy(a, scaled);
  {
    const TopicRecording v = read_topic(a.string(), "/motor/voltage");
    std::ofstream out(scaled / "motor.voltage.csv");
    out << "t,seq,value.0\n";
    for (std::size_t i = 0; i < v.rows(); ++i) {
      char row[96];
      std::snprintf(row, sizeof row, "%lld.%09lld,%llu,%.17g\n", static_cast<long long>(v.t_ns[i] / 1000000000),
                    static_cast<long long>(v.t_ns[i] % 1000000000), static_cast<unsigned long long>(v.seq[i]),
                    v.values[0][i] / 2);
      out << row;
    }
  }
  const fs::path b = out_dir("bytes/from_scaled");
  ASSERT_EQ(replay({scaled.string(), kMotorPid, "--replace", "driver", "--record", b.string()}).rc, 0);
  const TopicRecording fed = read_topic(scaled.string(), "/motor/voltage"), got = read_topic(b.string(), "/motor/voltage");
  EXPECT_EQ(got.t_ns, fed.t_ns);
  EXPECT_EQ(got.seq, fed.seq);
  EXPECT_EQ(got.values, fed.values);
  EXPECT_NE(test::slurp(b / "motor.plant_state.csv"), test::slurp(a / "motor.plant_state.csv"));

  // The plant read the voltage the running driver computes: the output says the loop is open.
  const Result r = replay({a.string(), kMotorPid, "--replace", "plant"});
  EXPECT_NE(r.err.find("open loop: plant read /motor/voltage (now from driver)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is not re-simulated"), std::string::npos) << r.err;
}

TEST(Replay, ControllerWithHalvedGainsOnTheRecordedPlantCommandsExactlyHalf) {
  const fs::path a = record_motor_pid("half/a", 134);
  const fs::path b = out_dir("half/b");
  const Result r = replay({a.string(), kMotorPid, "--replace", "plant", "--set", "pid.kp=75", "--set", "pid.ki=25",
                           "--set", "pid.kd=1.5", "--record", b.string()});
  ASSERT_EQ(r.rc, 0) << r.err;

  // max |u|, where, and the RMS of a recorded column (the driver's has its final safe-state 0).
  struct Stats {
    double max = 0, rms = 0;
    std::int64_t at = 0;
  };
  auto stats = [&](const std::string& topic) {
    const TopicRecording r = read_topic(a.string(), topic);
    const std::vector<double>& v = r.column("value.0");
    Stats s;
    double sum_sq = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (std::fabs(v[i]) > s.max) {
        s.max = std::fabs(v[i]);
        s.at = r.t_ns[i];
      }
      sum_sq += v[i] * v[i];
    }
    s.rms = std::sqrt(sum_sq / static_cast<double>(v.size()));
    return s;
  };
  const TopicRecording u = read_topic(a.string(), "/motor/command");
  const std::vector<double>& cmd = u.column("value.0");
  const Stats su = stats("/motor/command");
  // Unsaturated (|u| < 24 V) so that the clamp and the anti-windup do not act: linear in the gains.
  ASSERT_GT(su.max, 1.0);
  ASSERT_LT(su.max, 24.0);

  CompareOptions o;
  const Comparison c = compare_recordings(open_recording(a.string()), open_recording(b.string()), o);
  ASSERT_EQ(c.topics.size(), 6u);
  for (const auto& d : c.topics) {
    EXPECT_EQ(d.missing_in_a + d.missing_in_b, 0u) << d.topic;
    const bool commanded = d.topic == "/motor/command" || d.topic == "/motor/voltage";
    for (const auto& f : d.fields) {
      if (!commanded) {
        // The recorded plant is fed, and the estimator and trajectory compute what they did.
        EXPECT_EQ(f.max_abs, 0.0) << d.topic << " " << f.field;
        continue;
      }
      // B - A = u/2 - u = -u/2 (Sterbenz: exact); the driver applies the command unchanged.
      const Stats s = stats(d.topic);
      EXPECT_EQ(f.max_abs, s.max / 2) << d.topic;
      EXPECT_EQ(f.max_at_ns, s.at) << d.topic;
      EXPECT_EQ(f.rms, s.rms / 2) << d.topic;
    }
  }
  // The CLI says the same, with the first divergence where the PID first commands anything.
  test::Child cli({"compare", a.string(), b.string(), "--tol", "value=0,0.49"}, (b.parent_path() / "c.txt").string());
  EXPECT_EQ(cli.wait(), 1) << cli.err();
  std::size_t first = 0;
  while (first < cmd.size() && cmd[first] == 0) ++first;
  ASSERT_LT(first, cmd.size());
  char at[64];
  std::snprintf(at, sizeof at, "at t = %.9g s", static_cast<double>(u.t_ns[first]) * 1e-9);
  const std::string text = test::slurp(b.parent_path() / "c.txt");
  EXPECT_NE(text.find(std::string("first divergence: /motor/command value.0 ") + at), std::string::npos) << text;
  // |d| / |A| = 0.5 exactly: within a relative tolerance of 0.5.
  test::Child ok({"compare", a.string(), b.string(), "--tol", "value=0,0.5"});
  EXPECT_EQ(ok.wait(), 0) << ok.err();
}

TEST(Replay, BadRecordingsAreRefusedWithWhatIsMissing) {
  const fs::path a = record_motor_pid("bad/a", 135);
  {
    // Only some topics recorded: the plant's sensors, which the estimator reads, are missing.
    const fs::path part = out_dir("bad/part");
    test::Child c({"run", kMotorPid, "--duration", "0.1", "--domain", "135", "--record", part.string(), "--record-topic",
                   "/motor/plant_state", "--no-progress"});
    ASSERT_EQ(c.wait(), 0) << c.err();
    const Result r = replay({part.string(), kMotorPid, "--replace", "plant"});
    EXPECT_EQ(r.rc, 1);
    EXPECT_NE(r.err.find(part.string() + " has no topic /motor/sensors, which the replaced node 'plant' writes and estimator "
                                         "reads; recorded: /motor/plant_state"),
              std::string::npos)
        << r.err;
  }
  {
    const Result r = replay({a.string(), kTwoLink, "--replace", "plant"});
    EXPECT_EQ(r.rc, 1);
    EXPECT_NE(r.err.find(a.string() + " is a recording of graph 'motor_pid'"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not of 'two_link_hybrid'"), std::string::npos) << r.err;
  }
  {
    const Result r = replay({a.string(), kMotorPid, "--replace", "plnt"});
    EXPECT_EQ(r.rc, 1);
    EXPECT_NE(r.err.find("--replace plnt: graph 'motor_pid' has no such node"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("did you mean 'plant'?"), std::string::npos) << r.err;
  }
  {
    // Without run.yaml the graph is not known; the fields and stamps are still checked.
    const fs::path c = out_dir("bad/fields");
    fs::copy(a, c);
    fs::remove(c / "run.yaml");
    std::string text = test::slurp(c / "motor.sensors.csv");
    text.replace(0, text.find('\n'), "t,seq,load_cells.0");
    std::ofstream(c / "motor.sensors.csv") << text;
    const Result r = replay({c.string(), kMotorPid, "--replace", "plant"});
    EXPECT_EQ(r.rc, 1);
    EXPECT_NE(r.err.find("/motor/sensors was recorded with fields load_cells.0; node 'plant' port "
                         "sensors writes SensorFrame[1] with fields encoder_counts.0"),
              std::string::npos)
        << r.err;
  }
  {
    const fs::path c = out_dir("bad/stamps");
    fs::copy(a, c);
    std::ofstream(c / "motor.voltage.csv", std::ios::app) << "1.300000001,99,0\n";
    const Result r = replay({c.string(), kMotorPid, "--replace", "driver"});
    EXPECT_EQ(r.rc, 1);
    EXPECT_NE(r.err.find("t = 1.300000001 s is not an instant of graph 'motor_pid' (every 0.0001 s from 0)"),
              std::string::npos)
        << r.err;
  }
}
