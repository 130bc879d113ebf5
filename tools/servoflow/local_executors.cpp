// The executors on this machine: one process per run, and batch workers fed over pipes (plus
// the worker itself). See experiment_executors.hpp.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <deque>
#include <iostream>
#include <map>

#include "experiment_executors.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace servoflow::experiment {

int load_and_plan(const ExperimentOptions& o, ExperimentSpec& x, std::vector<PlannedRun>& plan);

namespace {

volatile sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }

// SIGINT and SIGTERM set g_stop (no SA_RESTART: a blocking wait returns) for the scope's life.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

struct Child {
  pid_t pid = -1;
  int in = -1, out = -1;  // our ends: its stdin, its stdout
};

// Starts exe args... with stdin and stdout on pipes (when asked) and stdout+stderr to `log`
// otherwise; stderr always to `log`.
Child spawn(const std::string& exe, const std::vector<std::string>& args, const fs::path& log, bool pipes, std::string& error) {
  std::vector<std::string> all{exe};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  int to_child[2] = {-1, -1}, from_child[2] = {-1, -1};
  if (pipes && (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0)) {
    error = std::string("pipe: ") + std::strerror(errno);
    return {};
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (pipes) {
    posix_spawn_file_actions_adddup2(&fa, to_child[0], STDIN_FILENO);
    posix_spawn_file_actions_adddup2(&fa, from_child[1], STDOUT_FILENO);
  } else {
    posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  }
  Child c;
  const int rc = posix_spawn(&c.pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (pipes) {
    close(to_child[0]);
    close(from_child[1]);
    c.in = to_child[1];
    c.out = from_child[0];
  }
  if (rc != 0) {
    error = "cannot start " + exe + ": " + std::strerror(rc);
    if (pipes) close(c.in), close(c.out);
    return {};
  }
  return c;
}

int exit_code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

}  // namespace

void count_states(const std::vector<RunState>& runs, std::size_t& done, std::size_t& failed) {
  done = failed = 0;
  for (const auto& r : runs) {
    if (r.status == RunStatus::ok || r.status == RunStatus::failed) ++done;
    if (r.status == RunStatus::failed) ++failed;
  }
}

std::vector<std::string> worker_arguments(const ExperimentOptions& o, bool absolute) {
  auto path = [&](const std::string& p) { return absolute ? fs::absolute(p).lexically_normal().string() : p; };
  std::vector<std::string> a{"experiment", path(o.file), "--out", path(o.out_dir), "--worker"};
  for (const auto& s : o.sets) a.insert(a.end(), {"--set", s});
  if (!o.recordings.empty()) a.insert(a.end(), {"--recordings", o.recordings});
  if (o.samples > 0) a.insert(a.end(), {"--samples", std::to_string(o.samples)});
  return a;
}

// ---- one process per run -------------------------------------------------------------------

bool run_processes(const ExecutorContext& c, std::vector<RunState>& runs) {
  StopSignals signals;
  std::size_t done = 0, failed = 0;
  count_states(runs, done, failed);
  Progress progress(c.o.progress && isatty(STDERR_FILENO), c.x.name, runs.size(), done);
  const int jobs = std::max(1, c.o.jobs);
  std::vector<bool> slot_busy(static_cast<std::size_t>(jobs), false);
  std::map<pid_t, std::pair<RunState*, int>> running;  // pid -> run, slot
  std::size_t next = 0;
  bool interrupted = false;
  progress.show(done, failed);
  while (true) {
    if (g_stop && !interrupted) {
      interrupted = true;
      for (auto& [pid, r] : running) kill(pid, SIGINT);  // the terminal may have sent it already
    }
    while (!interrupted && static_cast<int>(running.size()) < jobs && next < runs.size()) {
      RunState& r = runs[next++];
      if (r.status != RunStatus::pending) continue;
      const int slot = static_cast<int>(std::find(slot_busy.begin(), slot_busy.end(), false) - slot_busy.begin());
      const fs::path dir = run_dir(c.out, *r.run);
      std::error_code ec;
      fs::remove_all(dir, ec);
      fs::create_directories(dir, ec);
      RunSettings s = c.settings;
      s.dds = true;
      s.domain = c.o.domain + slot;
      const auto args = run_arguments(c.x, *r.run, dir, s);
      {
        std::FILE* f = std::fopen((dir / "servoflow.log").c_str(), "w");
        if (f) std::fprintf(f, "# %s\n", shell_command(args).c_str()), std::fclose(f);
      }
      std::string error;
      std::vector<std::string> child_args = args;
      const fs::path log = dir / "servoflow.log";
      Child ch = spawn(c.exe, child_args, log, false, error);
      if (ch.pid < 0) {
        r.status = RunStatus::failed;
        r.result.message = error;
        continue;
      }
      r.status = RunStatus::running;
      running[ch.pid] = {&r, slot};
      slot_busy[static_cast<std::size_t>(slot)] = true;
    }
    if (running.empty()) break;
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    RunState& r = *it->second.first;
    slot_busy[static_cast<std::size_t>(it->second.second)] = false;
    running.erase(it);
    const int code = exit_code_of(status);
    if (interrupted) {
      r.status = RunStatus::interrupted;
    } else {
      const fs::path dir = run_dir(c.out, *r.run);
      std::FILE* f = fs::exists(dir / "run.yaml") ? std::fopen((dir / "run.yaml").c_str(), "a") : nullptr;
      if (f) {
        std::fputs(study_yaml(c.x, *r.run).c_str(), f);
        std::fclose(f);
      }
      r.result = finish_run(c.x, *r.run, dir, code, "completed", c.settings);
      r.status = r.result.status;
    }
    count_states(runs, done, failed);
    progress.show(done, failed);
  }
  progress.finish();
  return !interrupted;
}

// ---- the batch worker -----------------------------------------------------------------------

int run_worker(const ExperimentOptions& o) {
  ExperimentSpec x;
  std::vector<PlannedRun> plan;
  if (int rc = load_and_plan(o, x, plan); rc != kExitOk) return rc;
  std::map<std::string, const PlannedRun*> by_name;
  for (const auto& p : plan) by_name[p.name] = &p;
  RunSettings s;
  s.keep = x.recordings;
  s.record_topics = needed_topics(x);
  s.dds = o.observe;
  s.domain = o.domain;
  RunSession session;
  StopSignals signals;
  std::string name;
  while (!g_stop && std::getline(std::cin, name)) {
    if (name.empty()) continue;
    auto it = by_name.find(name);
    if (it == by_name.end()) {
      std::printf("error %s no such run in %s\n", name.c_str(), o.file.c_str());
      std::fflush(stdout);
      continue;
    }
    const RunResult r = run_in_session(session, x, *it->second, o.out_dir, s);
    std::printf("done %s %s\n", name.c_str(), status_name(r.status));
    std::fflush(stdout);
    if (r.status == RunStatus::interrupted) return kExitError;
  }
  return g_stop ? kExitError : kExitOk;
}

// ---- batch workers on this machine ----------------------------------------------------------

namespace {

struct Worker {
  Child child;
  RunState* current = nullptr;
  std::string buffer;  // its stdout, up to the next newline
  bool alive = true;
};

void feed(Worker& w, std::deque<RunState*>& queue) {
  if (w.child.in < 0) return;
  if (queue.empty()) {
    close(w.child.in);  // end of input: the worker exits after its run
    w.child.in = -1;
    return;
  }
  w.current = queue.front();
  queue.pop_front();
  w.current->status = RunStatus::running;
  const std::string line = w.current->run->name + "\n";
  if (write(w.child.in, line.data(), line.size()) != static_cast<ssize_t>(line.size())) w.current->status = RunStatus::pending;
}

// "done NAME STATUS" lines; returns false at end of file.
bool read_lines(Worker& w, std::deque<RunState*>& queue) {
  char buf[4096];
  const ssize_t n = read(w.child.out, buf, sizeof buf);
  if (n < 0) return errno == EINTR || errno == EAGAIN;
  if (n == 0) return false;
  w.buffer.append(buf, static_cast<std::size_t>(n));
  for (std::size_t nl; (nl = w.buffer.find('\n')) != std::string::npos;) {
    const std::string line = w.buffer.substr(0, nl);
    w.buffer.erase(0, nl + 1);
    if (!w.current) continue;
    if (line.rfind("done ", 0) == 0) {
      const std::string status = line.substr(line.rfind(' ') + 1);
      w.current->status = status == "ok" ? RunStatus::ok : status == "failed" ? RunStatus::failed : RunStatus::interrupted;
    } else {
      w.current->status = RunStatus::failed;
      w.current->result.message = line;
    }
    w.current = nullptr;
    feed(w, queue);
  }
  return true;
}

}  // namespace

bool run_local(const ExecutorContext& c, std::vector<RunState>& runs) {
  StopSignals signals;
  std::deque<RunState*> queue;
  for (auto& r : runs)
    if (r.status == RunStatus::pending) queue.push_back(&r);
  std::size_t done = 0, failed = 0;
  count_states(runs, done, failed);
  Progress progress(c.o.progress && isatty(STDERR_FILENO), c.x.name, runs.size(), done);
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, c.o.jobs)), queue.size());
  std::vector<Worker> workers(n);
  std::error_code ec;
  fs::create_directories(c.out / "logs", ec);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::string> args = worker_arguments(c.o, false);  // the same working folder
    if (c.o.observe) args.insert(args.end(), {"--observe", "--domain", std::to_string(c.o.domain + static_cast<int>(i))});
    std::string error;
    const fs::path log = c.out / "logs" / ("worker-" + std::to_string(i) + ".log");
    fs::remove(log, ec);
    workers[i].child = spawn(c.exe, args, log, true, error);
    if (workers[i].child.pid < 0) {
      std::fprintf(stderr, "error: %s\n", error.c_str());
      workers[i].alive = false;
      continue;
    }
    feed(workers[i], queue);
  }
  bool interrupted = false;
  progress.show(done, failed);
  while (true) {
    std::vector<pollfd> fds;
    std::vector<Worker*> owners;
    for (auto& w : workers)
      if (w.alive) fds.push_back({w.child.out, POLLIN, 0}), owners.push_back(&w);
    if (fds.empty()) break;
    if (g_stop && !interrupted) {
      interrupted = true;  // the terminal sent SIGINT to the workers too; a SIGTERM came to us only
      for (auto* w : owners) kill(w->child.pid, SIGINT);
      queue.clear();
    }
    const int ready = poll(fds.data(), fds.size(), 500);
    if (ready < 0 && errno != EINTR) break;
    for (std::size_t i = 0; i < fds.size() && ready > 0; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = *owners[i];
      if (read_lines(w, queue)) continue;
      w.alive = false;  // end of its output: it has exited
      int status = 0;
      waitpid(w.child.pid, &status, 0);
      close(w.child.out);
      if (w.child.in >= 0) close(w.child.in);
      if (w.current) {  // it died during a run, which has no result.yaml: --resume makes it again
        w.current->status = interrupted ? RunStatus::interrupted : RunStatus::failed;
        w.current->result.message = "the batch worker ended (exit " + std::to_string(exit_code_of(status)) +
                                    ") during this run; see " + (c.out / "logs").string();
      }
    }
    count_states(runs, done, failed);
    progress.show(done, failed);
  }
  progress.finish();
  for (auto* r : queue) r->status = RunStatus::pending;
  return !interrupted;
}

}  // namespace servoflow::experiment
