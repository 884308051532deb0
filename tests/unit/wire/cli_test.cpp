// The shared flags: domain from --domain or MHM_DOMAIN, validated; transport
// choice; --posts replacing the plant file's.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>

#include "mhm/wire/cli.hpp"

namespace mhm::wire {
namespace {

struct Parsed {
  bool ok;
  CommonOptions options;
};

Parsed parse(std::vector<std::string> args,
             unsigned which = static_cast<unsigned>(CommonFlag::Dds) | static_cast<unsigned>(CommonFlag::TimeScale)) {
  CLI::App app("test");
  CommonOptions o;
  add_common_options(app, o, which, false);
  args.insert(args.begin(), "prog");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
    return {true, o};
  } catch (const CLI::ParseError&) {
    return {false, o};
  }
}

TEST(Cli, ARealTimePriorityOutsideOneTo99IsRefused) {
  const unsigned rt = static_cast<unsigned>(CommonFlag::Realtime);
  EXPECT_FALSE(parse({"--rt-priority", "0"}, rt).ok);
  EXPECT_FALSE(parse({"--rt-priority", "100"}, rt).ok);
  EXPECT_FALSE(parse({"--rt-priority", "10"}).ok) << "not a flag of this set";
  EXPECT_EQ(parse({}, rt).options.rt_priority, 0) << "the default scheduling unless asked";
}

TEST(Cli, DomainFromFlagThenEnvironment) {
  ::unsetenv("MHM_DOMAIN");
  EXPECT_EQ(parse({}).options.domain, 0);
  EXPECT_EQ(parse({"--domain", "17"}).options.domain, 17);
  ::setenv("MHM_DOMAIN", "42", 1);
  EXPECT_EQ(parse({}).options.domain, 42);
  EXPECT_EQ(parse({"--domain", "3"}).options.domain, 3);
  ::unsetenv("MHM_DOMAIN");
}

TEST(Cli, RefusesDomainOutsideZeroTo232) {
  EXPECT_TRUE(parse({"--domain", "232"}).ok);
  EXPECT_FALSE(parse({"--domain", "233"}).ok);
  EXPECT_FALSE(parse({"--domain", "-1"}).ok);
  EXPECT_FALSE(parse({"--domain", "x"}).ok);
}

TEST(Cli, TransportDefaultsToUdp) {
  const auto p = parse({});
  EXPECT_EQ(node_options(p.options, "n").transport, Transport::Udp);
  EXPECT_EQ(node_options(parse({"--transport", "shm"}).options, "n").transport, Transport::Shm);
  EXPECT_EQ(node_options(parse({"--transport", "default"}).options, "n").transport, Transport::Builtin);
  EXPECT_FALSE(parse({"--transport", "tcp"}).ok);
}

TEST(Cli, SecurityFromFlagThenEnvironmentAndTheIdentityDefaultsToTheProcesss) {
  ::unsetenv("MHM_SECURITY");
  EXPECT_TRUE(node_options(parse({}).options, "n").security_dir.empty()) << "no security unless asked";
  ::setenv("MHM_SECURITY", "/etc/mhm/pki", 1);
  const auto from_env = node_options(parse({}).options, "mhm_manager", "manager");
  EXPECT_EQ(from_env.security_dir, "/etc/mhm/pki");
  EXPECT_EQ(from_env.identity, "manager");
  ::unsetenv("MHM_SECURITY");
  EXPECT_EQ(node_options(parse({"--security", "d"}).options, "player/4").identity, "player/4");
  EXPECT_EQ(node_options(parse({"--security", "d", "--identity", "kiosk"}).options, "mhmctl", "operator").identity,
            "kiosk");
}

TEST(Cli, AMissingSecurityFileIsNamedAndAnIdentityCannotLeaveItsDirectory) {
  NodeOptions o;
  o.security_dir = "/nonexistent/pki";
  o.identity = "player/4";
  const auto missing = security_files(o);
  ASSERT_TRUE(std::holds_alternative<std::string>(missing));
  EXPECT_NE(std::get<std::string>(missing).find("cannot read /nonexistent/pki/ca.pem"), std::string::npos)
      << std::get<std::string>(missing);
  for (const char* bad : {"../manager", "player/../manager", "/etc", ""}) {
    o.identity = bad;
    const auto refused = security_files(o);
    ASSERT_TRUE(std::holds_alternative<std::string>(refused)) << bad;
    EXPECT_EQ(std::get<std::string>(refused).find("cannot read"), std::string::npos) << std::get<std::string>(refused);
  }
}

TEST(Cli, TimeScaleMustBePositive) {
  EXPECT_DOUBLE_EQ(parse({"--time-scale", "50"}).options.time_scale, 50.0);
  EXPECT_FALSE(parse({"--time-scale", "0"}).ok);
  EXPECT_FALSE(parse({"--time-scale", "-2"}).ok);
}

TEST(Cli, PostsReplaceThePlantFilesAndAreValidated) {
  const auto plain = parse({"--config", MHM_PLANT_YAML}, kAllFlags);
  ASSERT_TRUE(plain.ok);
  auto loaded = load_config(plain.options);
  ASSERT_TRUE(std::holds_alternative<core::PlantConfig>(loaded)) << std::get<std::string>(loaded);
  EXPECT_EQ(std::get<core::PlantConfig>(loaded).posts, 30) << "launch/plant.yaml's";

  const auto more = parse({"--config", MHM_PLANT_YAML, "--posts", "200"}, kAllFlags);
  ASSERT_TRUE(more.ok);
  loaded = load_config(more.options);
  ASSERT_TRUE(std::holds_alternative<core::PlantConfig>(loaded)) << std::get<std::string>(loaded);
  EXPECT_EQ(std::get<core::PlantConfig>(loaded).posts, 200);

  EXPECT_FALSE(parse({"--config", MHM_PLANT_YAML, "--posts", "0"}, kAllFlags).ok);
  EXPECT_FALSE(parse({"--posts", "2"}).ok) << "only where the plant is read";
}

// An agent's status lists its peers' links (mhm.idl EndpointMatch): a plant
// too wide for that bound is refused with the reason, not left unready.
TEST(Cli, APlantTooWideForTheAgentsStatusIsRefused) {
  const std::string path = ::testing::TempDir() + "/wide_plant.yaml";
  {
    std::ofstream out(path);
    std::ifstream in(MHM_PLANT_YAML);
    for (std::string line; std::getline(in, line);)
      out << (line.rfind("columns:", 0) == 0 ? std::string("columns: 40") : line) << "\n";
  }
  const auto wide = parse({"--config", path}, kAllFlags);
  ASSERT_TRUE(wide.ok);
  const auto loaded = load_config(wide.options);
  ASSERT_TRUE(std::holds_alternative<std::string>(loaded)) << "40 columns accepted";
  EXPECT_NE(std::get<std::string>(loaded).find("columns + players per column is 43"), std::string::npos)
      << std::get<std::string>(loaded);
}

}  // namespace
}  // namespace mhm::wire
