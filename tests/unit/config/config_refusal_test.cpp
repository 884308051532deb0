// Every way a plant file can be wrong is refused with the file, the dotted
// key and a problem that names the issue. One case per refusal.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "mhm/core/config.hpp"

namespace mhm::core {
namespace {

// A complete, valid plant: the mutations below break one thing each.
constexpr const char* kValidPlant = R"(
columns: 5
column: {shelves: 100, player_levels: [100, 101, 102], carousel_level: -1}
gripper: {v_max_m_s: 1.0, a_max_m_s2: 2.0, shelf_pitch_m: 0.025, pick_s: 1.5, place_s: 1.5}
carousel: {slots: 10, v_max_deg_s: 90.0, a_max_deg_s2: 180.0}
player: {load_s: 2.0, eject_s: 2.0}
matrix: {connect_s: 0.2}
posts: 30
discs: 480
planner: {policy: spt, timeout_factor: 3.0, timeout_margin_s: 2.0}
users: {default_priority: 1.0, max_active_requests: 2, max_requests_per_window: 10,
        window_s: 600.0, disqualify_s: 900.0}
housekeeper: {enabled: true, half_life_h: 6.0, idle_delay_s: 5.0, hysteresis: 0.25}
)";

ConfigError refused(const std::string& text) {
  auto result = parse_plant_config(text, "test.yaml");
  if (std::holds_alternative<PlantConfig>(result)) {
    ADD_FAILURE() << "accepted:\n" << text;
    return {};
  }
  return std::get<ConfigError>(result);
}

TEST(PlantConfigRefusal, TheBaseIsValid) {
  auto result = parse_plant_config(kValidPlant, "test.yaml");
  ASSERT_TRUE(std::holds_alternative<PlantConfig>(result)) << std::get<ConfigError>(result).message();
}

struct Refusal {
  std::string name;
  std::function<void(YAML::Node&)> mutate;
  std::string key;
  std::vector<std::string> problem_mentions;
};

void PrintTo(const Refusal& r, std::ostream* os) { *os << r.name; }

class PlantConfigRefuses : public ::testing::TestWithParam<Refusal> {};

TEST_P(PlantConfigRefuses, WithKeyAndProblem) {
  const Refusal& r = GetParam();
  YAML::Node plant = YAML::Load(kValidPlant);
  r.mutate(plant);
  const std::string text = YAML::Dump(plant);
  const ConfigError error = refused(text);
  EXPECT_EQ(error.file, "test.yaml");
  EXPECT_EQ(error.key, r.key) << error.message();
  for (const auto& word : r.problem_mentions) {
    EXPECT_NE(error.problem.find(word), std::string::npos)
        << "problem '" << error.problem << "' does not mention '" << word << "'";
  }
}

using N = YAML::Node;

Refusal set(std::string name, std::string section, std::string key, N value, std::vector<std::string> mentions) {
  auto mutate = [section, key, value](N& plant) {
    if (section.empty()) {
      plant[key] = value;
    } else {
      plant[section][key] = value;
    }
  };
  return {std::move(name), mutate, section.empty() ? key : section + "." + key, std::move(mentions)};
}

Refusal drop(std::string name, std::string section, std::string key, std::string problem) {
  auto mutate = [section, key](N& plant) {
    if (key.empty()) {
      plant.remove(section);
    } else {
      plant[section].remove(key);
    }
  };
  return {std::move(name), mutate, key.empty() ? section : section + "." + key, {problem}};
}

N levels(std::vector<int> v) { return N{v}; }

const std::vector<Refusal> kRefusals{
    // unknown keys, at every depth
    set("UnknownTopLevelKey", "", "colums", N{5}, {"unknown key"}),
    set("UnknownGripperKey", "gripper", "speed", N{1.0}, {"unknown key"}),
    set("UnknownKeyInOptionalSection", "planner", "polcy", N{"spt"}, {"unknown key"}),
    set("UnknownKeyInHousekeeper", "housekeeper", "enable", N{true}, {"unknown key"}),
    set("UnknownKeyInHints", "hints", "horizon", N{60}, {"unknown key"}),
    set("HintHorizonZero", "hints", "horizon_s", N{0.0}, {"greater than 0"}),
    set("HintReserveAllPlayers", "hints", "reserve_players", N{3}, {"below the players per column"}),
    set("HintLoadAboveOne", "hints", "max_load", N{1.5}, {"at most 1"}),
    // wrong types
    set("SpeedIsAWord", "gripper", "v_max_m_s", N{"fast"}, {"expected a number", "'fast'"}),
    set("ColumnsIsAFraction", "", "columns", N{2.5}, {"expected an integer", "'2.5'"}),
    set("SlotsIsAList", "carousel", "slots", levels({1, 2}), {"expected an integer", "a list"}),
    set("EnabledIsNotABool", "housekeeper", "enabled", N{"maybe"}, {"true or false", "'maybe'"}),
    set("PlayerLevelsIsANumber", "column", "player_levels", N{100}, {"expected a list"}),
    set("PlayerLevelIsAWord", "column", "player_levels", N{std::vector<std::string>{"100", "top"}},
        {"item 1", "expected an integer", "'top'"}),
    set("PolicyIsAMap", "planner", "policy", YAML::Load("{a: 1}"), {"expected a name", "a map"}),
    set("SpeedIsNotANumber", "gripper", "a_max_m_s2", N{".nan"}, {"expected a number"}),
    set("SpeedIsInfinite", "carousel", "v_max_deg_s", N{".inf"}, {"expected a number"}),
    set("SpeedIsEmpty", "gripper", "v_max_m_s", YAML::Load("~"), {"expected a number", "nothing"}),
    {"SectionIsNotAMap", [](N& p) { p["gripper"] = 3; }, "gripper", {"expected a section", "'3'"}},
    // missing sections and keys
    drop("MissingColumns", "columns", "", "missing section"),
    drop("MissingColumn", "column", "", "missing section"),
    drop("MissingGripper", "gripper", "", "missing section"),
    drop("MissingCarousel", "carousel", "", "missing section"),
    drop("MissingPlayer", "player", "", "missing section"),
    drop("MissingMatrix", "matrix", "", "missing section"),
    drop("MissingPosts", "posts", "", "missing section"),
    drop("MissingDiscs", "discs", "", "missing section"),
    drop("MissingKeyInRequiredSection", "gripper", "pick_s", "missing key"),
    drop("MissingShelves", "column", "shelves", "missing key"),
    // non-positive speeds, accelerations, pitch, durations
    set("ZeroGripperSpeed", "gripper", "v_max_m_s", N{0}, {"greater than 0", "0"}),
    set("NegativeGripperAcceleration", "gripper", "a_max_m_s2", N{-2.0}, {"greater than 0", "-2"}),
    set("ZeroShelfPitch", "gripper", "shelf_pitch_m", N{0.0}, {"greater than 0"}),
    set("ZeroPick", "gripper", "pick_s", N{0}, {"greater than 0"}),
    set("NegativePlace", "gripper", "place_s", N{-1.5}, {"greater than 0", "-1.5"}),
    set("ZeroCarouselSpeed", "carousel", "v_max_deg_s", N{0}, {"greater than 0"}),
    set("NegativeCarouselAcceleration", "carousel", "a_max_deg_s2", N{-1}, {"greater than 0"}),
    set("ZeroLoad", "player", "load_s", N{0}, {"greater than 0"}),
    set("ZeroEject", "player", "eject_s", N{0}, {"greater than 0"}),
    set("ZeroConnect", "matrix", "connect_s", N{0}, {"greater than 0"}),
    set("TimeoutFactorBelowOne", "planner", "timeout_factor", N{0.5}, {"at least 1", "0.5"}),
    // sizes
    set("ZeroColumns", "", "columns", N{0}, {"at least 1", "0"}),
    set("NegativeColumns", "", "columns", N{-3}, {"at least 1", "-3"}),
    set("ZeroShelves", "column", "shelves", N{0}, {"at least 1"}),
    set("ZeroSlots", "carousel", "slots", N{0}, {"at least 1"}),
    set("ZeroPosts", "", "posts", N{0}, {"at least 1"}),
    set("NegativeDiscs", "", "discs", N{-1}, {"at least 0", "-1"}),
    set("MoreDiscsThanShelves", "", "discs", N{501}, {"501", "500"}),
    {"PlantTooLargeToCount",
     [](N& p) {
       p["columns"] = 100000;
       p["column"]["shelves"] = 100000;
     },
     "columns",
     {"too large", "10000000000 shelves"}},
    // levels
    set("PlayerLevelOnAShelf", "column", "player_levels", levels({100, 42}),
        {"level 42", "collides with a shelf", "0..99"}),
    set("PlayerLevelAtShelfZero", "column", "player_levels", levels({0}), {"level 0", "shelf"}),
    set("DuplicatePlayerLevels", "column", "player_levels", levels({100, 101, 100}), {"level 100", "twice"}),
    set("NoPlayers", "column", "player_levels", levels({}), {"no players"}),
    set("CarouselLevelOnAShelf", "column", "carousel_level", N{5}, {"level 5", "shelf"}),
    set("CarouselLevelOnAPlayer", "column", "carousel_level", N{101}, {"level 101", "player"}),
    // manager parameters
    set("UnknownPolicy", "planner", "policy", N{"lifo"}, {"'lifo'", "fifo", "spt"}),
    set("ZeroHalfLife", "housekeeper", "half_life_h", N{0}, {"greater than 0"}),
    set("NegativeHysteresis", "housekeeper", "hysteresis", N{-0.1}, {"at least 0", "-0.1"}),
    set("ZeroActiveRequestLimit", "users", "max_active_requests", N{0}, {"at least 1"}),
    set("ZeroWindowLimit", "users", "max_requests_per_window", N{0}, {"at least 1"}),
    set("ZeroPriority", "users", "default_priority", N{0}, {"greater than 0"}),
};

INSTANTIATE_TEST_SUITE_P(Each, PlantConfigRefuses, ::testing::ValuesIn(kRefusals),
                         [](const auto& test) { return test.param.name; });

TEST(PlantConfigRefusal, DuplicateKey) {
  const auto error = refused(std::string{kValidPlant} + "columns: 6\n");
  EXPECT_EQ(error.key, "columns");
  EXPECT_NE(error.problem.find("duplicate key"), std::string::npos) << error.problem;
}

TEST(PlantConfigRefusal, YamlSyntaxErrorGivesLineAndColumn) {
  const auto error = refused("columns: 5\ncolumn: {shelves: [100\n");
  EXPECT_EQ(error.file, "test.yaml");
  EXPECT_EQ(error.key, "<yaml>");
  EXPECT_NE(error.problem.find("line "), std::string::npos) << error.problem;
  EXPECT_NE(error.problem.find("column "), std::string::npos) << error.problem;
}

TEST(PlantConfigRefusal, EmptyDocument) {
  const auto error = refused("");
  EXPECT_EQ(error.key, "<yaml>");
  EXPECT_NE(error.problem.find("empty"), std::string::npos) << error.problem;
}

TEST(PlantConfigRefusal, DocumentIsAList) {
  const auto error = refused("- 1\n- 2\n");
  EXPECT_EQ(error.key, "<yaml>");
  EXPECT_NE(error.problem.find("a list"), std::string::npos) << error.problem;
}

TEST(PlantConfigRefusal, MissingFile) {
  const std::string path = "/nonexistent/mhm/plant.yaml";
  auto result = load_plant_config(path);
  ASSERT_TRUE(std::holds_alternative<ConfigError>(result));
  const auto& error = std::get<ConfigError>(result);
  EXPECT_EQ(error.file, path);
  EXPECT_EQ(error.key, "<file>");
  EXPECT_NE(error.problem.find("cannot read"), std::string::npos) << error.problem;
}

TEST(PlantConfigRefusal, DirectoryIsNotAFile) {
  auto result = load_plant_config(std::filesystem::temp_directory_path().string());
  ASSERT_TRUE(std::holds_alternative<ConfigError>(result));
  EXPECT_EQ(std::get<ConfigError>(result).key, "<file>");
}

TEST(PlantConfigRefusal, FileWithBadValueNamesTheFile) {
  const auto path =
      std::filesystem::temp_directory_path() / ("mhm-config-test-" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out{path};
    out << kValidPlant << "\n";
  }
  auto ok = load_plant_config(path.string());
  EXPECT_TRUE(std::holds_alternative<PlantConfig>(ok));
  {
    std::ofstream out{path};
    out << std::string{kValidPlant}.replace(std::string{kValidPlant}.find("discs: 480"), 10, "discs: 9999");
  }
  auto bad = load_plant_config(path.string());
  std::filesystem::remove(path);
  ASSERT_TRUE(std::holds_alternative<ConfigError>(bad));
  const auto& error = std::get<ConfigError>(bad);
  EXPECT_EQ(error.file, path.string());
  EXPECT_EQ(error.key, "discs");
  EXPECT_EQ(error.message(), path.string() + ": discs: 9999 discs but only 500 shelves (5 columns x 100)");
}

}  // namespace
}  // namespace mhm::core
