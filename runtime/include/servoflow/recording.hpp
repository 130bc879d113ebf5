#pragma once
// Reading back what `servoflow run --record DIR` wrote (the runtime owns the format, so it owns
// the reader too): one CSV per topic, `t,seq,<field>...`, t in seconds written as the exact
// decimal of an integer nanosecond stamp. Not part of the plugin SDK.
//
// TopicRecording::read() loads a whole file into memory (a 2 s run at 10 kHz is ~20k rows) and
// throws RecordingError with the file and line for anything that is not that format.
// tracking_error() joins two topics by time stamp, the rule every experiment metric and plot
// uses; see its comment.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace servoflow {

class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicRecording {
  std::string topic;                     // "/two_link/voltage" (as asked for, or from the file name)
  std::string file;                      // path of the CSV
  std::vector<std::int64_t> t_ns;        // column t, exact
  std::vector<std::uint64_t> seq;        // column seq (the writer's sample counter); empty if absent
  std::vector<std::string> fields;       // every column after t and seq: position.0, value.1, ...
  std::vector<std::vector<double>> values;  // values[field index][row]

  // Index of a field, -1 if absent.
  int field_index(const std::string& field) const;
  // The column, or throws RecordingError naming the valid fields (with a "did you mean").
  const std::vector<double>& column(const std::string& field) const;
  std::size_t rows() const { return t_ns.size(); }

  static TopicRecording read(const std::string& csv_file, const std::string& topic = "");
};

// A stamp as exact decimal seconds, trailing zeros dropped: "1.300000001", "0.0001", "2".
std::string stamp_text(std::int64_t t_ns);

// "/motor/voltage" -> "motor.voltage.csv" (the recorder's naming).
std::string topic_file_name(const std::string& topic);
// "motor.voltage.csv" -> "/motor/voltage" (a guess when a topic name itself contains dots).
std::string topic_from_file_name(const std::string& file_name);
// The topics recorded in a folder (from its *.csv names), sorted.
std::vector<std::string> recorded_topics(const std::string& dir);
// Reads dir/<topic's file>; throws RecordingError listing the topics that were recorded.
TopicRecording read_topic(const std::string& dir, const std::string& topic);

// The error e = reference - measured at every reference sample: the measured sample with the
// same time stamp or, when the topics run at different rates, the latest measured sample at or
// before the reference's time (what a zero-order hold would show). Reference samples before the
// first measured sample are skipped. t_ns are the reference's stamps.
struct ErrorSeries {
  std::vector<std::int64_t> t_ns;
  std::vector<double> error;
};
ErrorSeries tracking_error(const TopicRecording& measured, const std::string& measured_field,
                           const TopicRecording& reference, const std::string& reference_field);

}  // namespace servoflow
