#include "mhm/agents/state_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "mhm/wire/agent_status.hpp"

namespace mhm::agents {

namespace {
// 2 adds the latest end of action, 3 the hand-offs and the latest action at
// each hand-off place; files of 1 and 2 (without them) are still read.
constexpr const char* kMagic = "mhm-agent-state-3";
constexpr const char* kMagicWithoutHandoffs = "mhm-agent-state-2";
constexpr const char* kMagicWithoutReport = "mhm-agent-state-1";

void write_report(std::ostream& out, const wire::Report& r) {
  const wire::Command& c = r.action();
  out << c.action_id() << " " << int{c.agent().kind()} << " " << c.agent().index() << " " << int{c.kind()} << " "
      << c.level() << " " << int{c.place().kind()} << " " << c.place().column() << " " << c.place().index() << " "
      << c.angle_deg() << " " << c.disc() << " " << c.player() << " " << c.post() << " " << c.estimate_us() << " "
      << c.causes().size();
  for (const auto id : c.causes()) out << " " << id;
  out << " " << (r.ok() ? 1 : 0) << "\n" << r.reason().to_string() << "\n";
}

bool read_report(std::istream& in, wire::Report& r) {
  std::uint64_t id = 0;
  int agent_kind = 0, kind = 0, place_kind = 0, ok = 0;
  std::int32_t agent_index = 0, level = 0, column = 0, index = 0, disc = 0, player = 0, post = 0;
  double angle = 0.0;
  std::int64_t estimate = 0;
  std::size_t causes = 0;
  if (!(in >> id >> agent_kind >> agent_index >> kind >> level >> place_kind >> column >> index >> angle >> disc >>
        player >> post >> estimate >> causes) ||
      causes > 8)
    return false;
  wire::Command c;
  for (std::size_t i = 0; i < causes; ++i) {
    std::uint64_t cause = 0;
    if (!(in >> cause)) return false;
    c.causes().push_back(cause);
  }
  if (!(in >> ok)) return false;
  std::string reason;
  in.ignore(1);
  std::getline(in, reason);
  c.action_id(id);
  c.agent().kind(static_cast<std::uint8_t>(agent_kind));
  c.agent().index(agent_index);
  c.kind(static_cast<std::uint8_t>(kind));
  c.level(level);
  c.place().kind(static_cast<std::uint8_t>(place_kind));
  c.place().column(column);
  c.place().index(index);
  c.angle_deg(angle);
  c.disc(disc);
  c.player(player);
  c.post(post);
  c.estimate_us(estimate);
  r.action(c);
  r.ok(ok != 0);
  r.reason(reason.substr(0, 256));
  return true;
}
}  // namespace

bool save_state(const std::string& path, const wire::AgentStatus& status) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << kMagic << "\n"
        << status.level() << " " << status.holding() << " " << status.angle_deg() << "\n"
        << status.contents().size();
    for (const auto v : status.contents()) out << " " << v;
    out << "\n";
    write_report(out, status.last_report());
    out << status.handoffs().size() << "\n";
    for (const auto& r : status.handoffs()) write_report(out, r);
    out << status.place_actions().size();
    for (const auto id : status.place_actions()) out << " " << id;
    out << "\n";
    if (!out) return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;  // atomic: a reader sees one whole file
}

bool same_record(const wire::AgentStatus& a, const wire::AgentStatus& b) {
  return a.level() == b.level() && a.holding() == b.holding() && a.angle_deg() == b.angle_deg() &&
         a.contents() == b.contents() && a.last_report() == b.last_report() && a.handoffs() == b.handoffs() &&
         a.place_actions() == b.place_actions();
}

namespace {
bool read_handoffs(std::istream& in, wire::AgentActivity& record) {
  std::size_t n = 0;
  if (!(in >> n) || n > wire::kMaxStatusHandoffs) return false;
  record.handoffs.resize(n);
  for (auto& r : record.handoffs)
    if (!read_report(in, r)) return false;
  if (!(in >> n) || n > wire::kMaxStatusHandoffs) return false;
  record.place_actions.resize(n);
  for (auto& id : record.place_actions)
    if (!(in >> id)) return false;
  return true;
}
}  // namespace

std::optional<std::string> load_state(const std::string& path, core::AgentId agent, const core::PlantConfig& cfg,
                                      core::PlantState& truth, wire::AgentActivity& record, bool& loaded) {
  loaded = false;
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::string magic;
  std::int32_t level = 0;
  std::int32_t holding = -1;
  double angle = 0.0;
  std::size_t n = 0;
  if (!(in >> magic) || (magic != kMagic && magic != kMagicWithoutHandoffs && magic != kMagicWithoutReport) ||
      !(in >> level >> holding >> angle >> n) || n > wire::kMaxStatusContents)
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
  wire::AgentActivity read;
  if (magic != kMagicWithoutReport && !read_report(in, read.last_report))
    return path + ": its latest end of action is truncated";
  if (magic == kMagic && !read_handoffs(in, read)) return path + ": its hand-offs are truncated";
  if (auto why = wire::adopt_status(s, cfg, truth)) return path + ": " + *why;
  record.last_report = read.last_report;
  record.handoffs = std::move(read.handoffs);
  record.place_actions = std::move(read.place_actions);
  loaded = true;
  return std::nullopt;
}

}  // namespace mhm::agents
