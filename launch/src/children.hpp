#pragma once
// The launcher's child processes: started with fork/exec, their stdout and
// stderr read through one pipe each, stopped together. A child dies with the
// launcher (PR_SET_PDEATHSIG), so none outlives it even on a crash.

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace mhm::launch {

struct ProcessSpec {
  std::string name;    // "linear_element/2": the prefix of its lines
  std::string binary;  // full path
  std::vector<std::string> args;
};

struct Child {
  ProcessSpec spec;
  pid_t pid{-1};
  int out_fd{-1};                  // its stdout and stderr; -1 once closed
  std::string partial;             // output after the last newline
  std::optional<int> wait_status;  // set once reaped
};

// A line a child printed, or a note that it ended.
struct Line {
  std::string name;
  std::string text;
};

class Children {
 public:
  Children() = default;
  ~Children();  // stops whatever still runs
  Children(const Children&) = delete;
  Children& operator=(const Children&) = delete;

  // Starts one child; the error names the binary and why exec failed.
  std::optional<std::string> start(const ProcessSpec& spec);

  // Waits up to `timeout` for output or exits; returns the complete lines.
  // Exits show in exited() afterwards.
  std::vector<Line> poll(std::chrono::milliseconds timeout, int extra_fd = -1, bool* extra_ready = nullptr);
  // Children reaped since the last call.
  std::vector<const Child*> exited();

  // SIGTERM to the children `which` selects, SIGKILL after `grace` to what
  // is left of them; reaps them. Meanwhile every child's lines are read.
  std::vector<Line> stop(std::chrono::milliseconds grace, const std::function<bool(const Child&)>& which);
  // stop() for all; closes every pipe.
  std::vector<Line> stop_all(std::chrono::milliseconds grace);
  bool all_gone() const;
  const std::vector<Child>& all() const { return children_; }

 private:
  void read_from(Child& c, std::vector<Line>& out);
  void reap(std::vector<Line>& out);
  std::vector<Child> children_;
  std::vector<std::size_t> newly_exited_;
};

// "exit code 3", "killed by signal 9".
std::string describe_wait_status(int status);

}  // namespace mhm::launch
