#include "mhm/dashboard/plant_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "mhm/core/plant_state.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/wire/agent_status.hpp"

namespace mhm::dashboard {

namespace {

using nlohmann::json;

// Bounds of the wait histogram, plant seconds (Prometheus "le").
constexpr std::array<double, 12> kWaitBuckets{1, 2, 5, 10, 15, 20, 30, 45, 60, 120, 300, 600};
constexpr std::size_t kRecentWaits = 60;
// Final requests kept for the page and the per-state gauges; counters go on.
constexpr std::size_t kFinalsKept = 200;

json xy(const Eigen::Vector2d& p) { return {std::round(p.x() * 1e4) / 1e4, std::round(p.y() * 1e4) / 1e4}; }

double round_to(double v, double step) { return std::round(v / step) * step; }

const char* request_state(std::uint8_t s) {
  if (s > static_cast<std::uint8_t>(core::RequestState::Failed)) return "unknown";
  return core::to_string(static_cast<core::RequestState>(s));
}

const char* player_mode(int m) {
  if (m < 0 || m > static_cast<int>(core::PlayerMode::Playing)) return "unknown";
  return core::to_string(static_cast<core::PlayerMode>(m));
}

const char* agent_state(std::uint8_t s) {
  switch (static_cast<wire::AgentState>(s)) {
    case wire::AgentState::Idle:
      return "idle";
    case wire::AgentState::Busy:
      return "busy";
    case wire::AgentState::Jammed:
      return "jammed";
    case wire::AgentState::OutOfService:
      return "out of service";
  }
  return "unknown";
}

std::optional<core::AgentId> agent_of(std::uint8_t kind, std::int32_t index, const core::PlantConfig& cfg) {
  wire::AgentRef ref;
  ref.kind(kind);
  ref.index(index);
  auto checked = wire::from_wire(ref, cfg);
  if (const auto* a = wire::value(checked)) return *a;
  return std::nullopt;
}

std::vector<core::AgentId> every_agent(const core::PlantConfig& cfg) {
  std::vector<core::AgentId> out;
  for (int c = 0; c < cfg.columns; ++c) out.push_back(core::linear_element(c));
  out.push_back(core::carousel());
  for (int p = 0; p < cfg.players(); ++p) out.push_back(core::player(p));
  out.push_back(core::switching_matrix());
  return out;
}

int content(const wire::AgentStatus& s, std::size_t i) { return i < s.contents().size() ? s.contents()[i] : -1; }

// The q-quantile of sorted values (nearest rank).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return -1.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

json latency_json(const wire::DispatchLatency& l) {
  if (l.samples() == 0 || l.p50_us() < 0) return {{"samples", 0}};
  return {{"samples", l.samples()},
          {"p50_ms", round_to(static_cast<double>(l.p50_us()) / 1000.0, 0.01)},
          {"p99_ms", round_to(static_cast<double>(l.p99_us()) / 1000.0, 0.01)}};
}

}  // namespace

PlantView::PlantView(core::PlantConfig cfg, double time_scale)
    : cfg_(std::move(cfg)),
      geometry_(cfg_),
      time_scale_(time_scale > 0 ? time_scale : 1.0),
      plays_of_disc_(static_cast<std::size_t>(cfg_.discs), 0),
      wait_buckets_(kWaitBuckets.size(), 0) {
  for (const auto& a : every_agent(cfg_)) agents_[a];
}

void PlantView::on_snapshot(const wire::PlantSnapshot& s, WallClock::time_point now) {
  snapshot_ = s;
  snapshot_at_ = now;
  out_of_service_.clear();
  manager_why_.clear();
  for (std::size_t i = 0; i < s.out_of_service().size(); ++i) {
    const auto& ref = s.out_of_service()[i];
    const auto a = agent_of(ref.kind(), ref.index(), cfg_);
    if (!a) continue;
    out_of_service_.insert(*a);
    if (i < s.out_of_service_why().size() && s.out_of_service_why()[i].size() > 0)
      manager_why_[*a] = s.out_of_service_why()[i].to_string();
  }
  for (auto& [id, agent] : agents_) {
    if (!out_of_service_.count(id)) agent.operator_out = false;
  }
}

void PlantView::on_request_status(const wire::RequestStatus& s) {
  auto [it, fresh] = requests_.try_emplace(s.id());
  const bool was_playing = !fresh && it->second.status.playing_at_us() > 0;
  it->second.status = s;
  if (fresh && s.disc() >= 0 && s.disc() < cfg_.discs) ++plays_of_disc_[static_cast<std::size_t>(s.disc())];
  if (!was_playing && s.playing_at_us() > 0 && s.accepted_at_us() > 0) {
    const double wait = core::to_seconds(s.playing_at_us() - s.accepted_at_us());
    recent_waits_.push_back(wait);
    if (recent_waits_.size() > kRecentWaits) recent_waits_.pop_front();
    ++wait_count_;
    wait_sum_s_ += wait;
    for (std::size_t b = 0; b < kWaitBuckets.size(); ++b) {
      if (wait <= kWaitBuckets[b]) ++wait_buckets_[b];
    }
  }
  if (s.state() <= static_cast<std::uint8_t>(core::RequestState::Failed) &&
      core::is_final(static_cast<core::RequestState>(s.state())) && !it->second.counted_final) {
    it->second.counted_final = true;
    ++ended_by_state_[s.state()];
    finals_.push_back(s.id());
    while (finals_.size() > kFinalsKept) {
      requests_.erase(finals_.front());
      finals_.pop_front();
    }
  }
}

void PlantView::on_agent_status(const wire::AgentStatus& s) {
  const auto a = agent_of(s.kind(), s.index(), cfg_);
  if (!a) return;
  auto& agent = agents_[*a];
  agent.status = s;
  agent.gone = false;
}

void PlantView::on_agent_gone(core::AgentId agent) { agents_[agent].gone = true; }

void PlantView::on_command(const wire::Command& c, WallClock::time_point now) {
  const auto a = agent_of(c.agent().kind(), c.agent().index(), cfg_);
  if (!a || a->kind != core::AgentKind::LinearElement) return;
  if (static_cast<core::ActionKind>(c.kind()) != core::ActionKind::Move) return;
  Motion m;
  m.from = static_cast<int>(std::lround(drawn_level(a->index, now)));
  m.to = c.level();
  m.start = now;
  m.wall_estimate = std::chrono::microseconds(
      static_cast<std::int64_t>(static_cast<double>(std::max<std::int64_t>(c.estimate_us(), 1)) / time_scale_));
  m.action_id = c.action_id();
  motions_[a->index] = m;
}

void PlantView::on_report(const wire::Report& r) {
  const auto a = agent_of(r.action().agent().kind(), r.action().agent().index(), cfg_);
  if (!a || a->kind != core::AgentKind::LinearElement) return;
  const auto it = motions_.find(a->index);
  if (it != motions_.end() && it->second.action_id == r.action().action_id()) motions_.erase(it);
}

void PlantView::on_operator_service(core::AgentId agent, bool in_service) { agents_[agent].operator_out = !in_service; }

double PlantView::drawn_level(int column, WallClock::time_point now) const {
  const auto m = motions_.find(column);
  if (m != motions_.end()) {
    const double f = std::clamp(std::chrono::duration<double>(now - m->second.start).count() /
                                    std::chrono::duration<double>(m->second.wall_estimate).count(),
                                0.0, 1.0);
    return m->second.from + f * (m->second.to - m->second.from);
  }
  const auto a = agents_.find(core::linear_element(column));
  if (a != agents_.end() && a->second.status) return a->second.status->level();
  return cfg_.column.carousel_level;
}

bool PlantView::moving(WallClock::time_point now) const {
  for (const auto& [column, m] : motions_) {
    if (now - m.start < m.wall_estimate + std::chrono::milliseconds(500)) return true;
  }
  return false;
}

bool PlantView::in_service(core::AgentId agent) const {
  if (snapshot_) return !out_of_service_.count(agent);
  return false;
}

std::string PlantView::out_of_service_reason(core::AgentId agent) const {
  if (!snapshot_) return "no manager heard yet";
  // The manager's own word, when its snapshot carries it.
  if (const auto why = manager_why_.find(agent); why != manager_why_.end()) return why->second;
  const auto it = agents_.find(agent);
  if (it == agents_.end() || !it->second.status) return wire::kNotYetSeen;
  const auto& a = it->second;
  if (a.gone) return "its process is gone (liveliness lost)";
  const auto state = static_cast<wire::AgentState>(a.status->state());
  if (state == wire::AgentState::Jammed) return "jammed";
  if (state == wire::AgentState::OutOfService) return "its device reports out of service";
  if (a.operator_out) return "taken out of service by an operator";
  return "held out by the manager (an operator, repeated failures or links not yet matched)";
}

std::int64_t PlantView::plant_now_us(WallClock::time_point now) const {
  if (!snapshot_) return 0;
  const auto since = std::chrono::duration<double, std::micro>(now - snapshot_at_).count();
  return snapshot_->time_us() + static_cast<std::int64_t>(since * time_scale_);
}

json PlantView::geometry_json() const {
  json columns = json::array();
  for (int c = 0; c < cfg_.columns; ++c) {
    json shelves = json::array();
    for (int l = 0; l < cfg_.column.shelves; ++l) shelves.push_back(round_to(geometry_.radius_of_level(l), 1e-4));
    columns.push_back({{"column", c},
                       {"angle_deg", cfg_.column_angle_deg(c)},
                       {"port", xy(geometry_.port_position(c))},
                       {"shelf_radius", shelves},
                       {"end", xy(geometry_.level_position(c, geometry_.highest_level()))},
                       {"start", xy(geometry_.level_position(c, geometry_.lowest_level()))}});
  }
  json players = json::array();
  for (int p = 0; p < cfg_.players(); ++p) {
    players.push_back({{"player", p},
                       {"column", cfg_.column_of_player(p)},
                       {"level", cfg_.player_level(p)},
                       {"at", xy(geometry_.player_position(p))}});
  }
  json slots = json::array();
  for (int s = 0; s < cfg_.carousel.slots; ++s) slots.push_back(cfg_.slot_angle_deg(s));
  return {{"extent", geometry_.extent()},
          {"pitch", geometry_.level_pitch()},
          {"level0_radius", geometry_.radius_of_level(0)},
          {"carousel_radius", geometry_.carousel_radius()},
          {"slot_radius", 0.8 * geometry_.carousel_radius()},
          {"slot_angles_deg", slots},
          {"carousel_level", cfg_.column.carousel_level},
          {"shelves", cfg_.column.shelves},
          {"posts", cfg_.posts},
          {"discs", cfg_.discs},
          {"columns", columns},
          {"players", players}};
}

json PlantView::figures_json() const {
  json f;
  std::vector<double> waits(recent_waits_.begin(), recent_waits_.end());
  const auto ended = [&](core::RequestState s) {
    const auto it = ended_by_state_.find(static_cast<std::uint8_t>(s));
    return it == ended_by_state_.end() ? std::uint64_t{0} : it->second;
  };
  std::uint64_t finals = 0;
  for (const auto& [s, n] : ended_by_state_) finals += n;
  const auto abandoned = ended(core::RequestState::Abandoned);
  f["served"] = snapshot_ ? snapshot_->served() : 0;
  f["queued"] = snapshot_ ? snapshot_->queued() : 0;
  f["playing"] = snapshot_ ? snapshot_->playing() : 0;
  f["wait_mean_s"] = snapshot_ ? round_to(snapshot_->wait_mean_s(), 0.1) : 0.0;
  f["wait_p50_s"] = waits.empty() ? json() : json(round_to(quantile(waits, 0.5), 0.1));
  f["wait_p99_s"] = waits.empty() ? json() : json(round_to(quantile(waits, 0.99), 0.1));
  f["abandoned"] = abandoned;
  f["abandonment_pct"] = finals == 0 ? 0.0 : round_to(100.0 * static_cast<double>(abandoned) / finals, 0.1);
  f["request_to_command"] = snapshot_ ? latency_json(snapshot_->request_to_command()) : json{{"samples", 0}};
  f["report_to_command"] = snapshot_ ? latency_json(snapshot_->report_to_command()) : json{{"samples", 0}};
  json recent = json::array();
  for (double w : recent_waits_) recent.push_back(round_to(w, 0.1));
  f["recent_waits_s"] = recent;
  return f;
}

json PlantView::state_json(WallClock::time_point now) const {
  json out;
  out["manager_heard"] = snapshot_.has_value();
  out["plant_time_s"] = round_to(core::to_seconds(plant_now_us(now)), 0.1);
  const auto status_of = [&](core::AgentId a) -> const wire::AgentStatus* {
    const auto it = agents_.find(a);
    return it != agents_.end() && it->second.status ? &*it->second.status : nullptr;
  };

  // Who plays what for whom: the open requests by player.
  std::map<int, const wire::RequestStatus*> request_on_player;
  json queue = json::array();
  for (const auto& [id, r] : requests_) {
    const auto& s = r.status;
    const auto state = static_cast<core::RequestState>(s.state());
    if (s.state() > static_cast<std::uint8_t>(core::RequestState::Failed) || core::is_final(state)) continue;
    if (s.player() >= 0) request_on_player[s.player()] = &s;
    const auto until = s.playing_at_us() > 0 ? s.playing_at_us() : plant_now_us(now);
    queue.push_back({{"id", id},
                     {"user", s.user().to_string()},
                     {"disc", s.disc()},
                     {"post", s.post()},
                     {"player", s.player()},
                     {"state", request_state(s.state())},
                     {"wait_s", round_to(std::max(0.0, core::to_seconds(until - s.accepted_at_us())), 0.1)},
                     {"reason", s.reason().to_string()}});
  }
  out["queue"] = queue;
  json recent = json::array();
  for (auto it = finals_.rbegin(); it != finals_.rend() && recent.size() < 8; ++it) {
    const auto& s = requests_.at(*it).status;
    recent.push_back({{"id", s.id()},
                      {"user", s.user().to_string()},
                      {"disc", s.disc()},
                      {"state", request_state(s.state())},
                      {"reason", s.reason().to_string()}});
  }
  out["ended"] = recent;

  json columns = json::array();
  for (int c = 0; c < cfg_.columns; ++c) {
    const auto* s = status_of(core::linear_element(c));
    json contents = json::array();
    json plays = json::array();
    for (int l = 0; l < cfg_.column.shelves; ++l) {
      const int disc = s ? content(*s, static_cast<std::size_t>(l)) : -1;
      contents.push_back(disc);
      plays.push_back(disc >= 0 && disc < cfg_.discs ? plays_of_disc_[static_cast<std::size_t>(disc)] : 0);
    }
    columns.push_back({{"column", c},
                       {"level", round_to(drawn_level(c, now), 0.01)},
                       {"moving", motions_.count(c) > 0},
                       {"holding", s ? s->holding() : -1},
                       {"contents", contents},
                       {"plays", plays}});
  }
  out["columns"] = columns;

  json carousel;
  if (const auto* s = status_of(core::carousel())) {
    json slots = json::array();
    for (int i = 0; i < cfg_.carousel.slots; ++i) slots.push_back(content(*s, static_cast<std::size_t>(i)));
    carousel = {{"angle_deg", round_to(s->angle_deg(), 0.1)}, {"slots", slots}};
  }
  out["carousel"] = carousel;

  std::vector<int> post_of_player(static_cast<std::size_t>(cfg_.players()), -1);
  json posts = json::array();
  const auto* matrix = status_of(core::switching_matrix());
  for (int p = 0; p < cfg_.posts; ++p) {
    const int player = matrix ? content(*matrix, static_cast<std::size_t>(p)) : -1;
    if (player >= 0 && player < cfg_.players()) post_of_player[static_cast<std::size_t>(player)] = p;
    posts.push_back(player);
  }
  out["posts"] = posts;
  json players = json::array();
  for (int p = 0; p < cfg_.players(); ++p) {
    const auto* s = status_of(core::player(p));
    json player{{"player", p},
                {"disc", s ? content(*s, 0) : -1},
                {"mode", s ? player_mode(content(*s, 1)) : "unknown"},
                {"post", post_of_player[static_cast<std::size_t>(p)]}};
    if (const auto it = request_on_player.find(p); it != request_on_player.end()) {
      player["user"] = it->second->user().to_string();
      player["request"] = it->second->id();
    }
    players.push_back(player);
  }
  out["players"] = players;

  json agents = json::array();
  for (const auto& [id, a] : agents_) {
    json j{{"agent", core::to_string(id)}, {"in_service", in_service(id)}};
    if (!in_service(id)) j["reason"] = out_of_service_reason(id);
    if (a.status) {
      j["state"] = agent_state(a.status->state());
      j["actions_done"] = a.status->actions_done();
      j["actions_failed"] = a.status->actions_failed();
    }
    agents.push_back(j);
  }
  out["agents"] = agents;
  out["figures"] = figures_json();
  return out;
}

std::string PlantView::metrics_text() const {
  std::ostringstream o;
  o << "# HELP mhm_requests Open requests by state, as the dashboard heard them.\n# TYPE "
       "mhm_requests gauge\n";
  std::map<std::string, int> open;
  for (std::uint8_t s = 0; s <= static_cast<std::uint8_t>(core::RequestState::Playing); ++s) open[request_state(s)] = 0;
  for (const auto& [id, r] : requests_) {
    const auto s = r.status.state();
    if (s <= static_cast<std::uint8_t>(core::RequestState::Failed) &&
        !core::is_final(static_cast<core::RequestState>(s)))
      ++open[request_state(s)];
  }
  for (const auto& [state, n] : open) o << "mhm_requests{state=\"" << state << "\"} " << n << "\n";

  o << "# HELP mhm_requests_ended_total Requests heard ending, by final state.\n"
       "# TYPE mhm_requests_ended_total counter\n";
  for (auto s = static_cast<std::uint8_t>(core::RequestState::Done);
       s <= static_cast<std::uint8_t>(core::RequestState::Failed); ++s) {
    const auto it = ended_by_state_.find(s);
    o << "mhm_requests_ended_total{state=\"" << request_state(s) << "\"} "
      << (it == ended_by_state_.end() ? 0 : it->second) << "\n";
  }
  o << "# HELP mhm_served_total Requests the manager served (played).\n# TYPE mhm_served_total "
       "counter\n"
    << "mhm_served_total " << (snapshot_ ? snapshot_->served() : 0) << "\n";

  o << "# HELP mhm_wait_seconds Wait from acceptance to playing, plant seconds.\n"
       "# TYPE mhm_wait_seconds histogram\n";
  for (std::size_t b = 0; b < kWaitBuckets.size(); ++b)
    o << "mhm_wait_seconds_bucket{le=\"" << kWaitBuckets[b] << "\"} " << wait_buckets_[b] << "\n";
  o << "mhm_wait_seconds_bucket{le=\"+Inf\"} " << wait_count_ << "\n"
    << "mhm_wait_seconds_sum " << wait_sum_s_ << "\nmhm_wait_seconds_count " << wait_count_ << "\n";

  // The manager publishes quantiles of its latest samples, not the samples:
  // a summary, not a histogram.
  o << "# HELP mhm_dispatch_latency_seconds From a sample's arrival in the manager to the first "
       "command it caused.\n"
       "# TYPE mhm_dispatch_latency_seconds summary\n";
  if (snapshot_) {
    for (const auto& [path, l] : {std::pair{"request_to_command", snapshot_->request_to_command()},
                                  std::pair{"report_to_command", snapshot_->report_to_command()}}) {
      if (l.samples() == 0 || l.p50_us() < 0) continue;
      o << "mhm_dispatch_latency_seconds{path=\"" << path << "\",quantile=\"0.5\"} " << l.p50_us() / 1e6 << "\n"
        << "mhm_dispatch_latency_seconds{path=\"" << path << "\",quantile=\"0.99\"} " << l.p99_us() / 1e6 << "\n"
        << "mhm_dispatch_latency_seconds_count{path=\"" << path << "\"} " << l.samples() << "\n";
    }
  }
  int in = 0;
  for (const auto& [id, a] : agents_) in += in_service(id) ? 1 : 0;
  o << "# HELP mhm_agents_in_service Agents the manager has in service.\n# TYPE "
       "mhm_agents_in_service gauge\n"
    << "mhm_agents_in_service " << in << "\n"
    << "# HELP mhm_agents Agents of the plant.\n# TYPE mhm_agents gauge\nmhm_agents " << agents_.size() << "\n"
    << "# HELP mhm_manager_up Whether a plant snapshot was heard.\n# TYPE mhm_manager_up gauge\n"
    << "mhm_manager_up " << (snapshot_ ? 1 : 0) << "\n";
  return o.str();
}

}  // namespace mhm::dashboard
