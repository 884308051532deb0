// libFuzzer target: the plant config loader. Any text must be either refused
// with a ConfigError that names a key and a problem, or accepted as a plant
// the core can build (its initial state and a Manager) without a crash.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "mhm/core/config.hpp"
#include "mhm/core/manager.hpp"
#include "mhm/core/timing.hpp"

namespace {

class Silent : public mhm::core::ManagerOutputs {
  void send(const mhm::core::Action&) override {}
  void publish(const mhm::core::RequestStatus&) override {}
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto loaded = mhm::core::parse_plant_config(text, "fuzz.yaml");
  if (const auto* err = std::get_if<mhm::core::ConfigError>(&loaded)) {
    if (err->problem.empty()) std::abort();  // a refusal must say what is wrong
    return 0;
  }
  const auto& cfg = std::get<mhm::core::PlantConfig>(loaded);
  // An accepted config must be buildable; the loader bounds the sizes.
  mhm::core::TimingModel timing(cfg);
  (void)timing.move(0, cfg.column.shelves - 1);
  Silent out;
  mhm::core::Manager manager(cfg, out, 0);
  (void)manager.play({"fuzz", 0, 0}, 0);
  manager.tick(manager.next_wakeup() == mhm::core::kNever ? 1 : manager.next_wakeup());
  return 0;
}
