#pragma once
// Cells of the summary tables the experiment verb writes (summary.csv, summary.md,
// statistics.csv): one quoting rule for every table.

#include <string>

namespace servoflow::tools {

// A CSV cell: quoted when it holds a comma, a quote or a newline.
inline std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// A Markdown table cell: '|' escaped.
inline std::string md_cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

}  // namespace servoflow::tools
