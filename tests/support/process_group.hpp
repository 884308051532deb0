#pragma once
// Child processes of a test that cannot outlive it: each child dies with the
// test process (PR_SET_PDEATHSIG), all share one process group, and the
// group is stopped (SIGTERM, then SIGKILL) and reaped when the object goes,
// whatever the test's outcome.
// A process stopped by SIGTERM or SIGINT (stop_all, or signal()) must end
// with exit code 0: any other end fails the running test, naming the
// process, how it ended and its log. A process the test killed (SIGKILL,
// SIGQUIT, SIGABRT, SIGSEGV) or that ended before it was stopped is the
// test's to judge.

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "logs.hpp"

namespace mhm::testing {

struct ChildExit {
  int code{-1};  // exit code, or -1 when killed by a signal
  int signal{0};
};

class ProcessGroup {
 public:
  explicit ProcessGroup(std::string log_dir) : log_dir_(std::move(log_dir)) {}
  ~ProcessGroup() { stop_all(); }
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts `binary args...`; its stdout and stderr go to log_dir/name.log.
  pid_t start(const std::string& name, const std::string& binary, const std::vector<std::string>& args);
  // True while the named process runs (false when it exited or never started).
  bool running(const std::string& name);
  // Sends `sig` to one process.
  void signal(const std::string& name, int sig);
  // How the named process ended, once it has, within `within`.
  std::optional<ChildExit> wait_exit(const std::string& name, std::chrono::milliseconds within);
  // SIGTERM to the group (and SIGCONT, for a process the test froze),
  // SIGKILL to what is left after `grace` (which fails the test), reap all.
  void stop_all(std::chrono::milliseconds grace = std::chrono::milliseconds(5000));

  std::string log_path(const std::string& name) const { return log_dir_ + "/" + name + ".log"; }
  const std::string& log_dir() const { return log_dir_; }

 private:
  struct Child {
    std::string name;
    pid_t pid{-1};
    bool reaped{false};
    ChildExit exit{};       // once reaped
    bool stopped{false};    // sent SIGTERM or SIGINT: must end with exit code 0
    bool test_kill{false};  // killed by the test: its end is the test's to judge
  };
  Child* find(const std::string& name);
  bool reap(Child& c, bool block);

  std::string log_dir_;
  pid_t group_{0};
  std::vector<Child> children_;
};

// Runs a command to its end (killed after `timeout`), capturing its output.
struct CommandResult {
  int code{-1};
  std::string out;
  std::string err;
};
CommandResult run_command(const std::string& binary, const std::vector<std::string>& args,
                          const std::string& scratch_dir, std::chrono::seconds timeout = std::chrono::seconds(30));
// mhmctl with `args` (its domain and transport among them), run to its end.
CommandResult run_mhmctl(const std::vector<std::string>& args, const std::string& scratch_dir,
                         std::chrono::seconds timeout = std::chrono::seconds(30));

// Domain id for a test: derived from its name and the pid, in 1..232, so
// parallel tests (and other sessions' tests) rarely meet.
int domain_for(const std::string& test_name);

}  // namespace mhm::testing
