#include "yaml_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>

namespace servoflow {
namespace {

// What a file that is not a regular file is, in the user's words (stat follows symlinks).
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a fifo";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The commonest YAML trap in graph files: ${ref} inside a {flow: map} must be quoted.
std::string flow_hint(const std::string& text, int line0) {
  std::istringstream in(text);
  std::string line;
  for (int i = 0; i <= line0 + 1 && std::getline(in, line); ++i)
    if (i >= line0 - 1 && line.find("${") != std::string::npos && line.find('{') < line.find("${"))
      return " (a ${...} reference inside { } must be quoted: \"${a.b}\", or use block style)";
  return "";
}

// Reads the whole file, checking first (without opening it: a fifo would block in open()) that it
// is a regular file of a sane size. On failure `why` is the sentence after the file's name.
bool read_text(const std::string& path, std::string& text, std::string& why) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    why = std::string("cannot open '") + path + "': " + (errno == ENOENT ? "no such file" : std::strerror(errno));
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    why = "cannot read '" + path + "': it is " + kind_of(st.st_mode) + ", not a YAML file";
    return false;
  }
  if (static_cast<std::uintmax_t>(st.st_size) > kMaxYamlFileBytes) {
    why = "cannot read '" + path + "': it is " + std::to_string(st.st_size) + " bytes; YAML files over " +
          std::to_string(kMaxYamlFileBytes >> 20) + " MiB are refused";
    return false;
  }
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    why = "cannot open '" + path + "': " + std::strerror(errno);
    return false;
  }
  char buffer[65536];
  text.clear();
  while (true) {
    const ssize_t n = read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      why = "cannot read '" + path + "': " + std::strerror(errno);
      close(fd);
      return false;
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > kMaxYamlFileBytes) {  // a file that grew after stat()
      why = "cannot read '" + path + "': it is over " + std::to_string(kMaxYamlFileBytes >> 20) + " MiB";
      close(fd);
      return false;
    }
  }
  close(fd);
  if (auto nul = text.find('\0'); nul != std::string::npos) {
    why = "cannot read '" + path + "': it is a binary file (a NUL byte at offset " + std::to_string(nul) +
          "), not YAML text";
    return false;
  }
  return true;
}

}  // namespace

bool load_yaml_file(const std::string& path, const SourceLocation& from, YAML::Node& doc, Diagnostics& diag) {
  std::string text, why;
  if (!read_text(path, text, why)) {
    diag.error(from, "", "", why);
    return false;
  }
  try {
    doc = YAML::Load(text);
  } catch (const YAML::ParserException& e) {  // also YAML::DeepRecursion (nesting over 2000)
    diag.error({path, e.mark.line + 1, e.mark.column + 1}, "", "", "YAML syntax: " + e.msg + flow_hint(text, e.mark.line));
    return false;
  } catch (const std::exception& e) {
    diag.error(from, "", "", "cannot parse '" + path + "': " + e.what());
    return false;
  }
  if (doc.IsNull()) {
    diag.error({path, 1, 1}, "", "", "empty file: no YAML document in '" + path + "'");
    return false;
  }
  return true;
}

}  // namespace servoflow
