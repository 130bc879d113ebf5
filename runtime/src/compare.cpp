#include "servoflow/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>

#include "diagnostics.hpp"

namespace servoflow {

namespace {

bool parse_non_negative(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return !v.empty() && *end == '\0' && std::isfinite(out) && out >= 0;
}

// |b - a| with the NaN and infinity rules of the header.
double difference(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0.0 : std::numeric_limits<double>::infinity();
  if (std::isinf(a) || std::isinf(b)) return a == b ? 0.0 : std::numeric_limits<double>::infinity();
  return b - a;
}

void note_first(std::optional<std::int64_t>& first, std::int64_t t) {
  if (!first || t < *first) first = t;
}

const ToleranceRule* rule_for(const std::vector<ToleranceRule>& rules, const std::string& topic, const std::string& field) {
  const ToleranceRule* best = nullptr;
  for (const auto& r : rules)
    if (r.matches(topic, field) && (!best || r.specificity() >= best->specificity())) best = &r;
  return best;
}

}  // namespace

bool ToleranceRule::matches(const std::string& t, const std::string& f) const {
  if (!topic.empty() && topic != t) return false;
  if (field == "*" || field == f) return true;
  // "position" matches position.0, position.1, ...: the field name before the channel index.
  return field.find('.') == std::string::npos && f.size() > field.size() && f.compare(0, field.size(), field) == 0 &&
         f[field.size()] == '.';
}

int ToleranceRule::specificity() const {
  return (topic.empty() ? 0 : 4) + (field == "*" ? 0 : field.find('.') == std::string::npos ? 1 : 2);
}

ToleranceRule parse_tolerance(const std::string& text) {
  const std::string expected = "expected FIELD=ABS[,REL] (e.g. position.0=1e-9, position=1e-9,1e-6, "
                               "/motor/plant_state:velocity=1e-6 or *=1e-12), ABS and REL numbers >= 0";
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw std::invalid_argument("--tol '" + text + "': " + expected);
  ToleranceRule r;
  r.text = text;
  std::string lhs = text.substr(0, eq), rhs = text.substr(eq + 1);
  if (const auto colon = lhs.rfind(':'); colon != std::string::npos) {
    r.topic = lhs.substr(0, colon);
    lhs = lhs.substr(colon + 1);
    if (r.topic.empty() || r.topic[0] != '/' || lhs.empty())
      throw std::invalid_argument("--tol '" + text + "': a topic starts with '/' and is followed by :FIELD; " + expected);
  }
  r.field = lhs;
  std::string abs_text = rhs, rel_text;
  if (const auto comma = rhs.find(','); comma != std::string::npos) {
    abs_text = rhs.substr(0, comma);
    rel_text = rhs.substr(comma + 1);
    if (rel_text.empty()) throw std::invalid_argument("--tol '" + text + "': nothing after the comma; " + expected);
  }
  if (!parse_non_negative(abs_text, r.tol.abs))
    throw std::invalid_argument("--tol '" + text + "': ABS '" + abs_text + "' is not a number >= 0; " + expected);
  if (!rel_text.empty() && !parse_non_negative(rel_text, r.tol.rel))
    throw std::invalid_argument("--tol '" + text + "': REL '" + rel_text + "' is not a number >= 0; " + expected);
  return r;
}

bool TopicDiff::failed() const {
  if (!in_a || !in_b || missing_in_a > 0 || missing_in_b > 0 || !fields_only_a.empty() || !fields_only_b.empty()) return true;
  return std::any_of(fields.begin(), fields.end(), [](const FieldDiff& f) { return f.beyond > 0; });
}

std::optional<std::int64_t> TopicDiff::first_divergence_ns() const {
  std::optional<std::int64_t> first;
  if (first_missing_in_a_ns) note_first(first, *first_missing_in_a_ns);
  if (first_missing_in_b_ns) note_first(first, *first_missing_in_b_ns);
  for (const auto& f : fields)
    if (f.first_beyond_ns) note_first(first, *f.first_beyond_ns);
  return first;
}

bool Comparison::failed() const {
  return std::any_of(topics.begin(), topics.end(), [](const TopicDiff& t) { return t.failed(); });
}

TopicDiff compare_topic(const TopicRecording& a, const TopicRecording& b, const CompareOptions& o) {
  TopicDiff d;
  d.topic = a.topic;
  d.rows_a = a.rows();
  d.rows_b = b.rows();
  // Fields: those both have, in A's order; the others are reported.
  std::vector<std::pair<int, int>> columns;  // (A index, B index)
  for (std::size_t i = 0; i < a.fields.size(); ++i) {
    const int j = b.field_index(a.fields[i]);
    if (j < 0) {
      d.fields_only_a.push_back(a.fields[i]);
      continue;
    }
    columns.emplace_back(static_cast<int>(i), j);
    FieldDiff f;
    f.field = a.fields[i];
    if (const ToleranceRule* r = rule_for(o.tolerances, a.topic, f.field)) {
      f.tol = r->tol;
      f.rule = r->text;
    }
    d.fields.push_back(std::move(f));
  }
  for (const auto& f : b.fields)
    if (a.field_index(f) < 0) d.fields_only_b.push_back(f);

  std::vector<double> sum_sq(d.fields.size(), 0.0);
  // Both sides are in time order: one merge. Equal stamps pair in order of appearance.
  std::size_t i = 0, j = 0;
  while (i < a.rows() || j < b.rows()) {
    if (j == b.rows() || (i < a.rows() && a.t_ns[i] < b.t_ns[j])) {
      ++d.missing_in_b;
      note_first(d.first_missing_in_b_ns, a.t_ns[i]);
      ++i;
      continue;
    }
    if (i == a.rows() || b.t_ns[j] < a.t_ns[i]) {
      if (!o.subset) {
        ++d.missing_in_a;
        note_first(d.first_missing_in_a_ns, b.t_ns[j]);
      }
      ++j;
      continue;
    }
    const std::int64_t t = a.t_ns[i];
    for (std::size_t k = 0; k < columns.size(); ++k) {
      FieldDiff& f = d.fields[k];
      const double va = a.values[static_cast<std::size_t>(columns[k].first)][i];
      const double vb = b.values[static_cast<std::size_t>(columns[k].second)][j];
      const double diff = difference(va, vb);
      const double mag = std::fabs(diff);
      if (mag > f.max_abs) {
        f.max_abs = mag;
        f.max_at_ns = t;
      }
      sum_sq[k] += diff * diff;
      const double bound = f.tol.abs + (std::isfinite(va) ? f.tol.rel * std::fabs(va) : 0.0);
      if (mag > bound) {
        ++f.beyond;
        note_first(f.first_beyond_ns, t);
      }
      if (o.keep_series) {
        f.t_ns.push_back(t);
        f.diff.push_back(diff);
      }
    }
    ++d.paired;
    ++i;
    ++j;
  }
  for (std::size_t k = 0; k < d.fields.size(); ++k)
    d.fields[k].rms = d.paired ? std::sqrt(sum_sq[k] / static_cast<double>(d.paired)) : 0.0;
  return d;
}

Comparison compare_recordings(const RecordingSource& a, const RecordingSource& b, const CompareOptions& o) {
  std::vector<std::string> topics = o.topics;
  if (topics.empty()) {
    std::set<std::string> all(a.topics.begin(), a.topics.end());
    all.insert(b.topics.begin(), b.topics.end());
    topics.assign(all.begin(), all.end());
  } else {
    std::set<std::string> both(a.topics.begin(), a.topics.end());
    both.insert(b.topics.begin(), b.topics.end());
    for (const auto& t : topics)
      if (!both.count(t))
        throw RecordingError("--topics " + t + ": recorded in neither " + a.path + " nor " + b.path + "; " +
                             valid_list(t, std::vector<std::string>(both.begin(), both.end())));
    std::sort(topics.begin(), topics.end());
    topics.erase(std::unique(topics.begin(), topics.end()), topics.end());
  }
  Comparison c;
  std::vector<std::string> in_both;
  for (const auto& t : topics) {
    if (a.has(t) && b.has(t)) {
      in_both.push_back(t);
      continue;
    }
    TopicDiff d;
    d.topic = t;
    d.in_a = a.has(t);
    d.in_b = b.has(t);
    c.topics.push_back(std::move(d));
  }
  std::vector<TopicRecording> ra = a.read(in_both), rb = b.read(in_both);
  for (std::size_t k = 0; k < in_both.size(); ++k) c.topics.push_back(compare_topic(ra[k], rb[k], o));
  std::sort(c.topics.begin(), c.topics.end(), [](const TopicDiff& x, const TopicDiff& y) { return x.topic < y.topic; });
  // A rule that matches nothing is a typo, not a pass.
  for (const auto& r : o.tolerances) {
    bool used = false;
    std::set<std::string> fields;
    for (std::size_t k = 0; k < in_both.size(); ++k)
      for (const auto& f : ra[k].fields) {
        used = used || r.matches(in_both[k], f);
        fields.insert(r.topic.empty() || r.topic == in_both[k] ? f : std::string());
      }
    fields.erase(std::string());
    if (!used)
      throw std::invalid_argument("--tol " + r.text + ": matches no compared field" +
                                  (r.topic.empty() || std::count(in_both.begin(), in_both.end(), r.topic)
                                       ? "; " + valid_list(r.field, std::vector<std::string>(fields.begin(), fields.end()))
                                       : "; topic " + r.topic + " is not compared (" + valid_list(r.topic, in_both) + ")"));
  }
  return c;
}

}  // namespace servoflow
