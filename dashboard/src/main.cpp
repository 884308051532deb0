// mhm_dashboard: the operator's live view of a plant in a browser.
//   mhm_dashboard --config plant.yaml [--http 8080] [--listen 127.0.0.1]
//                 [--token-file FILE] [--domain N] [--transport T] [--peer ADDR]
// A DDS participant reads the plant's topics (snapshot, request statuses,
// agent statuses, commands and reports of every agent partition) into a
// PlantView; an HTTP server gives the page (dashboard/web, built in), its
// state (/api/state, and pushed on /api/events as Server-Sent Events),
// /metrics for Prometheus, and the operator's actions (/api/action), which
// go to the manager's request topic as mhmctl's do, and only with the token.
// Exit: 0 on SIGINT/SIGTERM, 2 on bad arguments or config, 3 when DDS or the
// port cannot be opened.

#include <condition_variable>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

#include "mhm/clients/manager_client.hpp"
#include "mhm/core/requests.hpp"
#include "mhm/dashboard/plant_view.hpp"
#include "mhm/wire/cli.hpp"
#include "mhm/wire/convert.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/qos.hpp"
#include "mhm/wire/signals.hpp"
#include "mhm/wire/topics.hpp"
#include "token.hpp"
#include "web_assets.hpp"

// After Eigen (plant_view.hpp): httplib brings <resolv.h>, whose _res macro
// breaks Eigen's parameters of that name.
#include <httplib.h>

namespace mhm::dashboard {
namespace {

namespace dds = eprosima::fastdds::dds;
using nlohmann::json;

// A frame is pushed every tenth of a second while something moves or changes.
constexpr auto kFrame = std::chrono::milliseconds(100);
constexpr auto kManagerTimeout = std::chrono::seconds(5);
// Every browser tab keeps one server thread for its event stream.
constexpr std::size_t kHttpThreads = 24;

// What the DDS threads hand the main loop: samples, queued as they come.
struct Inbox {
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<wire::PlantSnapshot> snapshots;
  std::vector<wire::RequestStatus> requests;
  std::vector<wire::AgentStatus> statuses;
  std::vector<std::pair<std::uint8_t, std::int32_t>> gone;
  std::vector<wire::Command> commands;
  std::vector<wire::Report> reports;
};

// Listener threads only take and enqueue.
class Listener final : public dds::DataReaderListener {
 public:
  explicit Listener(Inbox& inbox) : inbox_(inbox) {}
  void on_data_available(dds::DataReader* reader) override {
    const std::string topic = reader->get_topicdescription()->get_name();
    if (topic == wire::topics::kAgentStatus) {
      take_statuses(reader);
    } else if (topic == wire::topics::kPlantState) {
      append(inbox_.snapshots, wire::Reader<wire::PlantSnapshot>(reader).take());
    } else if (topic == wire::topics::kRequestStatus) {
      append(inbox_.requests, wire::Reader<wire::RequestStatus>(reader).take());
    } else if (topic == wire::topics::kCommand) {
      append(inbox_.commands, wire::Reader<wire::Command>(reader).take());
    } else if (topic == wire::topics::kReport) {
      append(inbox_.reports, wire::Reader<wire::Report>(reader).take());
    }
    inbox_.arrived.notify_one();
  }

