#pragma once
// Reading what processes logged: a whole file, and when a line was written.

#include <chrono>
#include <optional>
#include <string>

namespace mhm::testing {

// A whole file ("" when there is none): a process's log, for a check or a failure message.
std::string read_text(const std::string& path);

// The wall time (system clock) of the first line of `log_path` at or after
// `after` that contains `text`; spdlog's default "[YYYY-mm-dd HH:MM:SS.mmm]" prefix.
std::optional<std::chrono::system_clock::time_point> logged_at(const std::string& log_path, const std::string& text,
                                                               std::chrono::system_clock::time_point after);

}  // namespace mhm::testing
