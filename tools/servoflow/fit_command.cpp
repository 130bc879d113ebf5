// `servoflow fit`; see fit_command.hpp.

#include "fit_command.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "pwm_map/calibration_steps.hpp"
#include "pwm_map/pwm_tables.hpp"
#include "pwm_map/table_fit.hpp"
#include "servoflow/recording.hpp"
#include "servoflow/runner.hpp"

namespace fs = std::filesystem;

namespace servoflow::tools {
namespace {

using pwm_map::Direction;
using pwm_map::PwmRegime;

class FitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// A usage error (exit 2): the command line itself is wrong.
class FitUsage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string num(double v, int digits = 6) {
  char b[40];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

// An undefined node (a default-constructed YAML::Node is a defined null, true in a test).
YAML::Node undefined() {
  const YAML::Node empty(YAML::NodeType::Map);
  return empty["none"];
}

// The scalar, with a whole-value ${a.b} reference resolved against the run's definitions.
YAML::Node resolve(const YAML::Node& n, const YAML::Node& defs) {
  if (!n || !n.IsScalar()) return n;
  const std::string s = n.Scalar();
  if (s.size() < 4 || s.rfind("${", 0) != 0 || s.back() != '}') return n;
  std::string path = s.substr(2, s.size() - 3);
  YAML::Node cur;
  cur.reset(defs);
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (!cur || !cur.IsMap() || !cur[part]) return undefined();
    cur.reset(cur[part]);
  }
  return cur;
}

struct RunInfo {
  std::string dir;
  std::string command_topic, angle_topic;
  int channels = 0;
  double mass = 0.0, radius = 0.0, gravity = 9.81;
  double torque = 0.0;
  double unit_scale = 1.0;  // command value -> duty fraction
  int counts_per_rev = 2400;
};

double number(const YAML::Node& n, const YAML::Node& defs, const std::string& what) {
  const YAML::Node v = resolve(n, defs);
  try {
    if (v && v.IsScalar()) return v.as<double>();
  } catch (const YAML::Exception&) {
  }
  throw FitError(what + ": expected a number, found '" + (n && n.IsScalar() ? n.Scalar() : std::string("?")) + "'");
}

RunInfo read_run(const std::string& dir, const FitOptions& o) {
  RunInfo r;
  r.dir = dir;
  const std::string file = (fs::path(dir) / "run.yaml").string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw FitError(file + ": cannot read: " + e.what());
  }
  const YAML::Node defs = root["definitions"];
  const YAML::Node nodes = root["resolved"] ? root["resolved"]["nodes"] : undefined();
  if (!nodes || !nodes.IsMap()) throw FitError(file + ": no resolved graph (resolved.nodes); not a servoflow run --record folder");
  std::string sweep_name, estimator_name, names;
  YAML::Node sweep, estimator, plant;
  bool has_sweep = false, has_estimator = false, has_plant = false;
  for (auto it = nodes.begin(); it != nodes.end(); ++it) {
    const std::string name = it->first.Scalar();
    const std::string plugin = it->second["plugin"] ? it->second["plugin"].Scalar() : "";
    names += (names.empty() ? "" : ", ") + name + " (" + plugin + ")";
    if (plugin == "control.pwm_sweep") {
      if (has_sweep) throw FitError(file + ": two control.pwm_sweep nodes (" + sweep_name + ", " + name + "); one sweep per run");
      sweep.reset(it->second);
      sweep_name = name;
      has_sweep = true;
    } else if (plugin.rfind("estimator.", 0) == 0 && it->second["outputs"] && it->second["outputs"]["estimate"] && !has_estimator) {
      estimator.reset(it->second);
      has_estimator = true;
      estimator_name = name;
    } else if (plugin == "plant.drum_load") {
      plant.reset(it->second);
      has_plant = true;
    }
  }
  if (!has_sweep)
    throw FitError(dir + ": not a calibration recording: its graph has no control.pwm_sweep node (nodes: " + names +
                   "); record graphs/icasbot/calibrate.yaml");
  const YAML::Node params = sweep["params"];
  auto param = [&](const char* key) { return params ? params[key] : undefined(); };
  if (!param("load_mass"))
    throw FitError(file + ": node '" + sweep_name + "' does not set load_mass: the fit needs the hanging mass of each run (tau = r m g)");
  if (!param("drum_radius")) throw FitError(file + ": node '" + sweep_name + "' does not set drum_radius (m)");
  r.mass = number(param("load_mass"), defs, file + ": " + sweep_name + ".load_mass");
  r.radius = number(param("drum_radius"), defs, file + ": " + sweep_name + ".drum_radius");
  if (param("gravity")) r.gravity = number(param("gravity"), defs, file + ": " + sweep_name + ".gravity");
  r.torque = r.radius * r.mass * r.gravity;
  r.channels = param("channels") ? static_cast<int>(number(param("channels"), defs, file + ": " + sweep_name + ".channels")) : 6;
  if (param("unit") && resolve(param("unit"), defs).Scalar() == "%") r.unit_scale = 0.01;
  if (has_plant && plant["params"] && plant["params"]["mass"]) {
    const double pm = number(plant["params"]["mass"], defs, file + ": plant.mass");
    if (std::abs(pm - r.mass) > 1e-12)
      throw FitError(file + ": the sweep says load_mass " + num(r.mass) + " kg but the simulated plant carries " + num(pm) +
                     " kg; set both (graphs/icasbot/calibrate.yaml's load_460g variant does)");
  }
  if (!o.command_topic.empty()) r.command_topic = o.command_topic;
  else if (sweep["outputs"] && sweep["outputs"]["command"]) r.command_topic = sweep["outputs"]["command"].Scalar();
  else throw FitError(file + ": node '" + sweep_name + "' publishes no command topic; give --command");
  if (!o.angle_topic.empty()) {
    r.angle_topic = o.angle_topic;
  } else if (has_estimator) {
    r.angle_topic = estimator["outputs"]["estimate"].Scalar();
  } else {
    throw FitError(file + ": no estimator node with an `estimate` output (nodes: " + names +
                   "); give --angle TOPIC (a JointState whose position is the drum angle in rad)");
  }
  if (has_estimator && estimator["params"] && estimator["params"]["counts_per_rev"])
    r.counts_per_rev = static_cast<int>(number(estimator["params"]["counts_per_rev"], defs, file + ": " + estimator_name + ".counts_per_rev"));
  return r;
}

// Run folders under a command-line argument: the folder itself, or an experiment's runs/*/, or */.
std::vector<std::string> run_dirs(const std::string& arg) {
  if (!fs::is_directory(arg)) throw FitError(arg + ": not a folder");
  if (fs::exists(fs::path(arg) / "run.yaml")) return {arg};
  std::vector<std::string> out;
  for (const fs::path& base : {fs::path(arg) / "runs", fs::path(arg)}) {
    if (!fs::is_directory(base)) continue;
    for (const auto& e : fs::directory_iterator(base))
      if (e.is_directory() && fs::exists(e.path() / "run.yaml")) out.push_back(e.path().string());
    if (!out.empty()) break;
  }
  std::sort(out.begin(), out.end());
  if (out.empty())
    throw FitError(arg + ": no calibration recordings: expected a run folder with run.yaml (servoflow run " +
                   "graphs/icasbot/calibrate.yaml --record DIR) or an experiment output folder with runs/*/run.yaml " +
                   "(servoflow experiment graphs/icasbot/calibrate_both_loads.yaml --out DIR)");
  return out;
}

struct Notes {
  std::size_t steps = 0, truncated = 0, not_at_rest = 0, unsettled = 0;
  std::string unsettled_examples;  // the first few, for the warning
};

void measure_run(const RunInfo& run, const FitOptions& o, std::vector<pwm_map::CalibrationPoint>& points, Notes& notes) {
  TopicRecording cmd, ang;
  try {
    cmd = read_topic(run.dir, run.command_topic);
    ang = read_topic(run.dir, run.angle_topic);
  } catch (const RecordingError& e) {
    throw FitError(std::string(e.what()) + " (the calibration needs the sweep's command and the estimated drum angle)");
  }
  pwm_map::StepMeasureOptions mo;
  mo.transient_duration = o.transient;
  mo.steady_window = o.steady_window;
  mo.angle_resolution = 2.0 * M_PI / run.counts_per_rev;
  std::size_t steps_here = 0;
  for (int c = 0; c < run.channels; ++c) {
    const std::string vf = "value." + std::to_string(c), pf = "position." + std::to_string(c);
    std::vector<double> duty;
    const std::vector<double>* angle = nullptr;
    try {
      duty = cmd.column(vf);
      angle = &ang.column(pf);
    } catch (const RecordingError& e) {
      throw FitError(run.dir + ": " + e.what());
    }
    for (double& d : duty) d *= run.unit_scale;
    std::vector<pwm_map::CommandStep> steps;
    try {
      steps = pwm_map::segment_command_steps(cmd.t_ns, duty);
    } catch (const std::invalid_argument& e) {
      throw FitError(cmd.file + ": " + e.what());
    }
    for (std::size_t k = 0; k < steps.size(); ++k) {
      const auto& s = steps[k];
      if (s.truncated) {
        ++notes.truncated;
        continue;
      }
      if (!s.from_rest) {
        const bool flip = k > 0 && (steps[k - 1].duty > 0) != (s.duty > 0) && steps[k - 1].end == s.begin;
        throw FitError(cmd.file + ": " + vf + ": the step at t = " + num(s.start_ns * 1e-9) + " s (duty " + num(s.duty) +
                       ") does not start from rest: " +
                       (flip ? "the sweep mixes directions without a zero-duty rest in between"
                             : (s.begin == 0 ? "the command is non-zero at the first sample" : "the level changes without a zero-duty rest")) +
                       "; every step must start from rest (control.pwm_sweep's rest_duration)");
      }
      pwm_map::CalibrationPoint p;
      p.channel = c;
      p.torque = run.torque;
      p.source = run.dir;
      try {
        p.speeds = pwm_map::measure_step(ang.t_ns, *angle, s.start_ns * 1e-9, s.end_ns * 1e-9, s.duty, mo);
      } catch (const std::invalid_argument& e) {
        throw FitError(run.dir + ": motor " + std::to_string(c + 1) + ": " + e.what());
      }
      if (!p.speeds.at_rest_before) {
        ++notes.not_at_rest;
        continue;
      }
      // Settled: the two halves of the steady-state window agree within 2 counts per half-window.
      if (std::abs(p.speeds.settle_change) > 2.0 * mo.angle_resolution / (0.5 * o.steady_window)) {
        if (++notes.unsettled <= 3)
          notes.unsettled_examples += "\n  " + run.dir + ": motor " + std::to_string(c + 1) + ", t = " + num(p.speeds.start) +
                                      " s, duty " + num(p.speeds.duty) + ": " + num(p.speeds.steady_speed * pwm_map::kRadPerSecToRpm) +
                                      " rpm, halves differ by " + num(p.speeds.settle_change * pwm_map::kRadPerSecToRpm) + " rpm";
      }
      points.push_back(p);
      ++steps_here;
    }
  }
  notes.steps += steps_here;
  if (steps_here == 0)
    throw FitError(run.dir + ": " + run.command_topic + " holds no complete step of the sweep (" +
                   std::to_string(cmd.rows()) + " samples); was the run stopped early?");
}

struct FittedEquation {
  int channel = 0;
  Direction direction = Direction::kUp;
  PwmRegime regime = PwmRegime::kSteadyState;
  pwm_map::TableFitResult fit;
  std::size_t skipped_still = 0, skipped_fast = 0;
};

const char* regime_name(PwmRegime r) { return r == PwmRegime::kTransient ? "transient" : "steady_state"; }

std::string row(const pwm_map::PwmPolynomial& p) {
  return "[" + num(p.d, 7) + ", " + num(p.e, 7) + ", " + num(p.f, 7) + ", " + num(p.a, 7) + ", " + num(p.b, 7) + "]";
}

// Tables of a robot file (pwm_tables.<regime>.<dir>: rows [d, e, f, a, b] or [e, f, a, b]).
// "transient.up" -> one row per motor.
using Tables = std::map<std::string, std::vector<pwm_map::PwmPolynomial>>;

// A robot file's pwm_tables block; every level is checked before it is indexed (a scalar or a
// list where a map belongs is an error naming the file and line, not a YAML exception).
Tables read_tables(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw FitUsage("--compare " + file + ": cannot read: " + e.what());
  }
  auto where = [&](const YAML::Node& n) { return file + ":" + std::to_string(n.Mark().line + 1); };
  auto map_at = [&](const YAML::Node& parent, const std::string& key, const std::string& path) {
    if (!parent.IsMap()) throw FitUsage("--compare " + where(parent) + ": expected a map holding " + path);
    const YAML::Node n = parent[key];
    if (!n) throw FitUsage("--compare " + file + ": no " + path + " (graphs/icasbot/robot.yaml's format)");
    return n;
  };
  const YAML::Node t = map_at(root, "pwm_tables", "pwm_tables");
  Tables out;
  for (const char* regime : {"transient", "steady_state"})
    for (const char* dir : {"up", "down"}) {
      const std::string path = std::string("pwm_tables.") + regime + "." + dir;
      const YAML::Node rows = map_at(map_at(t, regime, std::string("pwm_tables.") + regime), dir, path);
      if (!rows.IsSequence()) throw FitUsage("--compare " + where(rows) + ": " + path + ": expected a list of rows");
      for (const auto& r : rows) {
        std::vector<double> v;
        try {
          v = r.as<std::vector<double>>();
        } catch (const YAML::Exception&) {
          throw FitUsage("--compare " + where(r) + ": expected a row of numbers [d, e, f, a, b]");
        }
        if (v.size() == 4) v.insert(v.begin(), 0.0);
        if (v.size() != 5) throw FitUsage("--compare " + where(r) + ": expected [d, e, f, a, b] or [e, f, a, b]");
        out[std::string(regime) + "." + dir].push_back({v[0], v[1], v[2], v[3], v[4]});
      }
    }
  return out;
}

