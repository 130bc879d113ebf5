#pragma once
// `servoflow compare A B`: two recordings (CSV folders or MCAP), per topic and field the largest
// and RMS difference B - A, the first time it is beyond tolerance, and the samples either side
// lacks (servoflow/compare.hpp does the arithmetic). Exit 0 when every field is within its
// tolerance and nothing is missing, 1 when not (or on unreadable input), 2 for usage errors: a
// regression check for CI (tests/golden).

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace servoflow::tools {

struct CompareCommandOptions {
  std::string a, b;
  std::vector<std::string> topics;
  std::vector<std::string> tolerances;  // FIELD=ABS[,REL]
  std::string plot;                     // .png or .svg of B - A
  bool subset = false;
  bool quiet = false;                   // only what differs, and the verdict
};

CLI::App* add_compare_command(CLI::App& app, CompareCommandOptions& options);
int run_compare(const CompareCommandOptions& options);

}  // namespace servoflow::tools
