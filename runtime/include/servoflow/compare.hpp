#pragma once
// Two recordings compared topic by topic and field by field (`servoflow compare A B`): B - A at
// every pair of samples with the same time stamp (the k-th sample at a stamp pairs with the other
// side's k-th, so a driver's final safe-state sample pairs with its own), the largest and RMS
// difference, the first time the difference is beyond the field's tolerance, and the samples,
// fields and topics one side has and the other does not. Not part of the plugin SDK.
//
// A difference is beyond tolerance when |B - A| > abs + rel * |A|. NaN equals NaN and an
// infinity equals the same infinity; any other pair with a NaN or an infinity differs by +inf.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "servoflow/recording_source.hpp"

namespace servoflow {

struct Tolerance {
  double abs = 0;
  double rel = 0;
};

// One --tol: FIELD=ABS[,REL]. FIELD is a field (position.0), a field name without its channel
// (position: every channel), either one after a topic and a colon (/motor/plant_state:position),
// or * (everything). The most specific rule that matches wins (topic, then a channel); among
// equals the last one given. Fields no rule matches have tolerance 0: any difference counts.
struct ToleranceRule {
  std::string text;   // as given, for messages
  std::string topic;  // "" = any topic
  std::string field;  // "*" = any field
  Tolerance tol;
  bool matches(const std::string& topic, const std::string& field) const;
  int specificity() const;  // higher wins
};
// Throws std::invalid_argument saying what was expected.
ToleranceRule parse_tolerance(const std::string& text);

struct CompareOptions {
  std::vector<std::string> topics;        // empty: every topic of either recording
  std::vector<ToleranceRule> tolerances;
  // A holds a subset of B's samples (a decimated golden recording): samples of B at stamps A
  // does not have are not counted as missing. Samples of A that B lacks still are.
  bool subset = false;
  bool keep_series = false;               // fill FieldDiff::t_ns and diff (for plots)
};

struct FieldDiff {
  std::string field;
  Tolerance tol;
  std::string rule;                       // the --tol that set tol, "" for the default 0
  double max_abs = 0;                     // max |B - A|
  std::int64_t max_at_ns = 0;             // where (the first such sample)
  double rms = 0;                         // sqrt(mean((B - A)^2)) over the paired samples
  std::size_t beyond = 0;                 // paired samples beyond tolerance
  std::optional<std::int64_t> first_beyond_ns;
  std::vector<std::int64_t> t_ns;         // keep_series: every paired sample's stamp
  std::vector<double> diff;               // keep_series: B - A there
};

struct TopicDiff {
  std::string topic;
  bool in_a = true, in_b = true;          // false: the topic was not recorded on that side
  std::size_t rows_a = 0, rows_b = 0, paired = 0;
  std::size_t missing_in_b = 0;           // samples of A with no partner in B
  std::size_t missing_in_a = 0;           // samples of B with no partner in A (not counted with subset)
  std::optional<std::int64_t> first_missing_in_b_ns, first_missing_in_a_ns;
  std::vector<std::string> fields_only_a, fields_only_b;
  std::vector<FieldDiff> fields;          // the fields both have, in A's order

  bool failed() const;
  // The earliest stamp at which this topic differs (beyond tolerance or a missing sample).
  std::optional<std::int64_t> first_divergence_ns() const;
};

struct Comparison {
  std::vector<TopicDiff> topics;          // sorted by name
  bool failed() const;
};

// Throws RecordingError (unreadable files, a topic asked for that neither side has) and
// std::invalid_argument (a --tol that matches no compared field).
Comparison compare_recordings(const RecordingSource& a, const RecordingSource& b, const CompareOptions& options);

// One pair of topics (for tests and for callers that hold the data already).
TopicDiff compare_topic(const TopicRecording& a, const TopicRecording& b, const CompareOptions& options);

}  // namespace servoflow
