// `--executor slurm`: the pending runs as one Slurm job array, each task a batch worker (the
// same `servoflow experiment FILE --out DIR --worker` the local executor starts) reading its run
// names from a file. Only a shared file system is needed: the tasks write runs/<name>/ under DIR
// like any worker, and this process follows the job with squeue and reads the results from there.
// DIR/slurm/job-<k>/ keeps each submission: job.sh, task-<i>.txt (its runs), task-<i>.out (its
// output), job.yaml (the job id). A run without a result.yaml when the job has left the queue
// (a task killed, a node lost) is reported; --resume submits such runs again.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "experiment_executors.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace servoflow::experiment {

namespace {

volatile sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }

// Runs a command, returns its exit code and its stdout (and its stderr when `merge`, else none).
int capture(const std::vector<std::string>& cmd, std::string& out, bool merge = true) {
  int fds[2];
  if (pipe(fds) != 0) return -1;
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
  if (merge) posix_spawn_file_actions_adddup2(&fa, fds[1], STDERR_FILENO);
  else posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, "/dev/null", O_WRONLY, 0);  // sacct's "accounting disabled"
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<std::string> args = cmd;
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0].c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  out.clear();
  if (rc != 0) {
    close(fds[0]);
    out = std::strerror(rc);
    return -1;
  }
  char buf[4096];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// The first free DIR/slurm/job-<k>, absolute: the tasks start in DIR, not here.
fs::path new_job_dir(const fs::path& out) {
  for (int k = 1;; ++k) {
    fs::path d = fs::absolute(out).lexically_normal() / "slurm" / ("job-" + std::to_string(k));
    if (!fs::exists(d)) {
      fs::create_directories(d);
      return d;
    }
  }
}

// job.sh and one task-<i>.txt per batch; returns the number of tasks.
std::size_t write_job(const ExecutorContext& c, const std::vector<RunState*>& pending, const fs::path& job) {
  const std::size_t batch = static_cast<std::size_t>(std::max(1, c.o.batch));
  const std::size_t tasks = (pending.size() + batch - 1) / batch;
  for (std::size_t t = 0; t < tasks; ++t) {
    std::ofstream f(job / ("task-" + std::to_string(t) + ".txt"));
    for (std::size_t i = t * batch; i < std::min(pending.size(), (t + 1) * batch); ++i) f << pending[i]->run->name << "\n";
  }
  std::string cmd = quoted(c.exe);
  for (const auto& a : worker_arguments(c.o, true)) cmd += " " + quoted(a);  // tasks start in DIR
  std::ofstream sh(job / "job.sh");
  sh << "#!/bin/sh\n# servoflow experiment " << c.x.name << ": one batch of runs per array task\n"
     << "exec " << cmd << " < " << quoted((job / "task-").string()) << "\"$SLURM_ARRAY_TASK_ID\".txt\n";
  sh.close();
  fs::permissions(job / "job.sh", fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
  return tasks;
}

std::string submit(const ExecutorContext& c, const fs::path& job, std::size_t tasks) {
  std::vector<std::string> cmd{"sbatch", "--parsable", "--job-name=servoflow-" + c.x.name,
                               "--array=0-" + std::to_string(tasks - 1), "--output=" + (job / "task-%a.out").string(),
                               "--chdir=" + fs::absolute(c.out).string()};
  if (!c.o.partition.empty()) cmd.push_back("--partition=" + c.o.partition);
  cmd.push_back((job / "job.sh").string());
  std::string out;
  const int rc = capture(cmd, out);
  if (rc != 0)
    throw std::runtime_error(rc < 0 ? "cannot run sbatch (" + out + "): install slurm-client, or use --executor local"
                                    : "sbatch failed (exit " + std::to_string(rc) + "): " + trim(out));
  std::string id = trim(out);
  id = id.substr(0, id.find(';'));  // "12345;cluster"
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: " + trim(out));
  return id;
}

// Tasks of the job still in the queue (pending or running); -1 when squeue fails.
long queued_tasks(const std::string& id) {
  std::string out;
  if (capture({"squeue", "-h", "-r", "-j", id, "-o", "%i %T"}, out, false) != 0) return -1;
  long n = 0;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (!trim(line).empty()) ++n;
  return n;
}

// Array task -> "STATE exit" from sacct (with accounting) or scontrol (while the controller
// remembers the job); empty when neither says.
std::map<std::string, std::string> task_states(const std::string& id) {
  std::map<std::string, std::string> states;
  std::string out;
  if (capture({"sacct", "-n", "-P", "-X", "-j", id, "-o", "JobID,State,ExitCode"}, out, false) == 0) {
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
      auto a = line.find('|'), b = line.rfind('|'), u = line.find('_');
      if (a == std::string::npos || u == std::string::npos || u > a) continue;
      states[line.substr(u + 1, a - u - 1)] = line.substr(a + 1, b - a - 1) + " exit " + line.substr(b + 1);
    }
    if (!states.empty()) return states;
  }
  if (capture({"scontrol", "show", "job", "-o", id}, out, false) != 0) return states;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    auto field = [&](const std::string& key) {
      auto p = line.find(key + "=");
      if (p == std::string::npos) return std::string();
      p += key.size() + 1;
      return line.substr(p, line.find(' ', p) - p);
    };
    if (!field("ArrayTaskId").empty()) states[field("ArrayTaskId")] = field("JobState") + " exit " + field("ExitCode");
  }
  return states;
}

}  // namespace