 private:
  template <class T>
  void append(std::vector<T>& to, std::vector<T> samples) {
    std::lock_guard lock(inbox_.mutex);
    for (auto& s : samples) to.push_back(std::move(s));
  }
  // An instance no longer alive is an agent whose writer went: its key is
  // known from the instance's earlier samples.
  void take_statuses(dds::DataReader* reader) {
    wire::AgentStatus sample;
    dds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      std::lock_guard lock(inbox_.mutex);
      if (info.valid_data) {
        key_of_[info.instance_handle] = {sample.kind(), sample.index()};
        inbox_.statuses.push_back(sample);
      } else if (const auto it = key_of_.find(info.instance_handle); it != key_of_.end()) {
        inbox_.gone.push_back(it->second);
      }
    }
  }
  Inbox& inbox_;
  std::map<dds::InstanceHandle_t, std::pair<std::uint8_t, std::int32_t>> key_of_;
};

// The latest frame for the HTTP threads, and the view their actions change.
struct Shared {
  std::mutex mutex;
  std::condition_variable fresh;
  std::string state;       // the latest state JSON
  std::uint64_t frame{0};  // counts frames
  bool closing{false};
};

struct Options {
  wire::CommonOptions common;
  int http_port{8080};
  std::string listen{"127.0.0.1"};
  std::string token_file;
};

json action_reply(bool ok, const std::string& reason, const std::string& text = {}) {
  return {{"ok", ok}, {"reason", reason}, {"text", text}};
}

// Turns a page's action into a manager request, or says why it cannot.
std::variant<wire::UserRequest, std::string> request_of(const json& a, const core::PlantConfig& cfg) {
  if (!a.is_object() || !a.contains("kind") || !a["kind"].is_string()) return std::string("no \"kind\" in the action");
  const auto kind = a["kind"].get<std::string>();
  if (kind == "audit") return clients::audit_request();
  if (kind == "cancel") {
    if (!a.contains("request") || !a["request"].is_number_unsigned())
      return std::string("cancel needs \"request\", a request id");
    return clients::cancel_request(a["request"].get<std::uint64_t>());
  }
  if (kind == "service") {
    if (!a.contains("agent") || !a["agent"].is_string() || !a.contains("in_service") || !a["in_service"].is_boolean())
      return std::string("service needs \"agent\" (a name) and \"in_service\" (true or false)");
    core::AgentId id;
    const auto name = a["agent"].get<std::string>();
    if (!core::parse_agent(name, id) || !wire::value(wire::from_wire(wire::to_wire(id), cfg)))
      return "no agent " + name + " in this plant";
    return clients::service_request(name, a["in_service"].get<bool>());
  }
  return "unknown action \"" + kind + "\" (service, audit or cancel)";
}

int run(const Options& o, const core::PlantConfig& cfg) {
  wire::ShutdownSignals signals;
  std::optional<std::string> token;
  if (!o.token_file.empty()) {
    auto t = read_token(o.token_file);
    if (auto* err = std::get_if<TokenError>(&t)) {
      std::cerr << "mhm_dashboard: " << err->message << "\n";
      return 2;
    }
    token = std::get<std::string>(t);
  }

  auto made = wire::Node::create(wire::node_options(o.common, "mhm_dashboard", "viewer"));
  if (auto* err = std::get_if<wire::NodeError>(&made)) {
    std::cerr << "mhm_dashboard: " << err->message << "\n";
    return 3;
  }
  auto node = std::get<std::unique_ptr<wire::Node>>(std::move(made));
  Inbox inbox;
  Listener listener(inbox);
  const auto limits = wire::limits_for(cfg);
  node->reader<wire::PlantSnapshot>(wire::topics::kPlantState, wire::qos::snapshot_reader(), &listener);
  node->reader<wire::RequestStatus>(wire::topics::kRequestStatus, wire::qos::request_status_reader(limits), &listener);
  node->reader<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_reader(limits), &listener,
                                  wire::kEveryAgent);
  node->reader<wire::Command>(wire::topics::kCommand, wire::qos::stream_reader(), &listener, wire::kEveryAgent);
  node->reader<wire::Report>(wire::topics::kReport, wire::qos::stream_reader(), &listener, wire::kEveryAgent);

  // Actions go through a client of the manager, only when they can be allowed.
  std::unique_ptr<clients::ManagerClient> manager;
  std::mutex manager_mutex;
  if (token) {
    auto c = clients::ManagerClient::create(wire::node_options(o.common, "mhm_dashboard/actions", "operator"));
    if (auto* err = std::get_if<wire::NodeError>(&c)) {
      std::cerr << "mhm_dashboard: " << err->message << "\n";
      return 3;
    }
    manager = std::get<std::unique_ptr<clients::ManagerClient>>(std::move(c));
  }