using Loads = std::map<double, std::vector<std::string>>;  // tau -> the runs recorded at it

void write_steps_csv(const FitOptions& o, const std::vector<pwm_map::CalibrationPoint>& points) {
  if (o.steps_csv.empty()) return;
{
    std::ofstream f(o.steps_csv);
    if (!f) throw FitError(o.steps_csv + ": cannot write");
    f << "run,motor,torque_Nm,duty,direction,start_s,end_s,transient_rpm,steady_rpm,settle_change_rpm\n";
    for (const auto& p : points)
      f << p.source << "," << p.channel + 1 << "," << num(p.torque, 8) << "," << num(p.speeds.duty, 8) << ","
        << (p.speeds.direction > 0 ? "up" : "down") << "," << num(p.speeds.start, 10) << "," << num(p.speeds.end, 10) << ","
        << num(p.speeds.transient_speed * pwm_map::kRadPerSecToRpm, 8) << ","
        << num(p.speeds.steady_speed * pwm_map::kRadPerSecToRpm, 8) << ","
        << num(p.speeds.settle_change * pwm_map::kRadPerSecToRpm, 6) << "\n";
  }
}

void print_summary(const FitOptions& o, const std::vector<RunInfo>& runs, const Loads& loads, const Notes& notes) {
  std::printf("servoflow fit: %zu run(s), %zu loads:", runs.size(), loads.size());
  for (const auto& kv : loads) std::printf(" %s N*m (%zu run%s)", num(kv.first, 4).c_str(), kv.second.size(), kv.second.size() > 1 ? "s" : "");
  std::printf("; %zu steps measured", notes.steps);
  if (notes.truncated) std::printf(", %zu cut off by the end of a run", notes.truncated);
  if (notes.not_at_rest) std::printf(", %zu skipped (drum moving before the start)", notes.not_at_rest);
  std::printf("\n  transient = mean speed over the first %s s of a step, steady state = over its last %s s; kept %s-%s rpm\n",
              num(o.transient).c_str(), num(o.steady_window).c_str(), num(o.min_rpm).c_str(), num(o.max_rpm).c_str());
  if (notes.unsettled)
    std::fprintf(stderr, "warning: %zu steps were still accelerating in the steady-state window (the halves differ by > 2 counts); "
                 "lengthen step_duration%s\n", notes.unsettled, notes.unsettled_examples.c_str());
  if (loads.size() < 2) {
    std::string where;
    for (const auto& r : runs) where += " " + r.dir;
    throw FitError("the recordings hold one load only (tau = " + num(loads.begin()->first, 4) + " N*m:" + where +
                   "); Eqs. (16)-(17) need two: record the sweep at 200 g and 460 g (calibrate_both_loads.yaml)");
  }

}

