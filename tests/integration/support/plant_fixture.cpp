#include "plant_fixture.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "mhm/wire/agent_status.hpp"
#include "mhm/wire/convert.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/topics.hpp"

namespace mhm::testing {

namespace fs = std::filesystem;
namespace dds = eprosima::fastdds::dds;
using namespace std::chrono_literals;

// Keeps the newest status of every agent (listener: store only).
class Plant::TruthReader final : public dds::DataReaderListener {
 public:
  TruthReader(const wire::NodeOptions& options, const core::PlantConfig& cfg) {
    auto made = wire::Node::create(options);
    if (auto* err = std::get_if<wire::NodeError>(&made)) throw std::runtime_error(err->message);
    node_ = std::get<std::unique_ptr<wire::Node>>(std::move(made));
    node_->reader<wire::AgentStatus>(wire::topics::kAgentStatus, wire::qos::agent_status_reader(wire::limits_for(cfg)),
                                     this, wire::kEveryAgent);
  }
  ~TruthReader() override { node_.reset(); }
  void on_data_available(dds::DataReader* reader) override {
    for (auto& s : wire::Reader<wire::AgentStatus>(reader).take()) {
      std::lock_guard lock(mutex_);
      latest_[{static_cast<int>(s.kind()), static_cast<int>(s.index())}] = s;
    }
  }
  std::map<std::pair<int, int>, wire::AgentStatus> latest() {
    std::lock_guard lock(mutex_);
    return latest_;
  }

