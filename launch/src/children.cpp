#include "children.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <thread>

namespace mhm::launch {

namespace {

// In the child between fork and exec: only async-signal-safe calls.
[[noreturn]] void exec_child(char* const* argv, pid_t launcher, int out_w, int err_w) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != launcher) ::_exit(127);  // the launcher died before prctl
  // Its own process group: a Ctrl-C reaches the launcher only, which then
  // stops everyone in order.
  ::setpgid(0, 0);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);  // the launcher blocks signals for its signalfd
  ::dup2(out_w, STDOUT_FILENO);
  ::dup2(out_w, STDERR_FILENO);
  ::execv(argv[0], argv);
  const int e = errno;
  [[maybe_unused]] auto n = ::write(err_w, &e, sizeof e);
  ::_exit(127);
}

}  // namespace

std::string describe_wait_status(int status) {
  if (WIFEXITED(status)) return "exit code " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) +
           ")";
  return "status " + std::to_string(status);
}

Children::~Children() { stop_all(std::chrono::milliseconds(2000)); }

std::optional<std::string> Children::start(const ProcessSpec& spec) {
  int out[2];
  int err[2];  // exec's errno comes back here; EOF means exec succeeded
  if (::pipe2(out, O_CLOEXEC) != 0 || ::pipe2(err, O_CLOEXEC) != 0) return "pipe: " + std::string(::strerror(errno));
  // Built before fork: the child of a threaded process must not allocate.
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(spec.binary.c_str()));
  for (const auto& a : spec.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t launcher = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return "fork: " + std::string(::strerror(errno));
  if (pid == 0) exec_child(argv.data(), launcher, out[1], err[1]);
  ::close(out[1]);
  ::close(err[1]);
  int child_errno = 0;
  const auto n = ::read(err[0], &child_errno, sizeof child_errno);
  ::close(err[0]);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    ::close(out[0]);
    ::waitpid(pid, nullptr, 0);
    return "cannot start " + spec.binary + ": " + ::strerror(child_errno);
  }
  ::fcntl(out[0], F_SETFL, O_NONBLOCK);
  Child c;
  c.spec = spec;
  c.pid = pid;
  c.out_fd = out[0];
  children_.push_back(std::move(c));
  return std::nullopt;
}

void Children::read_from(Child& c, std::vector<Line>& out) {
  char buf[4096];
  for (;;) {
    const auto n = ::read(c.out_fd, buf, sizeof buf);
    if (n > 0) {
      c.partial.append(buf, static_cast<std::size_t>(n));
      std::size_t nl;
      while ((nl = c.partial.find('\n')) != std::string::npos) {
        out.push_back({c.spec.name, c.partial.substr(0, nl)});
        c.partial.erase(0, nl + 1);
      }
      continue;
    }
    if (n == 0) {  // the child closed its output: it is ending
      if (!c.partial.empty()) out.push_back({c.spec.name, c.partial});
      c.partial.clear();
      ::close(c.out_fd);
      c.out_fd = -1;
    }
    return;  // EAGAIN: nothing more now
  }
}

void Children::reap(std::vector<Line>& out) {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& c = children_[i];
    if (c.wait_status) continue;
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) != c.pid) continue;
    if (c.out_fd >= 0) read_from(c, out);
    c.wait_status = status;
    newly_exited_.push_back(i);
  }
}

std::vector<Line> Children::poll(std::chrono::milliseconds timeout, int extra_fd, bool* extra_ready) {
  std::vector<pollfd> fds;
  std::vector<Child*> owners;
  for (auto& c : children_) {
    if (c.out_fd < 0) continue;
    fds.push_back({c.out_fd, POLLIN, 0});
    owners.push_back(&c);
  }
  if (extra_fd >= 0) fds.push_back({extra_fd, POLLIN, 0});
  std::vector<Line> out;
  const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  if (ready > 0) {
    for (std::size_t i = 0; i < owners.size(); ++i)
      if (fds[i].revents != 0) read_from(*owners[i], out);
    if (extra_fd >= 0 && extra_ready) *extra_ready = fds.back().revents != 0;
  }
  reap(out);
  return out;
}

std::vector<const Child*> Children::exited() {
  std::vector<const Child*> out;
  for (auto i : newly_exited_) out.push_back(&children_[i]);
  newly_exited_.clear();
  return out;
}

bool Children::all_gone() const {
  for (const auto& c : children_)
    if (!c.wait_status) return false;
  return true;
}

std::vector<Line> Children::stop(std::chrono::milliseconds grace, const std::function<bool(const Child&)>& which) {
  std::vector<Line> out;
  const auto running = [&](const Child& c) { return !c.wait_status && which(c); };
  const auto none_left = [&] { return std::none_of(children_.begin(), children_.end(), running); };
  for (const auto& c : children_)
    if (running(c)) ::kill(c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (!none_left() && std::chrono::steady_clock::now() < deadline) {
    auto lines = poll(std::chrono::milliseconds(20));
    out.insert(out.end(), lines.begin(), lines.end());
  }
  for (const auto& c : children_)
    if (running(c)) ::kill(c.pid, SIGKILL);
  while (!none_left()) {
    auto lines = poll(std::chrono::milliseconds(20));
    out.insert(out.end(), lines.begin(), lines.end());
  }
  return out;
}

std::vector<Line> Children::stop_all(std::chrono::milliseconds grace) {
  auto out = stop(grace, [](const Child&) { return true; });
  for (auto& c : children_) {
    if (c.out_fd >= 0) {
      ::close(c.out_fd);
      c.out_fd = -1;
    }
  }
  return out;
}

}  // namespace mhm::launch
