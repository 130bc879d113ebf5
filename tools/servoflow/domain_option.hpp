#pragma once
// The check of every --domain option: the ids Fast DDS 2.9's default port mapping allows.
// CLI11 reports a failed check as a usage error (exit 2).

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <string>

namespace servoflow::tools {

inline CLI::Validator domain_range() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        char* end = nullptr;
        long d = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || d < 0 || d > 232)
          return "DDS domain '" + v + "' is out of range: valid ids are 0..232 (Fast DDS's default port mapping has "
                 "no ports for higher ids)";
        return "";
      },
      "0..232");
}

}  // namespace servoflow::tools
