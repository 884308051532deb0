#include "mhm/agents/state_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "mhm/wire/agent_status.hpp"

namespace mhm::agents {

namespace {
constexpr const char* kMagic = "mhm-agent-state-1";
}

bool save_state(const std::string& path, const wire::AgentStatus& status) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kMagic << "\n"
        << status.level() << " " << status.holding() << " " << status.angle_deg() << "\n"
        << status.contents().size();
    for (const auto v : status.contents()) out << " " << v;
    out << "\n";
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;  // atomic: a reader sees one whole file
}

bool same_record(const wire::AgentStatus& a, const wire::AgentStatus& b) {
  return a.level() == b.level() && a.holding() == b.holding() && a.angle_deg() == b.angle_deg() &&
         a.contents() == b.contents();
}

std::optional<std::string> load_state(const std::string& path, core::AgentId agent, const core::PlantConfig& cfg,
                                      core::PlantState& truth, bool& loaded) {
  loaded = false;
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string magic;
  std::int32_t level = 0;
  std::int32_t holding = -1;
  double angle = 0.0;
  std::size_t n = 0;
  if (!(in >> magic) || magic != kMagic || !(in >> level >> holding >> angle >> n) || n > wire::kMaxStatusContents)
    return path + ": not an agent state file";
  wire::AgentStatus s;
  s.kind(static_cast<std::uint8_t>(agent.kind));
  s.index(agent.index);
  s.level(level);
  s.holding(holding);
  s.angle_deg(angle);
  std::vector<std::int32_t> contents(n);
  for (auto& v : contents)
    if (!(in >> v)) return path + ": truncated";
  s.contents(contents);
  if (auto why = wire::adopt_status(s, cfg, truth)) return path + ": " + *why;
  loaded = true;
  return std::nullopt;
}

}  // namespace mhm::agents