std::vector<FittedEquation> fit_equations(const FitOptions& o, const std::vector<pwm_map::CalibrationPoint>& points,
                                          const Loads& loads, int channels) {
  pwm_map::SweepSelection sel;
  sel.max_speed_rpm = o.max_rpm;
  sel.min_speed_rpm = o.min_rpm;
  std::vector<FittedEquation> eqs;
  for (PwmRegime regime : {PwmRegime::kTransient, PwmRegime::kSteadyState})
    for (Direction dir : {Direction::kUp, Direction::kDown})
      for (int c = 0; c < channels; ++c) {
        FittedEquation e;
        e.channel = c;
        e.direction = dir;
        e.regime = regime;
        pwm_map::SelectedSweeps s;
        try {
          s = pwm_map::select_sweeps(points, c, dir, regime, sel);
        } catch (const std::invalid_argument& ex) {
          throw FitError(ex.what());
        }
        const int degree = regime == PwmRegime::kTransient ? 2 : 3;
        const std::size_t need = static_cast<std::size_t>(o.min_points > 0 ? o.min_points : degree + 1);
        const std::string what = "motor " + std::to_string(c + 1) + " " + to_string(dir) + " " + regime_name(regime);
        for (const auto& kv : loads) {
          std::size_t have = 0;
          for (const auto& sw : s.sweeps)
            if (sw.torque == kv.first) have = sw.samples.size();
          if (have < need)
            throw FitError("too few steps: " + what + " at " + num(kv.first, 4) + " N*m has " + std::to_string(have) +
                           " usable step(s), needs " + std::to_string(need) + " (" + std::to_string(s.skipped_still) +
                           " did not start, " + std::to_string(s.skipped_fast) + " beyond " + num(o.max_rpm) +
                           " rpm over both loads); widen the sweep's PWM range or lower its increment");
        }
        pwm_map::TableFitOptions fo;
        fo.speed_degree = degree;
        try {
          e.fit = pwm_map::fit_pwm_equation(s.sweeps, fo);
        } catch (const std::invalid_argument& ex) {
          throw FitError(what + ": " + ex.what());
        }
        e.skipped_still = s.skipped_still;
        e.skipped_fast = s.skipped_fast;
        eqs.push_back(e);
      }

  return eqs;
}

