// mhmctl: what an operator or a kiosk uses to talk to mhm_manager.
//   mhmctl [--domain N] [--transport T] [--timeout S] COMMAND ...
// Exit codes: 0 success, 1 refused or ended badly (reason on stderr),
// 3 no manager answered (or DDS could not start).

#include <algorithm>
#include <iomanip>
#include <iostream>

#include <nlohmann/json.hpp>

#include "mhm/clients/manager_client.hpp"
#include "mhm/core/human_units.hpp"
#include "mhm/core/plant_state.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/core/types.hpp"
#include "mhm/wire/cli.hpp"

namespace {

using mhm::clients::ManagerClient;
using mhm::clients::NoAnswer;
namespace wire = mhm::wire;
namespace core = mhm::core;

constexpr int kOk = 0;
constexpr int kRefused = 1;
constexpr int kNoManager = 3;

struct Options {
  wire::CommonOptions common;
  double timeout_s{5.0};
  std::string user;
  int post{-1};
  int disc{-1};
  double wait_s{-1.0};
  std::uint64_t request_id{0};
  double factor{1.0};
  std::string agent;
  std::string service_state;
  bool json{false};
  std::string role{"operator"};
};

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

int no_answer(const NoAnswer& n) {
  std::cerr << "mhmctl: " << n.what << "\n";
  return kNoManager;
}

const char* state_name(std::uint8_t state) {
  if (state > static_cast<std::uint8_t>(core::RequestState::Failed)) return "unknown";
  return core::to_string(static_cast<core::RequestState>(state));
}

// Sends one request (or hint); prints the reason of a refusal. Returns the reply when accepted.
template <class Sample>
std::variant<wire::UserReply, int> call(ManagerClient& client, const Sample& r, const Options& o) {
  auto answer = client.call(r, seconds(o.timeout_s));
  if (const auto* n = std::get_if<NoAnswer>(&answer)) return no_answer(*n);
  const auto& reply = std::get<wire::UserReply>(answer);
  if (!reply.ok()) {
    const auto code = static_cast<core::RejectReason>(reply.code());
    std::cerr << "mhmctl: refused (" << core::to_string(code) << "): " << reply.reason().to_string() << "\n";
    return kRefused;
  }
  return reply;
}

// play --wait: until the request plays (0) or ends (0 only when done).
int wait_for_play(ManagerClient& client, std::uint64_t id, const Options& o) {
  const auto playing_or_final = [](const wire::RequestStatus& s) {
    const auto state = static_cast<core::RequestState>(s.state());
    return state == core::RequestState::Playing || core::is_final(state);
  };
  const auto s = client.wait_status(id, playing_or_final, std::chrono::steady_clock::now() + seconds(o.wait_s));
  if (!s || !playing_or_final(*s)) {
    std::cerr << "mhmctl: request " << id << " is still " << (s ? state_name(s->state()) : "unseen") << " after "
              << o.wait_s << " s\n";
    return kRefused;
  }
  const auto state = static_cast<core::RequestState>(s->state());
  if (state == core::RequestState::Playing || state == core::RequestState::Done) {
    std::cout << "request " << id << " " << state_name(s->state()) << " on player " << s->player() << " after "
              << core::figure(core::to_seconds(s->playing_at_us() - s->accepted_at_us())) << " s\n";
    return kOk;
  }
  std::cerr << "mhmctl: request " << id << " " << state_name(s->state()) << ": " << s->reason().to_string() << "\n";
  return kRefused;
}

int run_play(ManagerClient& client, const Options& o) {
  auto r = call(client, mhm::clients::play_request(o.user, o.post, o.disc), o);
  if (const int* code = std::get_if<int>(&r)) return *code;
  const auto id = std::get<wire::UserReply>(r).request_id();
  std::cout << "request " << id << " accepted\n";
  return o.wait_s >= 0 ? wait_for_play(client, id, o) : kOk;
}

// Runs a request (or hint) whose reply needs no more than "ok".
template <class Sample>
int run_simple(ManagerClient& client, const Sample& request, const Options& o) {
  auto r = call(client, request, o);
  if (const int* code = std::get_if<int>(&r)) return *code;
  const auto& reply = std::get<wire::UserReply>(r);
  if (reply.request_id() != 0) std::cout << "request " << reply.request_id() << " ";
  std::cout << (reply.text().size() ? reply.text().to_string() : std::string("ok")) << "\n";
  return kOk;
}

std::string agent_name(const wire::AgentRef& a) {
  if (a.kind() > static_cast<std::uint8_t>(core::AgentKind::SwitchingMatrix)) return "?";
  return core::to_string(core::AgentId{static_cast<core::AgentKind>(a.kind()), a.index()});
}

nlohmann::json latency_json(const wire::DispatchLatency& l) {
  return {{"samples", l.samples()}, {"p50_us", l.p50_us()}, {"p99_us", l.p99_us()}};
}

nlohmann::json snapshot_json(const wire::PlantSnapshot& s) {
  nlohmann::json out_of_service = nlohmann::json::array();
  for (const auto& a : s.out_of_service()) out_of_service.push_back(agent_name(a));
  return {{"time_s", core::to_seconds(s.time_us())},
          {"queued", s.queued()},
          {"playing", s.playing()},
          {"served", s.served()},
          {"ended", s.ended()},
          {"wait_mean_s", s.wait_mean_s()},
          {"net_actions", s.net_actions()},
          {"in_flight", s.in_flight()},
          {"out_of_service", out_of_service},
          {"request_to_command", latency_json(s.request_to_command())},
          {"report_to_command", latency_json(s.report_to_command())},
          {"discs", s.disc_place().size()}};
}

core::PlaceKind place_kind(const wire::PlaceRef& p) {
  return p.kind() > static_cast<std::uint8_t>(core::PlaceKind::Player) ? core::PlaceKind::None
                                                                       : static_cast<core::PlaceKind>(p.kind());
}

std::string latency_text(const wire::DispatchLatency& l) {
  if (l.samples() == 0 || l.p50_us() < 0) return "none yet";
  return core::duration_text_us(l.p50_us()) + " / " + core::duration_text_us(l.p99_us());
}

// The operator's view of one snapshot: a line of counts (scripts look for
// its "out of service: none"), then the plant part by part.
void print_status(const wire::PlantSnapshot& s) {
  std::cout << "queued " << s.queued() << "  playing " << s.playing() << "  served " << s.served() << "  mean wait "
            << core::figure(s.wait_mean_s()) << " s  out of service:";
  if (s.out_of_service().empty()) std::cout << " none";
  for (const auto& a : s.out_of_service()) std::cout << " " << agent_name(a);
  std::cout << "\ndispatch latency p50 / p99: request -> command " << latency_text(s.request_to_command())
            << ", report -> command " << latency_text(s.report_to_command()) << "\n";

  // Where the discs are, by column (shelves, gripper), carousel slot and player.
  const auto columns = static_cast<int>(s.gripper_level().size());
  std::vector<int> on_shelves(static_cast<std::size_t>(columns), 0);
  std::vector<int> held(static_cast<std::size_t>(columns), -1);
  std::vector<int> in_player(s.player_mode().size(), -1);
  std::vector<std::pair<int, int>> in_slots;  // slot, disc
  for (std::size_t d = 0; d < s.disc_place().size(); ++d) {
    const auto& p = s.disc_place()[d];
    const auto at = [](auto& v, int i) -> int* {
      return i >= 0 && static_cast<std::size_t>(i) < v.size() ? &v[static_cast<std::size_t>(i)] : nullptr;
    };
    const int disc = static_cast<int>(d);
    switch (place_kind(p)) {
      case core::PlaceKind::Shelf:
        if (int* n = at(on_shelves, p.column())) ++*n;
        break;
      case core::PlaceKind::Gripper:
        if (int* h = at(held, p.column())) *h = disc;
        break;
      case core::PlaceKind::Player:
        if (int* h = at(in_player, p.index())) *h = disc;
        break;
      case core::PlaceKind::CarouselSlot:
        in_slots.emplace_back(p.index(), disc);
        break;
      case core::PlaceKind::None:
        break;
    }
  }
  const auto disc_text = [](int d) { return d < 0 ? std::string("-") : "disc " + std::to_string(d); };
  std::cout << "\ncolumns    discs on shelves   gripper level   gripper holds\n";
  for (int c = 0; c < columns; ++c) {
    const auto i = static_cast<std::size_t>(c);
    std::cout << "  " << std::left << std::setw(9) << c << std::setw(19) << on_shelves[i] << std::setw(16)
              << s.gripper_level()[i] << disc_text(held[i]) << "\n";
  }
  std::sort(in_slots.begin(), in_slots.end());
  std::cout << "carousel   ";
  if (in_slots.empty()) std::cout << "empty";
  for (std::size_t i = 0; i < in_slots.size(); ++i)
    std::cout << (i ? ", " : "") << "slot " << in_slots[i].first << ": disc " << in_slots[i].second;
  std::cout << "\n\nplayers    disc        mode       post\n";
  for (std::size_t p = 0; p < s.player_mode().size(); ++p) {
    const auto mode = s.player_mode()[p] > static_cast<std::uint8_t>(core::PlayerMode::Playing)
                          ? "unknown"
                          : core::to_string(static_cast<core::PlayerMode>(s.player_mode()[p]));
    const int post = p < s.player_post().size() ? s.player_post()[p] : -1;
    std::cout << "  " << std::left << std::setw(9) << p << std::setw(12) << disc_text(in_player[p]) << std::setw(11)
              << mode << (post < 0 ? std::string("-") : std::to_string(post)) << "\n";
  }

  std::cout << "\nqueue head (longest waiting first)";
  if (s.queue_head().empty())
    std::cout << ": empty\n";
  else
    std::cout << "\n  request  user          disc   state      waited     why\n";
  for (const auto& r : s.queue_head()) {
    std::cout << "  " << std::left << std::setw(9) << r.id() << std::setw(14) << r.user().to_string() << std::setw(7)
              << r.disc() << std::setw(11) << state_name(r.state()) << std::setw(11)
              << core::duration_text_us(std::max<core::TimeUs>(0, s.time_us() - r.accepted_at_us()))
              << r.reason().to_string() << "\n";
  }

  if (!s.out_of_service().empty()) std::cout << "\nout of service\n";
  for (std::size_t i = 0; i < s.out_of_service().size(); ++i) {
    const std::string why = i < s.out_of_service_why().size() ? s.out_of_service_why()[i].to_string() : "";
    std::cout << "  " << std::left << std::setw(20) << agent_name(s.out_of_service()[i])
              << (why.empty() ? "(no reason given)" : why) << "\n";
  }
}

int run_status(ManagerClient& client, const Options& o) {
  const auto s = client.snapshot(seconds(o.timeout_s));
  if (!s) return no_answer({"no plant snapshot from a manager within the timeout"});
  if (o.json) {
    std::cout << snapshot_json(*s).dump() << "\n";
    return kOk;
  }
  print_status(*s);
  return kOk;
}

int run_where(ManagerClient& client, const Options& o) {
  const auto s = client.snapshot(seconds(o.timeout_s));
  if (!s) return no_answer({"no plant snapshot from a manager within the timeout"});
  const auto& places = s->disc_place();
  if (o.disc < 0 || static_cast<std::size_t>(o.disc) >= places.size()) {
    std::cerr << "mhmctl: disc " << o.disc << " is unknown (the library has " << places.size() << ")\n";
    return kRefused;
  }
  const auto& p = places[static_cast<std::size_t>(o.disc)];
  std::cout << "disc " << o.disc << ": " << core::to_string(core::Place{place_kind(p), p.column(), p.index()}) << "\n";
  return kOk;
}

}  // namespace

