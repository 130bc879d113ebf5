#pragma once
// A child process with its stdout and stderr on pipes, for the HIL tests and the benchmark. Every
// wait polls the pipes with a deadline: no sleeps, and a hung child fails the test instead of
// hanging it.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

extern char** environ;

namespace servoflow::test {

inline std::int64_t mono_ms() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000 + ts.tv_nsec / 1000000;
}

class Process {
 public:
  explicit Process(const std::vector<std::string>& args) {
    int out[2], err[2];
    if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&fa, err[1], STDERR_FILENO);
    std::vector<std::string> all = args;
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&fa);
    close(out[1]);
    close(err[1]);
    out_fd_ = out[0];
    err_fd_ = err[0];
    fcntl(out_fd_, F_SETFL, O_NONBLOCK);
    fcntl(err_fd_, F_SETFL, O_NONBLOCK);
  }
  ~Process() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (out_fd_ >= 0) close(out_fd_);
    if (err_fd_ >= 0) close(err_fd_);
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  const std::string& out() const { return out_; }
  const std::string& err() const { return err_; }

  // Waits until `done()` holds, reading both pipes; false on timeout or when both pipes closed first.
  template <class Pred> bool wait_until(Pred done, int timeout_ms) {
    const std::int64_t deadline = mono_ms() + timeout_ms;
    while (!done()) {
      if (out_fd_ < 0 && err_fd_ < 0) return false;
      const std::int64_t left = deadline - mono_ms();
      if (left <= 0) return false;
      pump(static_cast<int>(left));
    }
    return true;
  }
  bool wait_for_stdout_line(std::string& line, int timeout_ms) {
    if (!wait_until([&] { return out_.find('\n') != std::string::npos; }, timeout_ms)) return false;
    line = out_.substr(0, out_.find('\n'));
    return true;
  }
  bool wait_for_stderr(const std::string& text, int timeout_ms, std::size_t from = 0) {
    return wait_until([&] { return err_.find(text, from) != std::string::npos; }, timeout_ms);
  }
  // Reads to end of file on both pipes, then reaps. Exit code, 128 + signal, or -1 on timeout
  // (the child is then killed).
  int wait_exit(int timeout_ms) {
    if (!wait_until([&] { return out_fd_ < 0 && err_fd_ < 0; }, timeout_ms)) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      reaped_ = true;
      return -1;
    }
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  void signal(int s) { kill(pid_, s); }

 private:
  void pump(int timeout_ms) {
    pollfd p[2] = {{out_fd_, POLLIN, 0}, {err_fd_, POLLIN, 0}};
    if (poll(p, 2, timeout_ms) <= 0) return;
    drain(out_fd_, out_);
    drain(err_fd_, err_);
  }
  static void drain(int& fd, std::string& into) {
    if (fd < 0) return;
    char buf[4096];
    while (true) {
      const ssize_t n = read(fd, buf, sizeof buf);
      if (n > 0) {
        into.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) {  // end of file
        close(fd);
        fd = -1;
      }
      return;
    }
  }

  pid_t pid_ = -1;
  int out_fd_ = -1, err_fd_ = -1;
  bool reaped_ = false;
  std::string out_, err_;
};

}  // namespace servoflow::test
