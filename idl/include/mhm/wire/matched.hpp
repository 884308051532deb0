#pragma once
// What an agent's endpoints matched of one participant (mhm.idl
// EndpointMatch), in plain types: the manager's AgentDirectory reads it
// without any Fast DDS type.

#include <cstdint>

namespace mhm::wire {

struct Matched {
  std::uint16_t command_writers{0};
  std::uint16_t report_readers{0};
  std::uint16_t report_writers{0};
  bool operator==(const Matched&) const = default;
};

}  // namespace mhm::wire