void print_fits(const std::vector<FittedEquation>& eqs) {
  std::printf("\n%-5s %-4s %-12s %11s %11s %10s %9s %8s %9s %12s %9s  %s\n", "motor", "dir", "regime", "d", "e", "f", "a",
              "b", "R^2", "max res [%]", "rms [%]", "points per load");
  for (const auto& e : eqs) {
    std::string per;
    for (const auto& l : e.fit.per_load) per += (per.empty() ? "" : " + ") + std::to_string(l.count);
    const auto& q = e.fit.equation;
    std::printf("%-5d %-4s %-12s %11.4e %11.4e %10.5f %9.3f %8.4f %9.6f %12.4f %9.4f  %s\n", e.channel + 1, to_string(e.direction),
                regime_name(e.regime), q.d, q.e, q.f, q.a, q.b, e.fit.r_squared, e.fit.max_abs_residual, e.fit.rms_residual,
                per.c_str());
  }

}

void write_tables(const FitOptions& o, const std::vector<RunInfo>& runs, const std::vector<FittedEquation>& eqs) {
  // The tables file.
  std::ostringstream y;
  y << "# PWM tables fitted by `servoflow fit` (Eqs. 14-17 of Korayem et al.) from\n";
  for (const auto& r : runs) y << "#   " << r.dir << "  (" << num(r.mass, 4) << " kg, tau = " << num(r.torque, 5) << " N*m)\n";
  y << "# transient: mean speed over the first " << num(o.transient) << " s of each step from rest (quadratic, d = 0);\n"
    << "# steady state: mean speed over the last " << num(o.steady_window) << " s (cubic); steps " << num(o.min_rpm)
    << "-" << num(o.max_rpm) << " rpm.\n"
    << "# Rows [d, e, f, a, b]: PWM[%] = d n^3 + e n^2 + f n + a tau + b, n in rpm, tau in N*m. Drop-in for the\n"
    << "# pwm_tables block of graphs/icasbot/robot.yaml (the anchors are the ones its `motors` map uses).\n"
    << "pwm_tables:\n";
  for (PwmRegime regime : {PwmRegime::kTransient, PwmRegime::kSteadyState}) {
    y << "  " << regime_name(regime) << ": " << (regime == PwmRegime::kTransient ? "&table2" : "&table3") << "\n";
    for (Direction dir : {Direction::kUp, Direction::kDown}) {
      y << "    " << to_string(dir) << ":\n";
      for (const auto& e : eqs)
        if (e.regime == regime && e.direction == dir) {
          std::size_t n = 0;
          for (const auto& l : e.fit.per_load) n += l.count;
          y << "      - " << row(e.fit.equation) << "   # motor " << e.channel + 1 << ": R^2 " << num(e.fit.r_squared, 6)
            << ", max residual " << num(e.fit.max_abs_residual, 3) << " %, " << n << " points\n";
        }
    }
  }
  {
    std::ofstream f(o.out);
    if (!f) throw FitError(o.out + ": cannot write");
    f << y.str();
    if (!f) throw FitError(o.out + ": write failed");
  }
  std::printf("\nwrote %s\n", o.out.c_str());

}