 private:
  std::unique_ptr<wire::Node> node_;
  std::mutex mutex_;
  std::map<std::pair<int, int>, wire::AgentStatus> latest_;
};

namespace {

std::string make_dir(int domain) {
  const std::string dir =
      (fs::temp_directory_path() / ("mhm-it-" + std::to_string(::getpid()) + "-" + std::to_string(domain))).string();
  fs::create_directories(dir);
  return dir;
}

std::string write_config(const std::string& dir, const PlantOptions& o) {
  YAML::Node plant = YAML::LoadFile(MHM_SOURCE_DIR "/launch/plant.yaml");
  // A starved process (23 of them on a small shared machine) may take
  // seconds to report: a generous margin (wall seconds, see mhm_manager)
  // keeps that from passing for a fault. Tests of timeouts set their own.
  plant["planner"]["timeout_margin_s"] = 10.0;
  if (o.edit_config) o.edit_config(plant);
  const std::string path = dir + "/plant.yaml";
  std::ofstream(path) << plant << "\n";
  return path;
}

core::PlantConfig load(const std::string& path) {
  auto loaded = core::load_plant_config(path);
  if (auto* err = std::get_if<core::ConfigError>(&loaded)) throw std::runtime_error(err->message());
  return std::get<core::PlantConfig>(loaded);
}

wire::NodeOptions node_options(int domain, const std::string& name) {
  wire::NodeOptions n;
  n.name = name;
  n.domain = domain;
  n.transport = wire::Transport::Udp;
  return n;
}

// The agent processes of a plant: name, binary, extra arguments.
struct AgentProcess {
  std::string name;
  std::string binary;
  std::vector<std::string> args;
};

std::vector<AgentProcess> agent_processes(const core::PlantConfig& cfg) {
  std::vector<AgentProcess> agents;
  for (int c = 0; c < cfg.columns; ++c) {
    agents.push_back({"linear_element_" + std::to_string(c), MHM_LINEAR_ELEMENT_BIN, {"--id", std::to_string(c)}});
  }
  for (int p = 0; p < cfg.players(); ++p) {
    agents.push_back({"player_" + std::to_string(p), MHM_PLAYER_BIN, {"--id", std::to_string(p)}});
  }
  agents.push_back({"carousel", MHM_CAROUSEL_BIN, {}});
  agents.push_back({"switching_matrix", MHM_SWITCHING_MATRIX_BIN, {}});
  return agents;
}

std::string to_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

Plant::Plant(const std::string& test_name, PlantOptions options)
    : options_(std::move(options)),
      domain_(domain_for(test_name)),
      dir_(make_dir(domain_)),
      config_path_(write_config(dir_, options_)),
      config_(load(config_path_)),
      processes_(dir_) {}

Plant::~Plant() {
  // The processes first: each must end with exit code 0 (ProcessGroup), and
  // the goodbye of the test's own participants, deleted while the plant ran,
  // could make one abort (mhm/wire/node.hpp, exit_process).
  processes_.stop_all();
  client_.reset();
  truth_.reset();
  if (!std::getenv("MHM_KEEP_LOGS")) fs::remove_all(dir_);
}

std::string Plant::start(std::chrono::seconds timeout) {
  const auto started = Clock::now();
  const std::vector<std::string> common{"--config",    config_path_, "--domain",     std::to_string(domain_),
                                        "--transport", "udp",        "--time-scale", to_text(options_.time_scale)};
  for (const auto& a : agent_processes(config_)) {
    auto args = a.args;
    args.insert(args.end(), common.begin(), common.end());
    args.insert(args.end(), options_.agent_args.begin(), options_.agent_args.end());
    if (options_.agent_state_files) args.insert(args.end(), {"--state-file", dir_ + "/" + a.name + ".state"});
    launched_[a.name] = {a.binary, args};
    processes_.start(a.name, a.binary, args);
  }
  auto manager_args = common;
  manager_args.insert(manager_args.end(), options_.manager_args.begin(), options_.manager_args.end());
  launched_["manager"] = {MHM_MANAGER_BIN, manager_args};
  processes_.start("manager", MHM_MANAGER_BIN, manager_args);
  truth_ = std::make_unique<TruthReader>(node_options(domain_, "it_truth"), config_);
  auto made = clients::ManagerClient::create(node_options(domain_, "it_client"));
  if (auto* err = std::get_if<wire::NodeError>(&made)) return err->message;
  client_ = std::get<std::unique_ptr<clients::ManagerClient>>(std::move(made));

  const auto deadline = started + timeout;
  const std::size_t agents = static_cast<std::size_t>(wire::agent_count(config_));
  while (Clock::now() < deadline) {
    if (!processes_.running("manager")) return "mhm_manager exited; see " + processes_.log_path("manager");
    const auto s = client_->snapshot(0ms);
    if (agents_seen() == agents && s && s->out_of_service().empty()) {
      discovery_s_ = std::chrono::duration<double>(Clock::now() - started).count();
      return {};
    }
    std::this_thread::sleep_for(10ms);
  }
  return "the plant was not up within the timeout: " + std::to_string(agents_seen()) + " of " + std::to_string(agents) +
         " agents seen, logs in " + dir_;
}

void Plant::relaunch(const std::string& name, const std::vector<std::string>& extra_args) {
  const auto& [binary, first_args] = launched_.at(name);
  auto args = first_args;
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  processes_.start(name, binary, args);
}

std::size_t Plant::agents_seen() { return truth_ ? truth_->latest().size() : 0; }

std::variant<std::uint64_t, core::Rejection> Plant::result_of(const wire::UserRequest& r) {
  auto answer = client_->call(r, 10s);
  if (auto* n = std::get_if<clients::NoAnswer>(&answer)) return core::Rejection{core::RejectReason::Malformed, n->what};
  const auto& reply = std::get<wire::UserReply>(answer);
  if (!reply.ok()) return core::Rejection{static_cast<core::RejectReason>(reply.code()), reply.reason().to_string()};
  return reply.request_id();
}

std::variant<std::uint64_t, core::Rejection> Plant::play(const std::string& user, int post, int disc) {
  return result_of(clients::play_request(user, post, disc));
}

std::variant<std::uint64_t, core::Rejection> Plant::stop(const std::string& user) {
  return result_of(clients::stop_request(user));
}

std::optional<wire::RequestStatus> Plant::wait_for(std::uint64_t id, core::RequestState state,
                                                   std::chrono::seconds timeout) {
  const auto reached = [state](const wire::RequestStatus& s) {
    const auto now = static_cast<core::RequestState>(s.state());
    return now == state || core::is_final(now);
  };
  auto s = client_->wait_status(id, reached, Clock::now() + timeout);
  if (!s || !reached(*s)) return std::nullopt;
  return s;
}

CommandResult Plant::mhmctl(const std::vector<std::string>& args) {
  std::vector<std::string> all{"--domain", std::to_string(domain_), "--transport", "udp", "--timeout", "10"};
  all.insert(all.end(), args.begin(), args.end());
  return run_mhmctl(all, dir_);
}

std::optional<wire::PlantSnapshot> Plant::fresh_snapshot(std::chrono::seconds timeout) {
  const auto before = client_->snapshot(0ms);
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    auto s = client_->snapshot(0ms);
    if (s && (!before || s->time_us() > before->time_us())) return s;
    std::this_thread::sleep_for(20ms);
  }
  return std::nullopt;
}

core::PlantState Plant::agents_truth() {
  core::PlantState truth = core::PlantState::empty(config_);
  for (const auto& [key, status] : truth_->latest()) {
    if (auto err = wire::adopt_status(status, config_, truth)) throw std::runtime_error(*err);
  }
  return truth;
}

core::PlantState believed_state(const wire::PlantSnapshot& s, const core::PlantConfig& cfg) {
  core::PlantState state = core::PlantState::empty(cfg);
  for (std::size_t d = 0; d < s.disc_place().size(); ++d) {
    auto place = wire::from_wire(s.disc_place()[d], cfg);
    if (const auto* p = wire::value(place)) state.put(static_cast<core::DiscId>(d), *p);
  }
  return state;
}

std::string disc_differences(const core::PlantState& believed, const core::PlantState& truth) {
  std::string out;
  for (core::DiscId d = 0; d < believed.discs(); ++d) {
    const core::Place b = believed.where(d);
    const core::Place t = d < truth.discs() ? truth.where(d) : core::Place{};
    if (b != t)
      out += "disc " + std::to_string(d) + ": manager " + core::to_string(b) + ", agents " + core::to_string(t) + "\n";
  }
  return out;
}

}  // namespace mhm::testing
