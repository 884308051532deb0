// The secured plant (DDS Security, launch/make-pki.sh) over loopback: it
// comes up and serves, and who has no right is kept out. Each attack is
// tried against the running plant, which serves a play after them all.
// Domain 230.
#include <chrono>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "eventually.hpp"
#include "mhm/core/config.hpp"
#include "mhm/wire/node.hpp"
#include "mhm/wire/partitions.hpp"
#include "mhm/wire/qos.hpp"
#include "mhm/wire/topics.hpp"
#include "process_group.hpp"

namespace mhm::testing {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

const std::string kBinDir = fs::path(MHM_LAUNCH_BIN).parent_path().string();

// A PKI for `plant` in `dir`, made afresh (another call, another CA).
void make_pki(const std::string& plant, const fs::path& dir) {
  fs::remove_all(dir);
  const auto made = run_command("/bin/bash", {MHM_MAKE_PKI, plant, dir.string(), "--bin-dir", kBinDir},
                                fs::temp_directory_path().string(), 120s);
  ASSERT_EQ(made.code, 0) << made.out << made.err;
}

class SecuredPlant : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    make_pki(MHM_PLANT_YAML, pki());
    make_pki(MHM_PLANT_YAML, rogue());
  }
  static fs::path pki() { return fs::temp_directory_path() / "mhm_security_test_pki"; }
  static fs::path rogue() { return fs::temp_directory_path() / "mhm_security_test_rogue_pki"; }
  static wire::NodeOptions node(int domain, const fs::path& security, const std::string& identity) {
    wire::NodeOptions o;
    o.name = "it_" + identity;
    o.domain = domain;
    o.security_dir = security.string();
    o.identity = identity;
    return o;
  }
  CommandResult mhmctl(int domain, const std::vector<std::string>& args, const std::string& role = "operator") {
    // A new secured participant authenticates with every process of the
    // plant first: seconds, not the 5 s mhmctl waits by default.
    std::vector<std::string> all{
        "--domain", std::to_string(domain), "--security", pki().string(), "--role", role, "--timeout", "30"};
    all.insert(all.end(), args.begin(), args.end());
    return run_mhmctl(all, fs::temp_directory_path().string(), 90s);
  }
  // The agent statuses a participant hears within `within` (all of them: sooner).
  static std::size_t statuses_heard(wire::Node& n, const core::PlantConfig& cfg, std::chrono::seconds within) {
    auto reader = n.reader<wire::AgentStatus>(
        wire::topics::kAgentStatus, wire::qos::agent_status_reader(wire::limits_for(cfg)), nullptr, wire::kEveryAgent);
    std::set<std::pair<int, int>> seen;
    const auto until = Clock::now() + within;
    while (Clock::now() < until && static_cast<int>(seen.size()) < wire::agent_count(cfg)) {
      for (const auto& s : reader.take()) seen.insert({s.kind(), s.index()});
      std::this_thread::sleep_for(100ms);
    }
    return seen.size();
  }
};

