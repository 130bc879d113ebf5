#include "diagnostics.hpp"

#include <algorithm>
#include <sstream>

namespace servoflow {

std::string Diagnostic::format() const {
  std::ostringstream s;
  if (!where.file.empty()) {
    s << where.file;
    if (where.line > 0) s << ':' << where.line << ':' << where.column;
  } else {
    s << "<command line>";
  }
  s << ": error: ";
  if (!node.empty()) s << "node '" << node << "': ";
  if (!key.empty()) s << "key '" << key << "': ";
  s << message;
  return s.str();
}

void Diagnostics::error(SourceLocation where, std::string node, std::string key, std::string message) {
  errors_.push_back(Diagnostic{std::move(where), std::move(node), std::move(key), std::move(message)});
}

std::string Diagnostics::format() const {
  std::string out;
  for (const auto& e : errors_) out += e.format() + "\n";
  if (errors_.size() > 1) out += std::to_string(errors_.size()) + " errors\n";
  return out;
}

void Diagnostics::append(const Diagnostics& other) {
  errors_.insert(errors_.end(), other.errors_.begin(), other.errors_.end());
}

static std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closest_match(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(name, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

std::string join(const std::vector<std::string>& items, const std::string& separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? separator : "") + items[i];
  return out;
}

std::string valid_list(const std::string& name, const std::vector<std::string>& candidates) {
  std::string out;
  std::string near = closest_match(name, candidates);
  if (!near.empty()) out += "did you mean '" + near + "'? ";
  out += candidates.empty() ? "there are none" : "valid: " + join(candidates);
  return out;
}

}  // namespace servoflow