void print_comparison(const FitOptions& o, const Tables& ref, const std::vector<FittedEquation>& eqs, const Loads& loads,
                      int channels) {
  std::printf("\nagainst %s: max |PWM_fit - PWM_table| [%% PWM] on n = 5, 10, ..., %s rpm at tau =", o.compare.c_str(),
              num(o.max_rpm).c_str());
  for (const auto& kv : loads) std::printf(" %s", num(kv.first, 4).c_str());
  std::printf(" N*m\n%-5s %-4s %-12s %12s %10s\n", "motor", "dir", "regime", "max |dPWM|", "at n rpm");
  double worst[2] = {0.0, 0.0};
  for (const auto& e : eqs) {
    const auto& rows = ref.at(std::string(regime_name(e.regime)) + "." + to_string(e.direction));
    if (static_cast<std::size_t>(e.channel) >= rows.size())
      throw FitError(o.compare + ": pwm_tables has " + std::to_string(rows.size()) + " motors, the fit " + std::to_string(channels));
    const auto& t = rows[static_cast<std::size_t>(e.channel)];
    double m = 0.0, at = 0.0;
    for (double n = 5.0; n <= o.max_rpm + 1e-9; n += 5.0)
      for (const auto& kv : loads) {
        const double d = std::abs(e.fit.equation(n, kv.first) - t(n, kv.first));
        if (d > m) {
          m = d;
          at = n;
        }
      }
    worst[e.regime == PwmRegime::kTransient ? 0 : 1] = std::max(worst[e.regime == PwmRegime::kTransient ? 0 : 1], m);
    std::printf("%-5d %-4s %-12s %12.4f %10s\n", e.channel + 1, to_string(e.direction), regime_name(e.regime), m, num(at).c_str());
  }
  std::printf("worst: transient %.4f %% PWM, steady state %.4f %% PWM\n", worst[0], worst[1]);
}

}  // namespace

