#pragma once
// Ziegler-Nichols tuning (Ziegler & Nichols 1942; Astrom & Hagglund, "PID Controllers", 1995):
// the rules, the analysis of the experiments they need, and the search for the ultimate gain.
// Pure std: the caller runs the experiments (a simulated plant in a test, a whole servoflow graph
// in `servoflow tune`) and hands over sampled signals.
//
// Gains are in the parallel form every servoflow PID uses, u = kp e + ki Int(e) + kd de/dt, with
// ki = kp / Ti and kd = kp Td, in the caller's units (output unit per input unit, per unit*s, per
// unit/s). Functions throw std::invalid_argument on bad input (non-positive Ku, Pu, lag, slope;
// signals of different lengths or too short); they allocate (vectors of peaks) and are not meant
// for a control step.

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace servoflow::control {

enum class ZnController { kP, kPI, kPID };
const char* zn_controller_name(ZnController c);  // "P", "PI", "PID"

struct ZnGains {
  double kp = 0.0;
  double ki = 0.0;  // kp / ti, 0 without an integral
  double kd = 0.0;  // kp * td
  double ti = std::numeric_limits<double>::infinity();  // s
  double td = 0.0;                                      // s
};

// Ultimate-sensitivity rules: P kp = 0.5 Ku; PI 0.45 Ku, Ti = Pu / 1.2; PID 0.6 Ku, Ti = Pu / 2,
// Td = Pu / 8.
ZnGains zn_ultimate_gains(double ku, double pu, ZnController type);

// Transient-response (reaction-curve) rules in Ziegler and Nichols' own terms: R the steepest
// slope of the output per unit of input step (1/s times output per input), L the apparent dead
// time, a = R L: P kp = 1 / a; PI 0.9 / a, Ti = 3 L; PID 1.2 / a, Ti = 2 L, Td = L / 2. For a
// first-order-plus-dead-time model K e^{-Ls} / (T s + 1), R = K / T. Working with R rather than
// K / T keeps the rule valid for integrating plants (a motor's angle under a duty step), whose
// response never settles.
ZnGains zn_reaction_gains(double slope_per_unit_input, double lag, ZnController type);

// Relay experiment (Astrom & Hagglund 1984): a relay of amplitude d (output half-swing) makes the
// loop oscillate with amplitude a (input half peak-to-peak) at about the ultimate period; the
// describing function of the relay gives Ku = 4 d / (pi a). Pass the fundamental's amplitude
// (OscillationAnalysis::fundamental_amplitude) for the estimate the describing function means; the
// peak amplitude includes the harmonics and underestimates Ku (16 % for a FOPDT with L/T = 1/3).
double relay_ultimate_gain(double relay_amplitude, double oscillation_amplitude);

// ---------------------------------------------------------------------------------------------
// Reaction curve: a step of size du applied at t_step to an open loop, the output y(t) recorded.

enum class ReactionFit {
  kTangent,   // the tangent at the inflection (steepest slope): L where it meets the baseline,
              // L + T where it meets the final value (integrating plants: L and R only)
  kTwoPoint,  // FOPDT through the 28.3 % and 63.2 % points (Smith): T = 1.5 (t63 - t28),
              // L = t63 - T; needs a settled response
};

struct ReactionCurve {
  ReactionFit method = ReactionFit::kTangent;
  double baseline = 0.0;        // mean output before the step
  double final_value = std::numeric_limits<double>::quiet_NaN();  // settled responses only
  bool settled = false;         // the slope over the last tenth is below 5 % of the steepest
  double slope = 0.0;           // steepest output slope (output per s), smoothed
  double t_inflection = 0.0;    // where it occurs (s, absolute)
  double y_inflection = 0.0;
  double reaction_rate = 0.0;   // R = slope / du
  double lag = 0.0;             // L (s)
  double gain = std::numeric_limits<double>::quiet_NaN();           // K = (final - baseline) / du, settled only
  double time_constant = std::numeric_limits<double>::quiet_NaN();  // T (s), settled only
  double a() const { return reaction_rate * lag; }
};

// t ascending (s), y the output; smoothing_s: width of the local least-squares line that gives the
// slope (<= 0: 1 % of the post-step span, at least 3 samples), which keeps encoder quantisation
// out of the steepest slope. Throws when the output does not move in the step's direction.
ReactionCurve fit_reaction_curve(const std::vector<double>& t, const std::vector<double>& y, double t_step, double du,
                                 ReactionFit method = ReactionFit::kTangent, double smoothing_s = 0.0);

// ---------------------------------------------------------------------------------------------
// Oscillation of a recorded signal (the loop error under P control, or the relay loop's input).

struct OscillationOptions {
  double from = -std::numeric_limits<double>::infinity();  // analysis window, s
  double to = std::numeric_limits<double>::infinity();
  // An extreme counts once the signal has come back from it by more than this band: the larger of
  // min_band and band_fraction times the largest |y - mean| in the window (rejects quantisation).
  double min_band = 0.0;
  double band_fraction = 0.02;
  int skip = 2;  // extremes dropped at the start (the excitation's transient, not the loop's mode)
  // An oscillation whose largest half amplitude stays below this is noise (a quantised loop
  // limit-cycling at a count or two): decay_ratio 0, as for a decayed one.
  double min_amplitude = 0.0;
};

struct OscillationAnalysis {
  std::vector<double> extreme_times;   // alternating maxima and minima, after `skip`
  std::vector<double> extreme_values;
  std::vector<double> half_amplitudes;  // |v[k+1] - v[k]| / 2
  int cycles = 0;                       // full periods seen (extremes after skip, minus 1, / 2)
  double period = std::numeric_limits<double>::quiet_NaN();  // mean time between same-sign extremes
  // Amplitude ratio per period, exp(2 b) with b the least-squares slope of log(half amplitude)
  // per half cycle: < 1 decaying, > 1 growing, 0 when the signal settled within the band before
  // two full cycles were seen (a decayed loop), NaN for an empty window.
  double decay_ratio = std::numeric_limits<double>::quiet_NaN();
  double amplitude = 0.0;               // mean of the last (up to 4) half peak-to-peak amplitudes
  // Amplitude of the fundamental (Fourier coefficient over the last, up to 4, whole periods at their
  // own period): what the describing function of a relay predicts, without the
  // harmonics a square-wave drive leaves in a peak (0 when there is no period).
  double fundamental_amplitude = 0.0;
  double band = 0.0;                    // the band used
  bool oscillating() const { return cycles >= 2; }
};

OscillationAnalysis analyze_oscillation(const std::vector<double>& t, const std::vector<double>& y,
                                        const OscillationOptions& options = {});

// ---------------------------------------------------------------------------------------------
// The ultimate gain by experiment: raise kp (bracketing by `factor`, then geometric bisection)
// until the decay ratio of the error oscillation reaches 1.

struct LoopTrial {
  double kp = 0.0;
  OscillationAnalysis oscillation;
  bool diverged = false;  // the run faulted or blew up: counts as unstable
  std::string note;       // why (for the log)
  bool unstable() const { return diverged || (oscillation.decay_ratio >= 1.0); }
};

struct UltimateSearchOptions {
  double initial_kp = 1.0;
  double kp_min = 1e-3;
  double kp_max = 1e3;
  double factor = 2.0;       // bracketing step
  double tolerance = 0.01;   // stop when kp_unstable / kp_stable - 1 <= tolerance
  int max_trials = 40;
};

struct UltimateSearchResult {
  bool found = false;
  double ku = std::numeric_limits<double>::quiet_NaN();
  double pu = std::numeric_limits<double>::quiet_NaN();
  double kp_stable = std::numeric_limits<double>::quiet_NaN();    // largest kp seen decaying
  double kp_unstable = std::numeric_limits<double>::quiet_NaN();  // smallest kp seen growing
  std::vector<LoopTrial> trials;  // in the order they ran
  std::string message;            // when !found: what range was tried and what was seen
};

// run(kp) performs one experiment and returns its trial (kp filled in by the caller or not);
// progress(trial, index) is called after each. Ku is interpolated where the log decay ratio crosses
// 0 between the bracket's ends (geometric mean when one end has no finite ratio); Pu is the period
// at the unstable end (the oscillation that is closest to sustained and best formed), or at the
// stable end when the unstable one has no period (a run that blew up at once).
using LoopExperiment = std::function<LoopTrial(double kp)>;
UltimateSearchResult find_ultimate_gain(const LoopExperiment& run, const UltimateSearchOptions& options,
                                        const std::function<void(const LoopTrial&, int)>& progress = {});

}  // namespace servoflow::control