  PlantView view(cfg, o.common.time_scale);
  std::mutex view_mutex;  // the main loop and the action handlers
  Shared shared;
  const std::string geometry = view.geometry_json().dump();

  httplib::Server http;
  http.new_task_queue = [] { return new httplib::ThreadPool(kHttpThreads); };
  for (const auto& asset : web_assets()) {
    const std::string path = asset.path == "/index.html" ? std::string("/") : std::string(asset.path);
    http.Get(path, [asset](const httplib::Request&, httplib::Response& res) {
      res.set_content(std::string(asset.content), std::string(asset.type));
    });
  }
  http.Get("/api/geometry",
           [&](const httplib::Request&, httplib::Response& res) { res.set_content(geometry, "application/json"); });
  http.Get("/api/state", [&](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(shared.mutex);
    res.set_content(shared.state, "application/json");
  });
  http.Get("/api/config", [&](const httplib::Request&, httplib::Response& res) {
    res.set_content(json{{"actions", token.has_value()},
                         {"why_read_only", token ? "" : "started without --token-file: the page is read-only"}}
                        .dump(),
                    "application/json");
  });
  http.Get("/metrics", [&](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(view_mutex);
    res.set_content(view.metrics_text(), "text/plain; version=0.0.4");
  });
  http.Get("/api/events", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    auto seen = std::make_shared<std::uint64_t>(0);
    res.set_chunked_content_provider("text/event-stream", [&shared, seen](std::size_t, httplib::DataSink& sink) {
      std::string frame;
      {
        std::unique_lock lock(shared.mutex);
        shared.fresh.wait_for(lock, std::chrono::seconds(2), [&] { return shared.closing || shared.frame != *seen; });
        if (shared.closing) return false;
        if (shared.frame == *seen) {
          frame = ": idle\n\n";
        } else {
          *seen = shared.frame;
          frame = "data: " + shared.state + "\n\n";
        }
      }
      return sink.write(frame.data(), frame.size());
    });
  });
  http.Post("/api/action", [&](const httplib::Request& req, httplib::Response& res) {
    const auto refuse = [&](int status, const std::string& reason) {
      res.status = status;
      res.set_content(action_reply(false, reason).dump(), "application/json");
    };
    if (!token) return refuse(403, "read-only: the dashboard was started without --token-file");
    if (!tokens_equal(req.get_header_value("X-MHM-Token"), *token))
      return refuse(403, "the token is missing or wrong (header X-MHM-Token)");
    const auto body = json::parse(req.body, nullptr, false);
    if (body.is_discarded()) return refuse(400, "the body is not JSON");
    auto request = request_of(body, cfg);
    if (auto* why = std::get_if<std::string>(&request)) return refuse(400, *why);
    const auto sent = std::get<wire::UserRequest>(request);
    std::variant<wire::UserReply, clients::NoAnswer> answer;
    {
      std::lock_guard lock(manager_mutex);
      answer = manager->call(sent, kManagerTimeout);
    }
    if (const auto* none = std::get_if<clients::NoAnswer>(&answer)) return refuse(504, none->what);
    const auto& reply = std::get<wire::UserReply>(answer);
    if (!reply.ok()) {
      const auto code = static_cast<core::RejectReason>(reply.code());
      return refuse(
          409, std::string("refused by the manager (") + core::to_string(code) + "): " + reply.reason().to_string());
    }
    if (body["kind"] == "service") {
      core::AgentId id;
      if (core::parse_agent(sent.agent().to_string(), id)) {
        std::lock_guard lock(view_mutex);
        view.on_operator_service(id, sent.in_service());
      }
    }
    res.set_content(action_reply(true, "", reply.text().to_string()).dump(), "application/json");
  });

  if (!http.bind_to_port(o.listen, o.http_port)) {
    std::cerr << "mhm_dashboard: cannot listen on " << o.listen << ":" << o.http_port
              << " (in use, or not an address of this host)\n";
    return 3;
  }
  std::thread server([&] { http.listen_after_bind(); });
  std::cout << "mhm_dashboard: http://" << o.listen << ":" << o.http_port << "/ (domain " << o.common.domain
            << (token ? ", actions with the token" : ", read-only") << ")" << std::endl;

  std::atomic<bool> stop{false};
  signals.on_signal([&](int) {
    stop = true;
    inbox.arrived.notify_all();
  });

  auto next_frame = WallClock::now();
  while (!stop) {
    bool changed = false;
    {
      std::unique_lock lock(inbox.mutex);
      inbox.arrived.wait_until(lock, next_frame, [&] { return stop.load(); });
      Inbox taken;
      std::swap(taken.snapshots, inbox.snapshots);
      std::swap(taken.requests, inbox.requests);
      std::swap(taken.statuses, inbox.statuses);
      std::swap(taken.gone, inbox.gone);
      std::swap(taken.commands, inbox.commands);
      std::swap(taken.reports, inbox.reports);
      lock.unlock();
      const auto now = WallClock::now();
      std::lock_guard view_lock(view_mutex);
      for (const auto& s : taken.snapshots) view.on_snapshot(s, now);
      for (const auto& s : taken.requests) view.on_request_status(s);
      for (const auto& s : taken.statuses) view.on_agent_status(s);
      for (const auto& [kind, index] : taken.gone) {
        if (kind <= static_cast<std::uint8_t>(core::AgentKind::SwitchingMatrix))
          view.on_agent_gone(core::AgentId{static_cast<core::AgentKind>(kind), index});
      }
      for (const auto& c : taken.commands) view.on_command(c, now);
      for (const auto& r : taken.reports) view.on_report(r);
      changed = !taken.snapshots.empty() || !taken.requests.empty() || !taken.statuses.empty() || !taken.gone.empty() ||
                !taken.commands.empty() || !taken.reports.empty();
    }
    const auto now = WallClock::now();
    if (now < next_frame) continue;
    std::string state;
    bool moving = false;
    {
      std::lock_guard view_lock(view_mutex);
      state = view.state_json(now).dump();
      moving = view.moving(now);
    }
    {
      std::lock_guard lock(shared.mutex);
      if (changed || moving || state != shared.state) {
        shared.state = std::move(state);
        ++shared.frame;
      }
    }
    shared.fresh.notify_all();
    next_frame = now + kFrame;
  }
  {
    std::lock_guard lock(shared.mutex);
    shared.closing = true;
  }
  shared.fresh.notify_all();
  http.stop();
  server.join();
  signals.stop_waiting();
  manager.reset();
  node.reset();
  return 0;
}

}  // namespace
}  // namespace mhm::dashboard