CLI::App* add_fit_command(CLI::App& app, FitOptions& o) {
  auto* c = app.add_subcommand(
      "fit", "fit the ICaSbot PWM tables (Eqs. 14-17, Tables 2 and 3) to calibration recordings (graphs/icasbot/calibrate.yaml)");
  c->footer(
      "Each DIR is a run folder (servoflow run graphs/icasbot/calibrate.yaml --record DIR) or an experiment output "
      "folder (servoflow experiment graphs/icasbot/calibrate_both_loads.yaml --out DIR); the runs together must hold "
      "two loads. Per step: transient speed = drum angle change over the first --transient s / --transient; steady "
      "state = angle change over the last --steady-window s / --steady-window (rpm). Steps slower than --min-rpm (did not "
      "start) or faster than --max-rpm (outside the fit) are skipped. Writes --out in robot.yaml's pwm_tables format.");
  c->add_option("dirs", o.dirs, "calibration recordings: run folders or experiment output folders")->required();
  c->add_option("--out,-o", o.out, "tables file to write (YAML, graphs/icasbot/robot.yaml's pwm_tables block)")->required();
  c->add_option("--command", o.command_topic, "PWM command topic (default: the control.pwm_sweep node's output, from run.yaml)");
  c->add_option("--angle", o.angle_topic, "drum angle topic, JointState position in rad (default: the estimator's estimate)");
  c->add_option("--transient", o.transient, "transient window after each start, s (Table 2: 0.2)")->check(CLI::PositiveNumber);
  c->add_option("--steady-window", o.steady_window, "steady-state window at the end of each step, s")->check(CLI::PositiveNumber);
  c->add_option("--max-rpm", o.max_rpm, "fastest step kept, rpm (Section 4.2: the fit is under 50 rpm)")->check(CLI::PositiveNumber);
  c->add_option("--min-rpm", o.min_rpm, "slower steps did not start (below the breakaway PWM) and are skipped, rpm")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--min-points", o.min_points, "fewest steps per load and equation (default: speed degree + 1)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--steps", o.steps_csv,
                "also write every measured step to this CSV (run, motor, tau, duty, transient and steady rpm: the "
                "speed-PWM profiles of the paper's Figs. 10-11)");
  c->add_option("--compare", o.compare, "a robot file whose pwm_tables the fit is compared with (PWM differences on a grid)")
      ->check(CLI::ExistingFile);
  return c;
}

