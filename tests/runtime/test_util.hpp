#pragma once
// Helpers for runtime tests: CSV reading and running the servoflow binary as a child process.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace servoflow::test {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

inline Csv read_csv(const std::filesystem::path& file) {
  Csv c;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return c;
  std::stringstream h(line);
  for (std::string f; std::getline(h, f, ',');) c.header.push_back(f);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string f; std::getline(s, f, ',');) row.push_back(std::stod(f));
    c.rows.push_back(std::move(row));
  }
  return c;
}

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A child process running `servoflow ARGS...` (or another program), its stderr on a pipe.
class Child {
 public:
  // stdout goes to `stdout_file` when given (read it after wait()), else it is inherited.
  explicit Child(const std::vector<std::string>& args, const std::string& stdout_file = "") {
    spawn(SERVOFLOW_BINARY, args, stdout_file);
  }
  struct Program {
    std::string path;
  };
  Child(const Program& program, const std::vector<std::string>& args, const std::string& stdout_file = "") {
    spawn(program.path, args, stdout_file);
  }
  ~Child() {
    if (pid_ > 0 && !waited_) {
      kill(pid_, SIGKILL);
      wait();
    }
    if (err_fd_ >= 0) close(err_fd_);
  }
  // Reads stderr until `text` appears (true) or the child closes it (false). Blocks; no sleeps.
  bool wait_for(const std::string& text) {
    char buf[512];
    while (err_.find(text) == std::string::npos) {
      ssize_t n = read(err_fd_, buf, sizeof buf);
      if (n <= 0) return false;
      err_.append(buf, static_cast<std::size_t>(n));
    }
    return true;
  }
  void signal(int s) {
    if (pid_ > 0 && !waited_) kill(pid_, s);
  }
  int wait() {
    wait_for("\x01never\x01");  // drain stderr to EOF
    if (pid_ <= 0) return 127;  // could not be started
    int status = 0;
    waitpid(pid_, &status, 0);
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  // wait(), but a child that has not closed stderr within `timeout` is killed (returns 128 + 9).
  int wait(std::chrono::milliseconds timeout) {
    auto until = std::chrono::steady_clock::now() + timeout;
    char buf[512];
    while (err_fd_ >= 0) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      pollfd p{err_fd_, POLLIN, 0};
      if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) == 0) {
        signal(SIGKILL);
        break;
      }
      ssize_t n = read(err_fd_, buf, sizeof buf);
      if (n <= 0) break;
      err_.append(buf, static_cast<std::size_t>(n));
    }
    return wait();
  }
  const std::string& err() const { return err_; }

 private:
  void spawn(const std::string& program, const std::vector<std::string>& args, const std::string& stdout_file) {
    int fds[2];
    if (pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    if (!stdout_file.empty()) {
      // Its folder may not exist yet when this is the first test of a clean build to write there.
      std::error_code ec;
      std::filesystem::create_directories(std::filesystem::path(stdout_file).parent_path(), ec);
      posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, stdout_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    std::vector<std::string> all{program};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, program.c_str(), &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    err_fd_ = fds[0];
  }

  pid_t pid_ = -1;
  int err_fd_ = -1;
  bool waited_ = false;
  std::string err_;
};

}  // namespace servoflow::test
