#pragma once
// The filters' common part: an analog design (components/filters/analog_filter.hpp) discretised
// by Tustin at the block's period, prewarped at the design frequency unless `prewarp` says
// otherwise, one DigitalFilter per channel and field. `initial: input` starts every filter at
// the DC equilibrium of its first sample (no start transient), `zero` from rest. Ports `in`,
// `out` (see signal_block.hpp) in `unit`; nothing is published before the input has data.

#include <string>
#include <vector>

#include "../common/signal_block.hpp"
#include "filters/digital_filter.hpp"

namespace servoflow {

enum class FilterStart { kZero, kInput };

class FilterBlock : public SignalBlock {
 public:
  void configure(ConfigureContext& ctx) override {
    const double fp = prewarp_hz_ < 0 ? design_frequency() : prewarp_hz_;
    const filters::DigitalFilter f = filters::discretise(design(), ctx.period(), fp);
    filters_.assign(static_cast<std::size_t>(fields() * channels_), f);
    declare_signal_ports(ctx, unit_, "signal to filter", "filtered signal");
  }
  void activate() override {
    for (auto& f : filters_) f.reset();
    started_ = false;
  }
  Status step(const StepContext&) override {
    const bool first = !started_;
    started_ = each_field([&](int field, const ChannelVector& x, ChannelVector& y) {
      for (Eigen::Index i = 0; i < x.size(); ++i) {
        filters::DigitalFilter& f = filters_[static_cast<std::size_t>(field * channels_ + i)];
        if (first && start_ == FilterStart::kInput) f.set_steady_state(x[i]);
        y[i] = f.step(x[i]);
      }
    }) || started_;
    return Status::ok();
  }

 protected:
  // The analog filter, from the bound parameters (throws std::invalid_argument on bad ones).
  virtual filters::AnalogFilter design() const = 0;
  // Where the response is matched exactly when `prewarp` is not given [Hz].
  virtual double design_frequency() const = 0;

  // channels, message, unit, prewarp, initial.
  void add_filter_params(ParamSchema& s) {
    add_signal_params(s);
    s.add("unit", &unit_, "unit of the signal (in and out)").non_empty();
    s.add("prewarp", &prewarp_hz_, "frequency matched exactly by Tustin; -1 = the design frequency, 0 = none", "Hz")
        .range(-1, 1e12);
    s.add_enum("initial", &start_, {{"zero", FilterStart::kZero}, {"input", FilterStart::kInput}},
               "zero: start from rest; input: at the DC equilibrium of the first sample");
  }

 private:
  std::string unit_ = "1";
  double prewarp_hz_ = -1.0;
  FilterStart start_ = FilterStart::kZero;
  bool started_ = false;
  std::vector<filters::DigitalFilter> filters_;
};

// filters.low_pass and filters.high_pass: order 1 at `cutoff`, or order 2 at the natural
// frequency `cutoff` with `damping`; design() picks the section.
class OrderTwoFilterBlock : public FilterBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_filter_params(s);
    s.add("order", &order_, "1 or 2", "1").range(1, 2);
    s.add("cutoff", &cutoff_hz_, "corner (order 1) or natural (order 2) frequency", "Hz").positive().finite();
    s.add("damping", &damping_, "zeta of the second-order section (0.7071: Butterworth)", "1").positive().finite();
  }

 protected:
  double design_frequency() const override { return cutoff_hz_; }
  int order_ = 1;
  double cutoff_hz_ = 10.0;
  double damping_ = 0.7071067811865476;
};

}  // namespace servoflow
