#include "mhm/manager_dds/agent_directory.hpp"

#include <algorithm>

#include "mhm/manager_dds/snapshot.hpp"
#include "mhm/wire/partitions.hpp"

namespace mhm::manager_dds {

AgentDirectory::AgentDirectory(const core::PlantConfig& cfg, const Participant& self, std::chrono::milliseconds lease)
    : self_(self), lease_(lease) {
  std::map<std::string, core::AgentId> by_partition;
  for (const core::AgentId a : all_agents(cfg)) by_partition[wire::partition_of(a).front()] = a;
  for (const core::AgentId a : all_agents(cfg)) {
    partitions_[a] = wire::command_partitions(a, cfg);
    mirrors_[a];  // none for a switching matrix
    readers_of_[a];
  }
  for (const core::AgentId a : all_agents(cfg)) {
    for (const auto& peer : wire::peer_partitions(a, cfg)) {
      mirrors_[a].push_back(by_partition.at(peer));
      readers_of_[by_partition.at(peer)].push_back(a);
    }
  }
}

std::vector<Readiness> AgentDirectory::saw_status(const Participant& p, core::AgentId agent, wire::Matched heard,
                                                  Clock::time_point at) {
  return saw_status(p, agent, MatchedBy{{self_, heard}}, at);
}

std::vector<Readiness> AgentDirectory::saw_status(const Participant& p, core::AgentId agent, MatchedBy matched,
                                                  Clock::time_point at) {
  if (const auto old = participant_of_.find(agent); old != participant_of_.end() && old->second != p) {
    agent_of_.erase(old->second);  // the agent restarted as a new participant
  }
  agent_of_[p] = agent;
  participant_of_[agent] = p;
  heard_[agent] = Heard{Life::Alive, at};
  matched_[agent] = std::move(matched);
  return changes();
}

std::vector<Readiness> AgentDirectory::status_lost(const Participant& p) {
  if (const auto it = agent_of_.find(p); it != agent_of_.end()) heard_[it->second].life = Life::Gone;
  return changes();
}

std::vector<Readiness> AgentDirectory::command_reader(const Participant& p, core::AgentId partition, bool matched) {
  if (matched)
    command_readers_.insert({p, core::to_string(partition)});
  else
    command_readers_.erase({p, core::to_string(partition)});
  return changes();
}

std::vector<Readiness> AgentDirectory::report_writer(const Participant& p, bool matched) {
  if (matched)
    report_writers_.insert(p);
  else
    report_writers_.erase(p);
  return changes();
}

// Fast DDS puts its host id (a hash of the host's IPv4 addresses) in bytes
// 2-3 of every participant's GUID prefix, after the vendor id, and itself
// takes equal first four bytes for "on the same host" (GUID_t::is_on_same_host_as).
// A board whose every agent fell silent, while the manager still hears
// others, is cut off (its link or its power): nothing starves a whole host
// but its own state. The manager's own host cannot be cut off from it. One
// pass over the agents: it is asked at every deadline of the service loop.
AgentDirectory::Verdicts AgentDirectory::verdicts() const {
  std::map<Host, bool> host_heard;  // a host of agents: is one of them alive?
  bool any_heard = false;
  for (const auto& [agent, h] : heard_) {
    if (h.life == Life::Gone) continue;
    const bool alive = h.life == Life::Alive;
    host_heard[host_of(participant_of_.at(agent))] |= alive;
    any_heard = any_heard || alive;
  }
  Verdicts v;
  for (const auto& [host, heard] : host_heard)
    if (!heard && any_heard && host != host_of(self_)) v.cut_off.insert(host);
  const auto suspects = std::count_if(heard_.begin(), heard_.end(), [&](const auto& e) {
    return e.second.life == Life::Suspect && v.cut_off.count(host_of(participant_of_.at(e.first))) == 0;
  });
  // Three agents are not killed within the same half lease by chance: that
  // many silent together, their hosts not cut off, is the host or the
  // network stalling.
  v.stalled = suspects >= 3;
  return v;
}

AgentDirectory::Host AgentDirectory::host_of(const Participant& p) {
  Host h;
  std::copy(p.begin(), p.begin() + h.size(), h.begin());
  return h;
}

bool AgentDirectory::host_cut_off(core::AgentId agent) const {
  return verdicts().cut_off.count(host_of(participant_of_.at(agent))) > 0;
}

bool AgentDirectory::host_suspected() const { return verdicts().stalled; }

AgentDirectory::Clock::duration AgentDirectory::verdict_after(core::AgentId agent, const Verdicts& v) const {
  const bool cut_off = v.cut_off.count(host_of(participant_of_.at(agent))) > 0;
  return v.stalled && !cut_off ? kHostStallLeases * lease_ : lease_;
}

AgentDirectory::Clock::time_point AgentDirectory::next_deadline() const {
  const Verdicts v = verdicts();
  auto due = Clock::time_point::max();
  for (const auto& [agent, h] : heard_) {
    if (h.life == Life::Alive)
      due = std::min(due, h.at + lease_ / 2);
    else if (h.life == Life::Suspect)
      due = std::min(due, h.at + verdict_after(agent, v));
  }
  return due;
}

std::vector<Readiness> AgentDirectory::judge(Clock::time_point now) {
  // Woken past the earliest deadline (the loop asked for it or an earlier
  // one): this thread was not watching (a long call, a starved host), and
  // that time is nobody's silence. (So a verdict is reached at its
  // deadline: `>=` below.)
  if (const auto due = next_deadline(); now > due) {
    const Clock::duration lag = now - due;
    for (auto& [agent, h] : heard_)
      if (h.life != Life::Gone) h.at = std::min(h.at + lag, now);
  }
  for (auto& [agent, h] : heard_)
    if (h.life == Life::Alive && now - h.at >= lease_ / 2) h.life = Life::Suspect;
  const Verdicts v = verdicts();
  std::vector<core::AgentId> gone;  // judged against the same picture
  for (const auto& [agent, h] : heard_)
    if (h.life == Life::Suspect && now - h.at >= verdict_after(agent, v)) gone.push_back(agent);
  for (const core::AgentId agent : gone) heard_[agent].life = Life::Gone;
  return changes();
}

bool AgentDirectory::suspect(core::AgentId agent) const {
  const auto it = heard_.find(agent);
  return it != heard_.end() && it->second.life == Life::Suspect;
}

bool AgentDirectory::alive(core::AgentId agent) const {
  const auto it = heard_.find(agent);
  return it != heard_.end() && it->second.life != Life::Gone;
}

std::vector<Readiness> AgentDirectory::changes() {
  std::vector<Readiness> changed;
  for (const auto& entry : heard_) {
    const core::AgentId agent = entry.first;
    const bool ready = !unready_because(agent);
    const bool was = ready_as_.count(agent) > 0;
    if (ready != was) changed.push_back({agent, ready});
    if (ready)
      ready_as_[agent] = participant_of_.at(agent);
    else
      ready_as_.erase(agent);
  }
  return changed;
}

// Peers not alive are not waited for: they wait for the links when they
// come. While it stays ready as the participant it was linked as, the peer
// links are not checked again (a peer that comes later waits for them
// itself); out of service even once, or restarted, they are.
std::optional<std::string> AgentDirectory::unready_because(core::AgentId agent) const {
  if (!alive(agent)) return "no status within its lease";
  const Participant& p = participant_of_.at(agent);
  const auto& partitions = partitions_.at(agent);
  for (const auto& w : partitions)
    if (command_readers_.count({p, w}) == 0) return "the manager's writer of " + w + " commands has not matched it";
  if (report_writers_.count(p) == 0) return "the manager's report reader has not matched its report writer";
  const wire::Matched heard = matched_of(agent, self_);
  if (heard.command_writers < partitions.size())
    return "its command reader has matched " + std::to_string(heard.command_writers) + " of the manager's " +
           std::to_string(partitions.size()) + " command writers";
  if (heard.report_readers == 0) return "its report writer has not matched the manager's report reader";
  if (const auto as = ready_as_.find(agent); as != ready_as_.end() && as->second == p) return std::nullopt;
  for (const core::AgentId peer : mirrors_.at(agent))
    if (alive(peer))
      if (auto gap = link_gap(peer, agent))
        return "the reports of " + core::to_string(peer) + " do not reach it: " + *gap;
  for (const core::AgentId peer : readers_of_.at(agent))
    if (alive(peer))
      if (auto gap = link_gap(agent, peer)) return "its reports do not reach " + core::to_string(peer) + ": " + *gap;
  return std::nullopt;
}

std::vector<std::string> AgentDirectory::overdue(Clock::time_point now, Clock::duration after) {
  std::vector<std::string> out;
  for (const auto& entry : heard_) {
    const core::AgentId agent = entry.first;
    const bool waiting = alive(agent) && ready_as_.count(agent) == 0;
    if (!waiting) {
      unready_since_.erase(agent);
      continue;
    }
    auto [since, fresh] = unready_since_.try_emplace(agent, now);
    if (fresh || now - since->second < after) continue;
    since->second = now;  // told again only `after` later
    out.push_back(core::to_string(agent) + " is alive but not in service: " + unready_because(agent).value_or("?"));
  }
  return out;
}

wire::Matched AgentDirectory::matched_of(core::AgentId agent, const Participant& remote) const {
  const auto by = matched_.find(agent);
  if (by == matched_.end()) return {};
  const auto it = by->second.find(remote);
  return it == by->second.end() ? wire::Matched{} : it->second;
}

std::optional<std::string> AgentDirectory::link_gap(core::AgentId writer, core::AgentId reader) const {
  const bool writer_end = matched_of(writer, participant_of_.at(reader)).report_readers > 0;
  const bool reader_end = matched_of(reader, participant_of_.at(writer)).report_writers > 0;
  if (writer_end && reader_end) return std::nullopt;
  if (writer_end) return std::string("the reader's end is not matched yet");
  if (reader_end) return std::string("the writer's end is not matched yet");
  return std::string("neither end is matched yet");
}

}  // namespace mhm::manager_dds
