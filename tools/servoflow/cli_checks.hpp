#pragma once
// The checks every verb's options share, so that a bad value is a usage error (exit 2) that says
// what was expected before anything runs. CLI11 prefixes the message with the option's name;
// checks run only on values that were given, so "not given" keeps each option's default.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace servoflow::tools {

namespace detail {
// The whole text as a finite number, else false.
inline bool parse_number(const std::string& v, double& out) {
  char* end = nullptr;
  out = std::strtod(v.c_str(), &end);
  return !v.empty() && *end == '\0' && std::isfinite(out);
}
}  // namespace detail

// A finite number > 0 (durations, gains, amplitudes, steps). `what` names the unit: "seconds".
inline CLI::Validator positive(const std::string& what) {
  return CLI::Validator(
      [what](std::string& v) -> std::string {
        double x = 0;
        if (!detail::parse_number(v, x) || !(x > 0)) return "'" + v + "' is not valid: expected " + what + " > 0";
        return "";
      },
      "> 0");
}

// A finite number >= 0.
inline CLI::Validator non_negative(const std::string& what) {
  return CLI::Validator(
      [what](std::string& v) -> std::string {
        double x = 0;
        if (!detail::parse_number(v, x) || !(x >= 0)) return "'" + v + "' is not valid: expected " + what + " >= 0";
        return "";
      },
      ">= 0");
}

// A whole number in lo..hi.
inline CLI::Validator whole_in(long lo, long hi, const std::string& what) {
  return CLI::Validator(
      [=](std::string& v) -> std::string {
        char* end = nullptr;
        const long x = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || x < lo || x > hi)
          return "'" + v + "' is not valid: expected " + what + ", a whole number " + std::to_string(lo) + ".." +
                 std::to_string(hi);
        return "";
      },
      std::to_string(lo) + ".." + std::to_string(hi));
}

// An output file whose folder exists (it is not created: a typo in a path should not make one).
inline CLI::Validator in_existing_folder() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        std::filesystem::path folder = std::filesystem::path(v).parent_path();
        if (folder.empty()) folder = ".";
        std::error_code ec;
        if (std::filesystem::is_directory(folder, ec)) return "";
        return "'" + v + "': the folder '" + folder.string() + "' does not exist (create it first)";
      },
      "FILE in an existing folder");
}

// Every --domain option: the ids Fast DDS 2.9's default port mapping allows.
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
