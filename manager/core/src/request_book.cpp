#include "mhm/core/request_book.hpp"

#include <algorithm>

#include "mhm/core/homing.hpp"

namespace mhm::core {

namespace {
std::size_t ix(int i) { return static_cast<std::size_t>(i); }
}  // namespace

RequestBook::RequestBook(const PlantConfig& cfg, ManagerOutputs& out, UserRegistry& users, RequestStatistics& stats,
                         HighLevelPlanner& planner, Plan& plan, LowLevelPlanner& low_level,
                         const RouteEstimator& routes, const FaultPolicy& faults, const AgentService& service,
                         Homing& homing)
    : cfg_(cfg),
      out_(out),
      users_(users),
      stats_(stats),
      planner_(planner),
      plan_(plan),
      low_level_(low_level),
      routes_(routes),
      faults_(faults),
      service_(service),
      homing_(homing),
      by_disc_(ix(cfg.discs), 0),
      by_post_(ix(cfg.posts), 0) {}

// ------------------------------------------------------------ a user's calls
std::optional<Rejection> RequestBook::check(const PlayRequest& req, TimeUs now) {
  if (req.user.empty() || req.user.size() > 64)
    return reject(RejectReason::Malformed, "the user name must be 1 to 64 characters");
  if (auto no = users_.admit(req.user, now)) {
    user_touched(req.user);
    return *no;
  }
  if (!plan_.current().known_disc(req.disc))
    return reject(RejectReason::UnknownDisc, "disc " + std::to_string(req.disc) +
                                                 " is unknown (the library has discs 0.." +
                                                 std::to_string(cfg_.discs - 1) + ")");
  if (req.post < 0 || req.post >= cfg_.posts)
    return reject(RejectReason::UnknownPost,
                  "post " + std::to_string(req.post) + " is unknown (posts 0.." + std::to_string(cfg_.posts - 1) + ")");
  if (auto u = by_user_.find(req.user); u != by_user_.end())
    return reject(RejectReason::UserListening,
                  "user " + req.user + " already has request " + std::to_string(u->second) + " (stop it first)");
  if (RequestId other = by_post_[ix(req.post)]; other != 0)
    return reject(RejectReason::PostBusy,
                  "post " + std::to_string(req.post) + " is in use by request " + std::to_string(other));
  if (RequestId other = by_disc_[ix(req.disc)]; other != 0) {
    const RequestRecord& o = records_.at(other);
    return reject(RejectReason::DiscBusy, "disc " + std::to_string(req.disc) + " is " +
                                              (o.status.state == RequestState::Playing ? "playing" : "in transit") +
                                              " for request " + std::to_string(other));
  }
  if (faults_.uncertain(req.disc))
    return reject(RejectReason::DiscUnavailable,
                  "disc " + std::to_string(req.disc) + "'s whereabouts are uncertain until an audit");
  const Place w = plan_.predicted().where(req.disc);
  if (w.kind == PlaceKind::Shelf && !service_.in_service(linear_element(w.column)))
    return reject(RejectReason::DiscUnavailable, "disc " + std::to_string(req.disc) + " is in column " +
                                                     std::to_string(w.column) +
                                                     ", whose linear element is out of service");
  return std::nullopt;
}

Result<RequestId> RequestBook::play(const PlayRequest& req, TimeUs now) {
  if (auto no = check(req, now)) return *no;
  RequestStatus s;
  s.id = next_request_++;
  s.user = req.user;
  s.post = req.post;
  s.disc = req.disc;
  s.accepted_at = now;
  RequestRecord& rec = open_record(s);
  users_.on_accepted(req.user, now);
  user_touched(req.user);
  stats_.record(req.disc, now);
  queue_deliver(rec);
  publish(rec, RequestState::Queued, "", now);
  explain_waits(now);
  return s.id;
}

Result<RequestId> RequestBook::withdraw(RequestId id, RequestState as, TimeUs now) {
  auto it = records_.find(id);
  if (it == records_.end())
    return reject(RejectReason::UnknownRequest, "request " + std::to_string(id) + " is unknown or has ended");
  RequestRecord& rec = it->second;
  if (rec.status.state == RequestState::Playing)
    return reject(RejectReason::NotCancellable, "request " + std::to_string(id) + " is playing: stop it instead");
  const char* verb = as == RequestState::Abandoned ? "the user gave up waiting" : "cancelled";
  if (rec.macro != 0) {
    planner_.remove(rec.macro);
    rec.macro = 0;
  } else if (const Task* task = plan_.task(rec.task); task != nullptr && !task->started) {
    // Not one action of it was sent: taking the plan back leaves the plant
    // exactly as it is.
    plan_.take_back(rec.task);
    rec.task = 0;
  } else {
    rec.withdrawn = true;
  }
  end_request(it, as, verb, now);
  return id;
}

Result<RequestId> RequestBook::stop(const UserId& user, TimeUs now) {
  auto u = by_user_.find(user);
  if (u == by_user_.end()) return reject(RejectReason::NothingToStop, "user " + user + " has no request to stop");
  const RequestId id = u->second;
  auto it = records_.find(id);
  if (it->second.status.state != RequestState::Playing) return withdraw(id, RequestState::Cancelled, now);
  RequestRecord& rec = it->second;
  homing_.stop_playing(rec.status.disc, rec.status.player, rec.status.post, now);
  rec.task = 0;
  end_request(it, RequestState::Done, "stopped by the user", now);
  return id;
}

Result<double> RequestBook::set_priority(const UserId& user, double f) {
  auto r = users_.set_priority(user, f);
  if (std::holds_alternative<Rejection>(r)) return r;
  user_touched(user);
  if (auto u = by_user_.find(user); u != by_user_.end()) {
    const RequestRecord& rec = records_.at(u->second);
    if (rec.macro != 0)
      if (MacroAction* m = planner_.find(rec.macro)) m->priority = f;
  }
  return r;
}

// ------------------------------------------------- what the plan does with it
void RequestBook::assigned(const MacroAction& m, const Route& r, TaskId t, TimeUs now) {
  Task& task = *plan_.task(t);
  RequestRecord& rec = records_.at(m.request);
  task.post = rec.status.post;
  rec.macro = 0;
  rec.task = t;
  rec.status.player = r.player;
  std::string how = "player " + std::to_string(r.player);
  if (r.to_column != r.column)
    how += " through the carousel (column " + std::to_string(r.column) + " -> " + std::to_string(r.to_column) + ")";
  publish(rec, RequestState::Assigned, how, now);
}

void RequestBook::executing(const Task& task, TimeUs now) {
  if (task.kind != TaskKind::Deliver) return;
  auto it = records_.find(task.request);
  if (it != records_.end() && it->second.status.state == RequestState::Assigned)
    publish(it->second, RequestState::Executing, it->second.status.reason, now);
}

void RequestBook::ride(RequestId id, TaskId t, int p, TimeUs now) {
  auto it = records_.find(id);
  if (it == records_.end()) return;
  RequestRecord& rec = it->second;
  if (rec.macro != 0) planner_.remove(rec.macro);
  rec.macro = 0;
  rec.task = t;
  rec.status.player = p;
  publish(rec, RequestState::Executing, "player " + std::to_string(p) + ", fetched ahead from a hint", now);
}

void RequestBook::reached_playing(const Task& task, TimeUs now) {
  auto it = records_.find(task.request);
  if (it == records_.end()) return;
  RequestRecord& rec = it->second;
  rec.task = 0;
  if (rec.withdrawn) {
    homing_.stop_playing(task.disc, task.player, task.post, now);
    release_post(rec.status.post, rec.status.id);
    finish_record(it);
    return;
  }
  now_playing(rec, "player " + std::to_string(task.player), now);
}

void RequestBook::task_withdrawn(const Task& task, const std::string& why, TimeUs now, bool counts) {
  if (task.kind != TaskKind::Deliver || task.to_play <= 0) return;
  auto it = records_.find(task.request);
  if (it == records_.end()) return;
  RequestRecord& rec = it->second;
  rec.task = 0;
  if (rec.withdrawn) {
    release_post(rec.status.post, rec.status.id);
    finish_record(it);
    return;
  }
  if (counts) ++rec.attempts;
  if (rec.attempts < FaultPolicy::kMaxAttempts && !faults_.uncertain(rec.status.disc)) {
    queue_deliver(rec);
    publish(rec, RequestState::Queued, "replanned after a fault: " + why, now);
  } else {
    end_request(it, RequestState::Failed, "a fault made it impossible: " + why, now);
  }
}

void RequestBook::fail_waiting_for_uncertain(TimeUs now) {
  std::vector<RequestId> doomed;
  for (const auto& [id, rec] : records_)
    if (rec.macro != 0 && faults_.uncertain(rec.status.disc)) doomed.push_back(id);
  for (RequestId id : doomed) {
    auto it = records_.find(id);
    planner_.remove(it->second.macro);
    it->second.macro = 0;
    end_request(it, RequestState::Failed,
                "disc " + std::to_string(it->second.status.disc) + "'s whereabouts became uncertain", now);
  }
}

void RequestBook::explain_waits(TimeUs now) {
  for (auto& [id, rec] : records_) {
    if (rec.status.state != RequestState::Queued) continue;
    const Place w = plan_.predicted().where(rec.status.disc);
    std::string why;
    if (w.kind == PlaceKind::Shelf && !service_.in_service(linear_element(w.column)))
      why = "waiting: " + to_string(linear_element(w.column)) + " is out of service";
    else if (!service_.in_service(switching_matrix()))
      why = "waiting: the switching matrix is out of service";
    const bool stale = why.empty() && rec.status.reason.rfind("waiting:", 0) == 0;
    if ((!why.empty() && why != rec.status.reason) || stale) publish(rec, RequestState::Queued, why, now);
  }
}

// ----------------------------------------------------------------- restart
void RequestBook::restore(const PersistedState& stored, TimeUs now) {
  next_request_ = std::max<RequestId>(stored.next_request, 1);
  for (const RequestStatus& st : stored.requests) {
    if (is_final(st.state) || !plan_.current().known_disc(st.disc) || st.post < 0 || st.post >= cfg_.posts) continue;
    next_request_ = std::max(next_request_, st.id + 1);
    RequestRecord& rec = open_record(st);
    if (carry_on_in_player(rec, now)) continue;
    if (faults_.uncertain(st.disc)) {
      end_request(records_.find(st.id), RequestState::Failed,
                  "disc " + std::to_string(st.disc) + "'s whereabouts are uncertain after a manager restart", now);
    } else {
      rec.status.player = -1;
      rec.status.playing_at = -1;
      queue_deliver(rec);
      publish(rec, RequestState::Queued, "replanned after a manager restart", now);
    }
  }
}

// A request whose disc the agents' truth has in a player got that far before
// the manager died (it heard no end-of-action report since): it is playing if
// the player plays to its post; otherwise it goes on with what is left of a
// delivery's tail (load, play, connect), so the disc is not sent home and
// fetched again. False when it cannot go on from there: then it is planned
// again like any request on its way.
bool RequestBook::carry_on_in_player(RequestRecord& rec, TimeUs now) {
  const PlantState& current = plan_.current();
  const Place w = current.where(rec.status.disc);
  if (w.kind != PlaceKind::Player) return false;
  const int p = w.index;
  const PostId post = rec.status.post;
  const PlayerMode mode = current.player_mode(p);
  const bool was_playing = rec.status.state == RequestState::Playing;
  if (mode == PlayerMode::Playing && current.post_player(post) == p) {
    rec.status.player = p;
    if (was_playing)
      publish(rec, RequestState::Playing, "still playing after a manager restart", now);
    else
      now_playing(rec, "playing after a manager restart", now);
    return true;
  }
  // Planned again: a request that played and no longer does, a player whose
  // mode contradicts its disc, a post still connected to another player (the
  // recovery disconnects it before a fresh delivery connects it).
  if (was_playing || mode == PlayerMode::Empty) return false;
  if (const int q = current.post_player(post); q >= 0 && q != p) return false;
  // started: the disc is out of its shelf, taking it back needs a stop.
  const TaskId t = plan_.open(Task{.kind = TaskKind::Deliver,
                                   .request = rec.status.id,
                                   .disc = rec.status.disc,
                                   .player = p,
                                   .post = post,
                                   .started = true});
  low_level_.finish_delivery(t, p, rec.status.disc, mode, 0, now);
  rec.task = t;
  rec.status.player = p;
  publish(rec, RequestState::Executing, "player " + std::to_string(p) + ", carried on after a manager restart", now);
  return true;
}

// ------------------------------------------------------ recovery's questions
bool RequestBook::brings_to_listener(DiscId d) const {
  const RequestId r = by_disc_[ix(d)];
  if (r == 0) return false;
  // A delivery cannot take a disc out of a player: that needs a stop first.
  if (plan_.predicted().where(d).kind != PlaceKind::Player) return true;
  auto it = records_.find(r);
  return it != records_.end() && (it->second.task != 0 || it->second.status.state == RequestState::Playing);
}

bool RequestBook::keeps_post(PostId q, int p) const {
  auto it = records_.find(by_post_[ix(q)]);
  if (it == records_.end()) return false;
  const RequestStatus& s = it->second.status;
  return (s.player == p && s.state == RequestState::Playing) || it->second.task != 0;
}

// ------------------------------------------------------------------- views
const RequestStatus* RequestBook::status(RequestId id) const {
  if (auto it = records_.find(id); it != records_.end()) return &it->second.status;
  for (const auto& s : finals_)
    if (s.id == id) return &s;
  return nullptr;
}

std::vector<RequestStatus> RequestBook::open() const {
  std::vector<RequestStatus> out;
  for (const auto& [id, r] : records_)
    if (!is_final(r.status.state)) out.push_back(r.status);
  return out;
}

void RequestBook::count(ManagerSnapshot& s) const {
  for (const auto& [id, r] : records_) {
    if (r.status.state == RequestState::Playing)
      ++s.playing;
    else if (!is_final(r.status.state))
      ++s.queued;
  }
  s.served = served_;
  s.ended = ended_;
  s.wait_mean_s = served_ == 0 ? 0.0 : wait_sum_s_ / static_cast<double>(served_);
}

// ----------------------------------------------------------------- helpers
RequestRecord& RequestBook::open_record(const RequestStatus& s) {
  RequestRecord& rec = records_[s.id];
  rec.status = s;
  by_user_[s.user] = s.id;
  by_post_[ix(s.post)] = s.id;
  by_disc_[ix(s.disc)] = s.id;
  return rec;
}

void RequestBook::publish(RequestRecord& r, RequestState s, std::string reason, TimeUs now) {
  r.status.state = s;
  r.status.reason = std::move(reason);
  r.status.changed_at = now;
  out_.publish(r.status);
}

void RequestBook::user_touched(const UserId& u) {
  if (auto r = users_.record(u)) return out_.user_changed(*r);
  UserRecord gone;  // forgotten by the registry: nothing of it to keep
  gone.user = u;
  out_.user_changed(gone);
}

void RequestBook::queue_deliver(RequestRecord& rec) {
  MacroAction m;
  m.id = planner_.new_id();
  m.kind = MacroKind::Deliver;
  m.request = rec.status.id;
  m.disc = rec.status.disc;
  m.priority = users_.priority(rec.status.user);
  m.created = rec.status.accepted_at;
  const Place w = plan_.predicted().where(m.disc);
  m.column =
      routes_.acquiring_column(m.disc, w.kind == PlaceKind::CarouselSlot ? routes_.first_column_in_service() : 0);
  if (m.column < 0) m.column = std::max(0, routes_.first_column_in_service());
  rec.macro = m.id;
  planner_.add(m);
}

// The listener hears the disc: the request is served, its wait ends.
void RequestBook::now_playing(RequestRecord& rec, std::string reason, TimeUs now) {
  rec.status.playing_at = now;
  ++served_;
  wait_sum_s_ += to_seconds(now - rec.status.accepted_at);
  publish(rec, RequestState::Playing, std::move(reason), now);
}

void RequestBook::release_post(PostId post, RequestId id) {
  if (post >= 0 && post < cfg_.posts && by_post_[ix(post)] == id) by_post_[ix(post)] = 0;
}

void RequestBook::finish_record(Records::iterator it) {
  finals_.push_back(it->second.status);
  if (finals_.size() > kFinalKept) finals_.pop_front();
  records_.erase(it);
}

void RequestBook::end_request(Records::iterator it, RequestState s, std::string reason, TimeUs now) {
  RequestRecord& rec = it->second;
  publish(rec, s, std::move(reason), now);
  ++ended_;
  users_.on_ended(rec.status.user);
  user_touched(rec.status.user);
  auto u = by_user_.find(rec.status.user);
  if (u != by_user_.end() && u->second == rec.status.id) by_user_.erase(u);
  if (by_disc_[ix(rec.status.disc)] == rec.status.id) by_disc_[ix(rec.status.disc)] = 0;
  if (rec.withdrawn) return;  // a later stop releases it
  release_post(rec.status.post, rec.status.id);
  if (rec.task == 0) finish_record(it);
}

}  // namespace mhm::core