TEST_F(SecuredPlant, ServesAndKeepsOutWhoHasNoRight) {
  const int domain = 230;
  const auto cfg = std::get<core::PlantConfig>(core::load_plant_config(MHM_PLANT_YAML));
  ProcessGroup group(fs::temp_directory_path().string());
  const std::string name = "mhm_security_test_230";
  fs::remove(group.log_path(name));
  const auto t0 = Clock::now();
  group.start(name, MHM_LAUNCH_BIN,
              {MHM_PLANT_YAML, "--domain", std::to_string(domain), "--time-scale", "50", "--security", pki().string()});
  const auto log = [&] { return read_text(group.log_path(name)); };
  ASSERT_TRUE(eventually([&] { return log().find("every agent in service (22)") != std::string::npos; }, 240s))
      << log();
  std::printf("secured plant: every agent in service %.1f s after the launch\n",
              std::chrono::duration<double>(Clock::now() - t0).count());

  // A participant without certificates: it hears nothing, and its
  // commands reach nobody (no writer of it ever matches).
  {
    wire::NodeOptions plain;
    plain.name = "it_intruder";
    plain.domain = domain;
    auto made = wire::Node::create(plain);
    auto& n = *std::get<std::unique_ptr<wire::Node>>(made);
    auto commands = n.writer<wire::Command>(wire::topics::kCommand, wire::qos::stream_writer(), nullptr,
                                            wire::partition_of(core::linear_element(0)));
    // Past the authentication bound (Node: a peer discovered and not
    // authenticated makes a process join again), which an intruder must not
    // trigger: it is refused, not pending.
    EXPECT_EQ(statuses_heard(n, cfg, wire::kAuthenticationBound + 5s), 0u)
        << "a participant without certificates heard the plant";
    wire::dds::PublicationMatchedStatus matched;
    commands.raw()->get_publication_matched_status(matched);
    EXPECT_EQ(matched.total_count, 0) << "its command writer matched an agent";
  }
  // One with a certificate of another CA: the same.
  {
    auto options = node(domain, rogue(), "viewer");
    options.name = "it_rogue";
    auto made = wire::Node::create(options);
    ASSERT_TRUE(std::holds_alternative<std::unique_ptr<wire::Node>>(made)) << std::get<wire::NodeError>(made).message;
    EXPECT_EQ(statuses_heard(*std::get<std::unique_ptr<wire::Node>>(made), cfg, 10s), 0u)
        << "a participant of another CA heard the plant";
  }
  EXPECT_EQ(log().find("it_intruder"), std::string::npos) << "the intruder made a process join again:\n" << log();
  EXPECT_EQ(log().find("it_rogue"), std::string::npos) << log();
  // The plant's own viewer hears every agent (the two above were not just too early).
  {
    auto made = wire::Node::create(node(domain, pki(), "viewer"));
    EXPECT_EQ(statuses_heard(*std::get<std::unique_ptr<wire::Node>>(made), cfg, 60s),
              static_cast<std::size_t>(wire::agent_count(cfg)));
  }
  // An agent identity cannot write in another agent's partition: its
  // permissions refuse the writer (and every reader's side would refuse it).
  {
    auto made = wire::Node::create(node(domain, pki(), "player/1"));
    auto& n = *std::get<std::unique_ptr<wire::Node>>(made);
    EXPECT_THROW(n.writer<wire::Report>(wire::topics::kReport, wire::qos::stream_writer(), nullptr,
                                        wire::partition_of(core::player(2))),
                 std::logic_error);
    EXPECT_THROW(n.writer<wire::Command>(wire::topics::kCommand, wire::qos::stream_writer(), nullptr,
                                         wire::partition_of(core::player(1))),
                 std::logic_error)
        << "an agent commands nobody";
  }
  // A kiosk may not take an agent out of service: asking in its own role,
  // the manager refuses the kind; asking as an operator, its permissions
  // refuse the writer.
  const auto as_kiosk = mhmctl(domain, {"service", "--agent", "linear_element/1", "out"}, "kiosk");
  EXPECT_NE(as_kiosk.code, 0);
  EXPECT_NE(as_kiosk.err.find("a kiosk may not ask for service"), std::string::npos) << as_kiosk.err;
  const auto posing = mhmctl(domain, {"--identity", "kiosk", "service", "--agent", "linear_element/1", "out"});
  EXPECT_NE(posing.code, 0);
  EXPECT_NE(posing.err.find("not allowed by the permissions of identity 'kiosk'"), std::string::npos) << posing.err;

  // Nothing of it reached the plant: every agent still in service, and a
  // kiosk's play is served.
  const auto status = mhmctl(domain, {"status"});
  EXPECT_NE(status.out.find("out of service: none"), std::string::npos) << status.out << status.err;
  const auto played =
      mhmctl(domain, {"play", "--user", "ana", "--post", "3", "--disc", "117", "--wait", "60"}, "kiosk");
  EXPECT_EQ(played.code, 0) << played.out << played.err;
  group.signal(name, SIGTERM);
  EXPECT_TRUE(group.wait_exit(name, 30s)) << log();
}

// A larger plant file gets matching identities: one per agent it implies.
TEST(MakePki, ALargerPlantGetsAnIdentityPerAgent) {
  const fs::path dir = fs::temp_directory_path() / "mhm_security_test_pki_20";
  make_pki(MHM_SOURCE_DIR "/launch/plant-20.yaml", dir);
  const auto cfg = std::get<core::PlantConfig>(core::load_plant_config(MHM_SOURCE_DIR "/launch/plant-20.yaml"));
  for (const auto& agent : wire::every_agent_partition(cfg)) {
    for (const char* file : {"cert.pem", "key.pem", "permissions.p7s"})
      EXPECT_TRUE(fs::exists(dir / agent / file)) << agent << "/" << file;
  }
  for (const char* id : {"manager", "kiosk", "operator", "viewer"}) EXPECT_TRUE(fs::exists(dir / id / "cert.pem"));
  // An agent of the larger plant reads its own column's players, not a fifth column's.
  const std::string xml = read_text((dir / "linear_element/19/permissions.xml").string());
  EXPECT_NE(xml.find("<partition>player/59</partition>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<partition>player/0</partition>"), std::string::npos) << xml;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mhm::testing
