#include "process_group.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace mhm::testing {
namespace {

using Clock = std::chrono::steady_clock;

// In the child: die with the parent, join the group, redirect, exec.
[[noreturn]] void exec_child(pid_t parent, pid_t group, const std::string& out_path, const std::string& err_path,
                             const std::string& binary, const std::vector<std::string>& args) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(126);  // the parent died before prctl
  ::setpgid(0, group);
  const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  const int err = err_path == out_path ? out : ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (out >= 0) ::dup2(out, 1);
  if (err >= 0) ::dup2(err, 2);
  std::vector<std::string> owned{binary};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(binary.c_str(), argv.data());
  ::_exit(127);
}

pid_t spawn(pid_t group, const std::string& out_path, const std::string& err_path, const std::string& binary,
            const std::vector<std::string>& args) {
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) exec_child(parent, group, out_path, err_path, binary, args);
  ::setpgid(pid, group == 0 ? pid : group);  // also in the parent: no race with kill
  return pid;
}

// The last lines of a log, for a failure message.
std::string tail_of(const std::string& text, std::size_t lines = 15) {
  std::size_t at = text.size();
  for (std::size_t n = 0; n <= lines; ++n) {
    if (at == 0) return text;
    const auto nl = text.rfind('\n', at - 1);
    if (nl == std::string::npos) return text;
    at = nl;
  }
  return text.substr(at + 1);
}

}  // namespace

pid_t ProcessGroup::start(const std::string& name, const std::string& binary, const std::vector<std::string>& args) {
  const pid_t pid = spawn(group_, log_path(name), log_path(name), binary, args);
  if (group_ == 0) group_ = pid;
  children_.push_back({name, pid, false});
  return pid;
}

ProcessGroup::Child* ProcessGroup::find(const std::string& name) {
  // The newest of that name: a relaunched process replaces the one it follows.
  for (auto c = children_.rbegin(); c != children_.rend(); ++c) {
    if (c->name == name) return &*c;
  }
  return nullptr;
}

bool ProcessGroup::reap(Child& c, bool block) {
  if (c.reaped) return true;
  int status = 0;
  if (::waitpid(c.pid, &status, block ? 0 : WNOHANG) != c.pid) return false;
  c.reaped = true;
  c.exit = WIFEXITED(status) ? ChildExit{WEXITSTATUS(status), 0} : ChildExit{-1, WTERMSIG(status)};
  if (c.stopped && !c.test_kill && c.exit.code != 0) {
    ADD_FAILURE() << c.name << " (pid " << c.pid << ") did not end cleanly when stopped: "
                  << (c.exit.signal != 0 ? std::string("killed by signal ") + std::to_string(c.exit.signal) + " (" +
                                               ::strsignal(c.exit.signal) + ")"
                                         : "exit code " + std::to_string(c.exit.code))
                  << "; its log: " << log_path(c.name) << "\n"
                  << tail_of(read_text(log_path(c.name)));
  }
  return true;
}

std::optional<ChildExit> ProcessGroup::wait_exit(const std::string& name, std::chrono::milliseconds within) {
  Child* c = find(name);
  if (c == nullptr) return std::nullopt;
  const auto deadline = Clock::now() + within;
  while (!reap(*c, false)) {
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return c->exit;
}

bool ProcessGroup::running(const std::string& name) {
  Child* c = find(name);
  return c != nullptr && !reap(*c, false);
}

void ProcessGroup::signal(const std::string& name, int sig) {
  Child* c = find(name);
  if (c == nullptr || c->reaped) return;
  if (sig == SIGTERM || sig == SIGINT) c->stopped = true;
  if (sig == SIGKILL || sig == SIGQUIT || sig == SIGABRT || sig == SIGSEGV) c->test_kill = true;
  ::kill(c->pid, sig);
}

void ProcessGroup::stop_all(std::chrono::milliseconds grace) {
  if (group_ == 0) return;
  // Who ended before the stop is not judged here.
  for (auto& c : children_)
    if (!reap(c, false)) c.stopped = true;
  ::kill(-group_, SIGTERM);
  ::kill(-group_, SIGCONT);
  const auto deadline = Clock::now() + grace;
  const auto all_reaped = [&] {
    bool all = true;
    for (auto& c : children_) all = reap(c, false) && all;
    return all;
  };
  while (!all_reaped() && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (auto& c : children_) {
    if (!c.reaped && !c.test_kill)
      ADD_FAILURE() << c.name << " (pid " << c.pid << ") did not end within " << grace.count()
                    << " ms of SIGTERM (killed); its log: " << log_path(c.name) << "\n"
                    << tail_of(read_text(log_path(c.name)));
    c.test_kill = true;  // the SIGKILL below is ours, said once above
  }
  ::kill(-group_, SIGKILL);
  for (auto& c : children_) reap(c, true);
  group_ = 0;
}

CommandResult run_command(const std::string& binary, const std::vector<std::string>& args,
                          const std::string& scratch_dir, std::chrono::seconds timeout) {
  static int counter = 0;
  const std::string stem = scratch_dir + "/cmd" + std::to_string(++counter);
  const pid_t pid = spawn(0, stem + ".out", stem + ".err", binary, args);
  const auto deadline = Clock::now() + timeout;
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) != pid) {
    if (Clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  CommandResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(stem + ".out");
  r.err = read_text(stem + ".err");
  return r;
}

CommandResult run_mhmctl(const std::vector<std::string>& args, const std::string& scratch_dir,
                         std::chrono::seconds timeout) {
#ifdef MHM_MHMCTL_BIN
  return run_command(MHM_MHMCTL_BIN, args, scratch_dir, timeout);
#else
  (void)args, (void)scratch_dir, (void)timeout;
  return CommandResult{.code = 127, .out = "", .err = "mhmctl is not built"};
#endif
}

int domain_for(const std::string& test_name) {
  const std::size_t h = std::hash<std::string>{}(test_name) ^ (static_cast<std::size_t>(::getpid()) * 2654435761u);
  // 1..199: domains 200 and up are the fixed ones of the agent and launcher
  // tests, which must never meet a plant of another test.
  return 1 + static_cast<int>(h % 199);
}

}  // namespace mhm::testing