static int mhmctl_main(int argc, char** argv) {
  CLI::App app{"mhmctl: requests and questions to mhm_manager"};
  app.require_subcommand(1);
  Options o;
  wire::add_common_options(app, o.common, static_cast<unsigned>(wire::CommonFlag::Dds));
  app.add_option("--timeout", o.timeout_s, "seconds to wait for the manager")->check(CLI::PositiveNumber);
  app.add_option("--role", o.role,
                 "ask as a kiosk (play, stop, hint) or an operator (everything); with --security "
                 "the identity of that name, unless --identity says otherwise")
      ->check(CLI::IsMember({"kiosk", "operator"}))
      ->capture_default_str();

  auto* play = app.add_subcommand("play", "play a disc for a user at a post");
  play->add_option("--user", o.user)->required();
  play->add_option("--post", o.post)->required();
  play->add_option("--disc", o.disc)->required();
  play->add_option("--wait", o.wait_s, "wait until it plays or ends (seconds)")->check(CLI::NonNegativeNumber);
  auto* stop = app.add_subcommand("stop", "stop the user's disc");
  stop->add_option("--user", o.user)->required();
  auto* cancel = app.add_subcommand("cancel", "cancel a waiting request");
  cancel->add_option("--request", o.request_id)->required();
  auto* priority = app.add_subcommand("priority", "set a user's priority factor (lower is sooner)");
  priority->add_option("--user", o.user)->required();
  priority->add_option("--factor", o.factor)->required();
  auto* status = app.add_subcommand(
      "status",
      "the plant: counts, columns, grippers, players, queue head, agents out of service (--json: the counts)");
  status->add_flag("--json", o.json);
  auto* where = app.add_subcommand("where", "where the manager believes a disc is");
  where->add_option("--disc", o.disc)->required();
  auto* service = app.add_subcommand("service", "take an agent out of service, or back in");
  service->add_option("--agent", o.agent, "e.g. player/4, linear_element/2, carousel")->required();
  service->add_option("state", o.service_state)->required()->check(CLI::IsMember({"out", "in"}));
  auto* audit = app.add_subcommand("audit", "compare the disc database with the agents, repair it from them");
  auto* hint = app.add_subcommand("hint", "a user at a post looks at a disc's page: the manager may fetch it ahead");
  hint->add_option("--user", o.user)->required();
  hint->add_option("--post", o.post)->required();
  hint->add_option("--disc", o.disc)->required();
  CLI11_PARSE(app, argc, argv);

  const auto role = *mhm::manager_dds::parse_role(o.role);
  auto made = ManagerClient::create(wire::node_options(o.common, "mhmctl", o.role), role);
  if (const auto* err = std::get_if<wire::NodeError>(&made)) return no_answer({err->message});
  ManagerClient& client = *std::get<std::unique_ptr<ManagerClient>>(made);

  if (*play) return run_play(client, o);
  if (*stop) return run_simple(client, mhm::clients::stop_request(o.user), o);
  if (*cancel) return run_simple(client, mhm::clients::cancel_request(o.request_id), o);
  if (*priority) return run_simple(client, mhm::clients::priority_request(o.user, o.factor), o);
  if (*service) return run_simple(client, mhm::clients::service_request(o.agent, o.service_state == "in"), o);
  if (*status) return run_status(client, o);
  if (*audit) return run_simple(client, mhm::clients::audit_request(), o);
  if (*hint) return run_simple(client, mhm::clients::hint_of(o.user, o.post, o.disc), o);
  return run_where(client, o);
}

// The client's participant is not deleted (mhm/wire/node.hpp, exit_process).
int main(int argc, char** argv) {
  mhm::wire::keep_participants_to_exit();
  mhm::wire::exit_process(mhmctl_main(argc, argv));
}
