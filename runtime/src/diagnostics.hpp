#pragma once
// Errors found while loading and validating a graph. The loader keeps going after an error so the
// user sees every problem at once; each one names file:line:column, the node and the key.

#include <stdexcept>
#include <string>
#include <vector>

namespace servoflow {

struct SourceLocation {
  std::string file;  // empty = not from a file (e.g. a --set override)
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;
};

struct Diagnostic {
  SourceLocation where;
  std::string node;  // may be empty
  std::string key;   // may be empty
  std::string message;
  std::string format() const;
};

class Diagnostics {
 public:
  void error(SourceLocation where, std::string node, std::string key, std::string message);
  bool ok() const { return errors_.empty(); }
  const std::vector<Diagnostic>& errors() const { return errors_; }
  std::string format() const;  // one line per error
  void append(const Diagnostics& other);

 private:
  std::vector<Diagnostic> errors_;
};

// Thrown when a stage cannot go on; carries everything found so far.
class GraphError : public std::runtime_error {
 public:
  explicit GraphError(Diagnostics d) : std::runtime_error(d.format()), diagnostics_(std::move(d)) {}
  const Diagnostics& diagnostics() const { return diagnostics_; }

 private:
  Diagnostics diagnostics_;
};

// "did you mean" help: the candidate closest to `name` by edit distance (empty if none is close),
// and the candidates as a comma-separated list.
std::string closest_match(const std::string& name, const std::vector<std::string>& candidates);
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");
std::string valid_list(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace servoflow