// Refusals before any recording is read: a folder named twice would count its runs twice.
std::vector<std::string> distinct_run_dirs(const FitOptions& o) {
  std::vector<std::string> out;
  std::map<std::string, std::string> seen;  // canonical -> as given
  for (const auto& d : o.dirs)
    for (const auto& r : run_dirs(d)) {
      std::error_code ec;
      const std::string key = fs::weakly_canonical(r, ec).string();
      auto [it, fresh] = seen.emplace(ec ? r : key, d);
      if (!fresh) throw FitUsage("the recording " + r + " is given twice (under " + it->second + " and " + d + ")");
      out.push_back(r);
    }
  return out;
}

int run_fit(const FitOptions& o) {
  try {
    const Tables ref = o.compare.empty() ? Tables{} : read_tables(o.compare);
    std::vector<RunInfo> runs;
    for (const auto& r : distinct_run_dirs(o)) runs.push_back(read_run(r, o));
    const int channels = runs.front().channels;
    for (const auto& r : runs)
      if (r.channels != channels)
        throw FitError(r.dir + ": sweeps " + std::to_string(r.channels) + " channels, " + runs.front().dir + " " +
                       std::to_string(channels) + "; fit recordings of the same rig together");
    std::vector<pwm_map::CalibrationPoint> points;
    Notes notes;
    std::map<double, std::vector<std::string>> loads;
    for (const auto& r : runs) {
      measure_run(r, o, points, notes);
      loads[r.torque].push_back(r.dir);
    }
    write_steps_csv(o, points);
    print_summary(o, runs, loads, notes);
    const std::vector<FittedEquation> eqs = fit_equations(o, points, loads, channels);
    print_fits(eqs);
    write_tables(o, runs, eqs);
    if (!o.compare.empty()) print_comparison(o, ref, eqs, loads, channels);
    return kExitOk;
  } catch (const FitUsage& e) {
    std::fprintf(stderr, "fit: %s\n", e.what());
    return kExitUsage;
  } catch (const FitError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitError;
  }
}

}  // namespace servoflow::tools
