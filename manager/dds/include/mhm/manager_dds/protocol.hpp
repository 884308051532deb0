#pragma once
// The request/reply protocol between the manager and its clients: the
// numbering of UserRequest.kind (idl/mhm.idl, idl/WIRE.md).

#include <cstdint>

#include "mhm/wire/qos.hpp"

namespace mhm::manager_dds {

enum class RequestKind : std::uint8_t { Play, Stop, Cancel, Priority, Service, Audit };
inline constexpr std::uint8_t kLastRequestKind = static_cast<std::uint8_t>(RequestKind::Audit);

}  // namespace mhm::manager_dds
