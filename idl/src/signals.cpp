#include "mhm/wire/signals.hpp"

#include <pthread.h>

namespace mhm::wire {

ShutdownSignals::ShutdownSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
}

void ShutdownSignals::stop_waiting() {
  if (!waiter_.joinable()) return;
  closing_.store(true);
  // Wakes the waiter: SIGTERM is blocked everywhere, so it stays pending
  // for that one thread until its sigwait takes it.
  pthread_kill(waiter_.native_handle(), SIGTERM);
  waiter_.join();
}

void ShutdownSignals::on_signal(std::function<void(int)> callback) {
  waiter_ = std::thread([this, callback = std::move(callback)] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set_, &sig) != 0) continue;
      if (closing_.load()) return;
      callback(sig);
    }
  });
}

}  // namespace mhm::wire
