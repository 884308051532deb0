#pragma once
// What a run reports: the JSON of DESIGN.md section 6 and a readable summary.

#include <nlohmann/json.hpp>
#include <string>

#include "mhm/sim/simulation.hpp"

namespace mhm::sim {

// Keys in a fixed order and values rounded to the microsecond, so the same
// seed prints the same bytes (wall_s aside).
nlohmann::ordered_json to_json(const SimResult& r);
std::string summary_text(const SimResult& r);
double abandonment_rate(const SimResult& r);

}  // namespace mhm::sim
