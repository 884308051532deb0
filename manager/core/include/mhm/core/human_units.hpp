#pragma once
// Figures as an operator reads them, shared by every console of the plant
// (the manager's log, the launcher's summary, mhmctl, mhm_loadgen), so a
// wait or a latency reads the same wherever it is printed. Machine outputs
// (JSON, CSV, metrics) keep full precision and do not use these.

#include <string>

#include "mhm/core/types.hpp"

namespace mhm::core {

// `v` with `significant` digits at most, never fewer than its integer part:
// 10.4865 -> "10.5", 0.01234 -> "0.0123", 12345.6 -> "12346", 2.0 -> "2".
// Not a number or infinite: "-".
std::string figure(double v, int significant = 3);

// A duration in the unit that suits it: "850 us", "4.07 ms", "12.7 s",
// "2 min 05 s", "1 h 02 min". Negative or not a number: "-".
std::string duration_text(double seconds);
std::string duration_text_us(TimeUs us);

// Time since a start, to a tenth of a second: "+00:12:31.4" (hours grow
// past 99 as needed). Negative: "-" before it, "-00:00:01.0".
std::string since_start(TimeUs elapsed_us);

// "12.5 %" of part in whole; "-" when whole is 0.
std::string percent(double part, double whole);

}  // namespace mhm::core
