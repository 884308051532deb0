#include "logs.hpp"

#include <ctime>
#include <fstream>
#include <regex>
#include <sstream>

namespace mhm::testing {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<std::chrono::system_clock::time_point> logged_at(const std::string& log_path, const std::string& text,
                                                               std::chrono::system_clock::time_point after) {
  std::ifstream in(log_path);
  std::string line;
  static const std::regex stamp(R"(^\[(\d+)-(\d+)-(\d+) (\d+):(\d+):(\d+)\.(\d+)\])");
  while (std::getline(in, line)) {
    if (line.find(text) == std::string::npos) continue;
    std::smatch m;
    if (!std::regex_search(line, m, stamp)) continue;
    std::tm tm{};
    tm.tm_year = std::stoi(m[1]) - 1900;
    tm.tm_mon = std::stoi(m[2]) - 1;
    tm.tm_mday = std::stoi(m[3]);
    tm.tm_hour = std::stoi(m[4]);
    tm.tm_min = std::stoi(m[5]);
    tm.tm_sec = std::stoi(m[6]);
    tm.tm_isdst = -1;
    const auto t =
        std::chrono::system_clock::from_time_t(std::mktime(&tm)) + std::chrono::milliseconds(std::stoi(m[7]));
    if (t >= after) return t;
  }
  return std::nullopt;
}

}  // namespace mhm::testing
