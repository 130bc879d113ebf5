#pragma once
// A fresh private folder under $TMPDIR (or /tmp): `prefix` plus six random characters, made by
// mkdtemp so two commands never share one. Throws std::runtime_error with the reason.

#include <stdlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace servoflow::tools {

inline std::filesystem::path make_temp_dir(const std::string& prefix) {
  std::string name = (std::filesystem::temp_directory_path() / (prefix + "XXXXXX")).string();
  if (!mkdtemp(name.data()))
    throw std::runtime_error("cannot make a temporary folder " + name + ": " + std::strerror(errno));
  return name;
}

}  // namespace servoflow::tools