static int dashboard_main(int argc, char** argv) {
  using namespace mhm;
  CLI::App app("mhm_dashboard: the plant live in a browser, its metrics, and the operator's actions");
  dashboard::Options o;
  wire::add_common_options(app, o.common,
                           static_cast<unsigned>(wire::CommonFlag::Dds) |
                               static_cast<unsigned>(wire::CommonFlag::Config) |
                               static_cast<unsigned>(wire::CommonFlag::TimeScale));
  app.add_option("--http", o.http_port, "HTTP port")->check(CLI::Range(1, 65535))->capture_default_str();
  app.add_option("--listen", o.listen, "address to serve on (0.0.0.0: every interface)")->capture_default_str();
  app.add_option("--token-file", o.token_file, "file holding the operator's token; without it the page is read-only")
      ->check(CLI::ExistingFile);
  CLI11_PARSE(app, argc, argv);
  auto cfg = wire::load_config(o.common);
  if (auto* err = std::get_if<std::string>(&cfg)) {
    std::cerr << "config refused: " << *err << "\n";
    return 2;
  }
  return dashboard::run(o, std::get<core::PlantConfig>(cfg));
}

// The client's participant is not deleted (mhm/wire/node.hpp, exit_process).
int main(int argc, char** argv) {
  mhm::wire::keep_participants_to_exit();
  mhm::wire::exit_process(dashboard_main(argc, argv));
}
