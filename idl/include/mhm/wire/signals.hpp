#pragma once
// SIGINT and SIGTERM as ordinary events of a process with Fast DDS threads.
// The constructor blocks them in the calling thread, so every thread started
// afterwards (Fast DDS's included) inherits the mask and none is interrupted;
// on_signal() then takes them with sigwait on a thread of its own and calls
// the callback there. No code runs in a signal handler, so nothing needs to
// be async-signal-safe. Construct it before the first DDS entity.

#include <signal.h>

#include <atomic>
#include <functional>
#include <thread>

namespace mhm::wire {

class ShutdownSignals {
 public:
  ShutdownSignals();
  ~ShutdownSignals() { stop_waiting(); }
  ShutdownSignals(const ShutdownSignals&) = delete;
  ShutdownSignals& operator=(const ShutdownSignals&) = delete;

  // Starts waiting: `callback(signal)` for each SIGINT or SIGTERM, on the
  // waiting thread (a second Ctrl-C is a second call). Once only.
  void on_signal(std::function<void(int)> callback);
  // Ends the waiting thread (the signals stay blocked): call it before what
  // the callback uses goes away.
  void stop_waiting();

 private:
  sigset_t set_{};
  std::atomic<bool> closing_{false};
  std::thread waiter_;
};

}  // namespace mhm::wire