bool run_slurm(const ExecutorContext& c, std::vector<RunState>& runs) {
  std::vector<RunState*> pending;
  for (auto& r : runs)
    if (r.status == RunStatus::pending) pending.push_back(&r);
  if (pending.empty()) return true;
  const fs::path job = new_job_dir(c.out);
  const std::size_t tasks = write_job(c, pending, job);
  const std::string id = submit(c, job, tasks);
  std::ofstream(job / "job.yaml") << "job_id: " << id << "\ntasks: " << tasks << "\nruns: " << pending.size() << "\n";
  std::fprintf(stderr, "submitted Slurm job %s: %zu runs in %zu array tasks of up to %d (%s)\n", id.c_str(), pending.size(),
               tasks, std::max(1, c.o.batch), job.c_str());
  for (auto* r : pending) r->status = RunStatus::running;

  struct sigaction sa {}, old_int {}, old_term {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  g_stop = 0;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  std::size_t done = 0, failed = 0;
  count_states(runs, done, failed);
  Progress progress(c.o.progress && isatty(STDERR_FILENO), c.x.name, runs.size(), done);
  int squeue_failures = 0;
  while (!g_stop) {
    const long queued = queued_tasks(id);
    for (auto* r : pending)  // a result.yaml is the run's last act
      if (r->status == RunStatus::running && fs::exists(run_dir(c.out, *r->run) / "result.yaml")) r->status = RunStatus::ok;
    count_states(runs, done, failed);
    progress.show(done, failed, queued > 0 ? "; " + std::to_string(queued) + " tasks queued or running" : "");
    if (queued == 0 || (queued < 0 && ++squeue_failures > 5)) break;
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(c.o.poll_s);
    while (!g_stop && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  progress.finish();
  if (g_stop) {
    std::string out;
    capture({"scancel", id}, out);
    std::fprintf(stderr, "interrupted: cancelled Slurm job %s; --resume makes the runs it did not finish\n", id.c_str());
  }
  const auto states = task_states(id);
  const std::size_t batch = static_cast<std::size_t>(std::max(1, c.o.batch));
  for (std::size_t i = 0; i < pending.size(); ++i) {
    RunState& r = *pending[i];
    if (fs::exists(run_dir(c.out, *r.run) / "result.yaml")) {
      r.status = RunStatus::ok;  // ok or failed: the summary reads which
      continue;
    }
    const std::string task = std::to_string(i / batch);
    auto st = states.find(task);
    r.status = g_stop ? RunStatus::interrupted : RunStatus::failed;
    r.result.exit_code = kExitError;
    r.result.message = "no result: Slurm task " + id + "_" + task + (st != states.end() ? " ended " + st->second : " ended") +
                       " without making this run; see " + (job / ("task-" + task + ".out")).string() +
                       " (--resume submits it again)";
  }
  return !g_stop;
}

}  // namespace servoflow::experiment
