// libFuzzer target: request validation and the manager's handling of
// whatever arrives. The input is read as a stream of operations (play, stop,
// cancel, abandon, set_priority, reports, liveliness, maintenance, audit,
// time passing) with arbitrary ids, users and numbers; the manager must
// answer each with a value (accepted or a rejection with a reason) and never
// crash, hang, or send a command that breaks the plant's rules.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>

#include "mhm/core/manager.hpp"

namespace {

using namespace mhm::core;

class Input {
 public:
  Input(const std::uint8_t* d, std::size_t n) : d_(d), n_(n) {}
  bool empty() const { return i_ >= n_; }
  std::uint8_t byte() { return i_ < n_ ? d_[i_++] : 0; }
  std::int32_t int32() {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | byte();
    return static_cast<std::int32_t>(v);
  }
  // Small numbers most of the time (to hit valid ids), anything sometimes.
  std::int32_t id() {
    const std::uint8_t b = byte();
    return b < 240 ? b : int32();
  }
  std::string text() {
    const std::size_t len = byte() % 24;
    std::string s;
    for (std::size_t k = 0; k < len && !empty(); ++k) s.push_back(static_cast<char>(byte()));
    return s;
  }
  double real() {
    switch (byte() % 6) {
      case 0:
        return -1.0;
      case 1:
        return 0.0;
      case 2:
        return 1e308;
      case 3:
        return __builtin_nan("");
      default:
        return byte() / 16.0;
    }
  }

 private:
  const std::uint8_t* d_;
  std::size_t n_;
  std::size_t i_{0};
};

// Records commands so reports can answer them (in order or not at all).
class Outputs : public ManagerOutputs {
 public:
  void send(const Action& a) override {
    if (sent.size() < 256) sent.push_back(a);
  }
  void publish(const RequestStatus& s) override {
    if (s.reason.empty() && is_final(s.state)) std::abort();  // every end says why
  }
  std::deque<Action> sent;
};

AgentId agent_of(Input& in) {
  const auto kind = static_cast<AgentKind>(in.byte() % 4);
  return {kind, in.id()};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  PlantConfig cfg;
  cfg.housekeeper.enabled = (size % 2) == 0;
  Outputs out;
  Manager m(cfg, out, 0);
  TimeUs now = 0;
  for (int ops = 0; !in.empty() && ops < 2000; ++ops) {
    switch (in.byte() % 12) {
      case 0:
      case 1:
        (void)m.play({in.text(), in.id(), in.id()}, now);
        break;
      case 2:
        (void)m.stop(in.text(), now);
        break;
      case 3:
        (void)m.cancel(static_cast<RequestId>(in.id()), now);
        break;
      case 4:
        (void)m.abandon(static_cast<RequestId>(in.id()), now);
        break;
      case 5:
        (void)m.set_priority(in.text(), in.real(), now);
        break;
      case 6:
      case 7:
        if (!out.sent.empty()) {  // the oldest command ends, well or not
          const Action a = out.sent.front();
          out.sent.pop_front();
          const bool ok = in.byte() % 8 != 0;
          m.on_report({a.id, a.agent, ok, ok ? "" : in.text()}, now);
        }
        break;
      case 8:
        m.on_report({static_cast<ActionId>(in.id()), agent_of(in), in.byte() % 2 == 0, in.text()}, now);
        break;
      case 9:
        m.on_agent_alive(agent_of(in), in.byte() % 2 == 0, now);
        break;
      case 10:
        m.set_in_service(agent_of(in), in.byte() % 2 == 0, now);
        break;
      case 11:
        (void)m.audit(m.current_state(), in.byte() % 2 == 0, now);
        break;
    }
    now += static_cast<TimeUs>(in.byte()) * 100'000;
    if (m.next_wakeup() <= now) m.tick(now);
  }
  return 0;
}
