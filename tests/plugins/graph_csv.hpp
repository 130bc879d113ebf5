#pragma once
// A recorded topic as the graph tests read it: the time stamps as written (exact decimals of
// integer ns, so two topics are joined on the text) and as numbers, and column name -> values.
// Parsed here, independently of the runtime's own reader (servoflow/recording.hpp).

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace servoflow::test {

struct GraphCsv {
  std::vector<std::string> t_text;
  std::vector<double> t;
  std::map<std::string, std::vector<double>> col;
  const std::vector<double>& at(const std::string& name) const {
    auto it = col.find(name);
    if (it == col.end()) throw std::runtime_error("no column " + name);
    return it->second;
  }
  double v(const std::string& name, std::size_t row) const { return at(name)[row]; }
};

inline GraphCsv read_graph_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  GraphCsv csv;
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream s(line);
    for (std::string item; std::getline(s, item, ',');) names.push_back(item);
  }
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string item;
    for (std::size_t i = 0; std::getline(s, item, ','); ++i) {
      if (i == 0) {
        csv.t_text.push_back(item);
        csv.t.push_back(std::stod(item));
      } else {
        csv.col[names.at(i)].push_back(std::stod(item));
      }
    }
  }
  return csv;
}

}  // namespace servoflow::test
