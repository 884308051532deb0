#include "mhm/core/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <variant>

#include "mhm/core/high_level_planner.hpp"

namespace mhm::core {
namespace {

using Failure = std::optional<ConfigError>;

// ---------------------------------------------------------------- reading

// Where a key's value goes; the variant alternative is the expected type.
using Target = std::variant<int*, double*, bool*, std::string*, std::vector<int>*>;

struct Key {
  std::string_view name;
  Target target;
};

struct Section {
  std::string_view name;
  bool required;  // a required section must also spell out every key
  std::vector<Key> keys;
};

std::string join(const std::string& path, std::string_view name) {
  return path.empty() ? std::string{name} : path + "." + std::string{name};
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

// What a scalar key expects, in the words of the refusal.
template <class T>
constexpr const char* kExpected = "a value";
template <>
constexpr const char* kExpected<int> = "an integer";
template <>
constexpr const char* kExpected<double> = "a number";
template <>
constexpr const char* kExpected<bool> = "true or false";
template <>
constexpr const char* kExpected<std::string> = "a name";

template <class T>
bool decode(const YAML::Node& scalar, T& out) {
  return YAML::convert<T>::decode(scalar, out);
}
// A NaN or infinite speed would pass every "> 0" check or poison the timing.
bool decode(const YAML::Node& scalar, double& out) {
  return YAML::convert<double>::decode(scalar, out) && std::isfinite(out);
}
bool decode(const YAML::Node& scalar, std::string& out) {
  out = scalar.Scalar();
  return true;
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  Failure read_document(const YAML::Node& root, PlantConfig& cfg) const;

 private:
  Failure fail(std::string key, std::string problem) const {
    return ConfigError{file_, std::move(key), std::move(problem)};
  }
  Failure check_keys(const YAML::Node& map, const std::string& path, const std::vector<std::string_view>& known) const;
  Failure read_keys(const YAML::Node& map, const std::string& path, const std::vector<Key>& keys,
                    bool keys_required) const;
  Failure read_section(const YAML::Node& root, const Section& section) const;
  Failure read_value(const YAML::Node& node, const std::string& key, const Target& target) const;

  template <class T>
  Failure read_scalar(const YAML::Node& node, const std::string& key, T& out) const;
  Failure read_list(const YAML::Node& node, const std::string& key, std::vector<int>& out) const;

  std::string file_;
};

Failure Reader::check_keys(const YAML::Node& map, const std::string& path,
                           const std::vector<std::string_view>& known) const {
  std::set<std::string> seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) return fail(path.empty() ? "<yaml>" : path, "a key must be a name");
    const std::string& name = entry.first.Scalar();
    const std::string key = join(path, name);
    if (std::find(known.begin(), known.end(), name) == known.end()) return fail(key, "unknown key");
    // yaml-cpp keeps only one of two equal keys; silently dropping the other
    // would be a silent default.
    if (!seen.insert(name).second) return fail(key, "duplicate key");
  }
  return std::nullopt;
}

Failure Reader::read_keys(const YAML::Node& map, const std::string& path, const std::vector<Key>& keys,
                          bool keys_required) const {
  for (const auto& k : keys) {
    const std::string key = join(path, k.name);
    const YAML::Node value = map[std::string{k.name}];
    if (!value.IsDefined()) {
      if (keys_required) return fail(key, "missing key");
      continue;
    }
    if (auto f = read_value(value, key, k.target)) return f;
  }
  return std::nullopt;
}

Failure Reader::read_section(const YAML::Node& root, const Section& section) const {
  const std::string path{section.name};
  const YAML::Node node = root[path];
  if (!node.IsDefined()) {
    if (section.required) return fail(path, "missing section");
    return std::nullopt;
  }
  if (!node.IsMap()) return fail(path, "expected a section (a map of keys), got " + describe(node));
  std::vector<std::string_view> known;
  for (const auto& k : section.keys) known.push_back(k.name);
  if (auto f = check_keys(node, path, known)) return f;
  return read_keys(node, path, section.keys, section.required);
}

// Defined before its use in read_value: clang does not instantiate a member
// template of an internal class defined later in the file (the fuzz build).
template <class T>
Failure Reader::read_scalar(const YAML::Node& node, const std::string& key, T& out) const {
  T value{};
  if (!node.IsScalar() || !decode(node, value)) {
    return fail(key, std::string{"expected "} + kExpected<T> + ", got " + describe(node));
  }
  out = std::move(value);
  return std::nullopt;
}

Failure Reader::read_value(const YAML::Node& node, const std::string& key, const Target& target) const {
  return std::visit(
      [&](auto* out) -> Failure {
        if constexpr (std::is_same_v<decltype(out), std::vector<int>*>) {
          return read_list(node, key, *out);
        } else {
          return read_scalar(node, key, *out);
        }
      },
      target);
}

Failure Reader::read_list(const YAML::Node& node, const std::string& key, std::vector<int>& out) const {
  if (!node.IsSequence()) return fail(key, "expected a list of integers, got " + describe(node));
  std::vector<int> values;
  for (const auto& item : node) {
    int value = 0;
    if (!item.IsScalar() || !decode(item, value)) {
      return fail(key, "item " + std::to_string(values.size()) + ": expected an integer, got " + describe(item));
    }
    values.push_back(value);
  }
  out = std::move(values);
  return std::nullopt;
}

std::vector<Section> sections_of(PlantConfig& c) {
  return {
      {"column",
       true,
       {{"shelves", &c.column.shelves},
        {"player_levels", &c.column.player_levels},
        {"carousel_level", &c.column.carousel_level}}},
      {"gripper",
       true,
       {{"v_max_m_s", &c.gripper.v_max_m_s},
        {"a_max_m_s2", &c.gripper.a_max_m_s2},
        {"shelf_pitch_m", &c.gripper.shelf_pitch_m},
        {"pick_s", &c.gripper.pick_s},
        {"place_s", &c.gripper.place_s}}},
      {"carousel",
       true,
       {{"slots", &c.carousel.slots},
        {"v_max_deg_s", &c.carousel.v_max_deg_s},
        {"a_max_deg_s2", &c.carousel.a_max_deg_s2}}},
      {"player", true, {{"load_s", &c.player.load_s}, {"eject_s", &c.player.eject_s}}},
      {"matrix", true, {{"connect_s", &c.matrix.connect_s}}},
      {"planner",
       false,
       {{"policy", &c.planner.policy},
        {"timeout_factor", &c.planner.timeout_factor},
        {"timeout_margin_s", &c.planner.timeout_margin_s},
        {"silence_bound_s", &c.planner.silence_bound_s},
        {"never_reached_after_s", &c.planner.never_reached_after_s}}},
      {"users",
       false,
       {{"default_priority", &c.users.default_priority},
        {"max_active_requests", &c.users.max_active_requests},
        {"max_requests_per_window", &c.users.max_requests_per_window},
        {"window_s", &c.users.window_s},
        {"disqualify_s", &c.users.disqualify_s}}},
      {"housekeeper",
       false,
       {{"enabled", &c.housekeeper.enabled},
        {"half_life_h", &c.housekeeper.half_life_h},
        {"idle_delay_s", &c.housekeeper.idle_delay_s},
        {"hysteresis", &c.housekeeper.hysteresis}}},
      {"hints",
       false,
       {{"enabled", &c.hints.enabled},
        {"horizon_s", &c.hints.horizon_s},
        {"max_per_user_per_min", &c.hints.max_per_user_per_min},
        {"reserve_players", &c.hints.reserve_players},
        {"max_load", &c.hints.max_load}}},
  };
}

Failure Reader::read_document(const YAML::Node& root, PlantConfig& cfg) const {
  if (!root.IsDefined() || root.IsNull()) return fail("<yaml>", "the document is empty");
  if (!root.IsMap()) return fail("<yaml>", "expected a map of sections, got " + describe(root));
  const std::vector<Key> top_keys{{"columns", &cfg.columns}, {"posts", &cfg.posts}, {"discs", &cfg.discs}};
  const auto sections = sections_of(cfg);
  std::vector<std::string_view> known;
  for (const auto& k : top_keys) known.push_back(k.name);
  for (const auto& s : sections) known.push_back(s.name);
  if (auto f = check_keys(root, "", known)) return f;
  // columns, posts and discs are one-value sections of the plant.
  for (const auto& k : top_keys) {
    if (!root[std::string{k.name}].IsDefined()) return fail(std::string{k.name}, "missing section");
  }
  // The plant's size comes first in the file and in the messages.
  if (auto f = read_keys(root, "", {top_keys.front()}, true)) return f;
  for (const auto& s : sections) {
    if (auto f = read_section(root, s)) return f;
  }
  return read_keys(root, "", {top_keys.begin() + 1, top_keys.end()}, true);
}

// ------------------------------------------------------------- validation

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

class Validator {
 public:
  explicit Validator(const PlantConfig& cfg) : cfg_(cfg) {}
  Failure run() const;

 private:
  Failure fail(std::string key, std::string problem) const {
    return ConfigError{cfg_.source, std::move(key), std::move(problem)};
  }
  Failure greater_than(const char* key, double v, double bound) const;
  Failure at_least(const char* key, double v, double bound) const;
  Failure at_least(const char* key, int v, int bound) const;
  Failure check_size() const;
  Failure check_levels() const;
  Failure check_motion() const;
  Failure check_durations() const;
  Failure check_discs() const;
  Failure check_planner() const;
  Failure check_users() const;
  Failure check_housekeeper() const;
  Failure check_hints() const;
  std::string shelf_range() const { return "shelves occupy levels 0.." + std::to_string(cfg_.column.shelves - 1); }

  const PlantConfig& cfg_;
};

Failure Validator::greater_than(const char* key, double v, double bound) const {
  // Written so that NaN fails too.
  if (std::isfinite(v) && v > bound) return std::nullopt;
  return fail(key, "must be greater than " + number_text(bound) + ", got " + number_text(v));
}

Failure Validator::at_least(const char* key, double v, double bound) const {
  if (std::isfinite(v) && v >= bound) return std::nullopt;
  return fail(key, "must be at least " + number_text(bound) + ", got " + number_text(v));
}

Failure Validator::at_least(const char* key, int v, int bound) const {
  if (v >= bound) return std::nullopt;
  return fail(key, "must be at least " + std::to_string(bound) + ", got " + std::to_string(v));
}

Failure Validator::check_size() const {
  if (auto f = at_least("columns", cfg_.columns, 1)) return f;
  if (auto f = at_least("column.shelves", cfg_.column.shelves, 1)) return f;
  if (auto f = at_least("carousel.slots", cfg_.carousel.slots, 1)) return f;
  if (auto f = at_least("posts", cfg_.posts, 1)) return f;
  // PlantConfig::shelves() and players() count in int; refuse a plant whose
  // totals would overflow instead of letting them wrap.
  constexpr std::int64_t kMaxTotal = std::numeric_limits<int>::max();
  const std::int64_t shelves = std::int64_t{cfg_.columns} * cfg_.column.shelves;
  const std::int64_t players = std::int64_t{cfg_.columns} * std::ssize(cfg_.column.player_levels);
  if (shelves > kMaxTotal || players > kMaxTotal) {
    return fail("columns", "the plant is too large (" + std::to_string(shelves) + " shelves, " +
                               std::to_string(players) + " players)");
  }
  return std::nullopt;
}

Failure Validator::check_levels() const {
  const auto& levels = cfg_.column.player_levels;
  const auto on_shelf = [&](int level) { return level >= 0 && level < cfg_.column.shelves; };
  if (levels.empty()) return fail("column.player_levels", "no players (the list is empty)");
  std::set<int> seen;
  for (const int level : levels) {
    if (on_shelf(level)) {
      return fail("column.player_levels",
                  "level " + std::to_string(level) + " collides with a shelf (" + shelf_range() + ")");
    }
    if (!seen.insert(level).second) {
      return fail("column.player_levels", "level " + std::to_string(level) + " appears twice");
    }
  }
  const int carousel = cfg_.column.carousel_level;
  if (on_shelf(carousel)) {
    return fail("column.carousel_level",
                "level " + std::to_string(carousel) + " collides with a shelf (" + shelf_range() + ")");
  }
  if (seen.count(carousel) != 0) {
    return fail("column.carousel_level", "level " + std::to_string(carousel) + " collides with a player level");
  }
  return std::nullopt;
}

Failure Validator::check_motion() const {
  if (auto f = greater_than("gripper.v_max_m_s", cfg_.gripper.v_max_m_s, 0)) return f;
  if (auto f = greater_than("gripper.a_max_m_s2", cfg_.gripper.a_max_m_s2, 0)) return f;
  if (auto f = greater_than("gripper.shelf_pitch_m", cfg_.gripper.shelf_pitch_m, 0)) return f;
  if (auto f = greater_than("carousel.v_max_deg_s", cfg_.carousel.v_max_deg_s, 0)) return f;
  return greater_than("carousel.a_max_deg_s2", cfg_.carousel.a_max_deg_s2, 0);
}

Failure Validator::check_durations() const {
  if (auto f = greater_than("gripper.pick_s", cfg_.gripper.pick_s, 0)) return f;
  if (auto f = greater_than("gripper.place_s", cfg_.gripper.place_s, 0)) return f;
  if (auto f = greater_than("player.load_s", cfg_.player.load_s, 0)) return f;
  if (auto f = greater_than("player.eject_s", cfg_.player.eject_s, 0)) return f;
  return greater_than("matrix.connect_s", cfg_.matrix.connect_s, 0);
}

Failure Validator::check_discs() const {
  if (auto f = at_least("discs", cfg_.discs, 0)) return f;
  // 64-bit so that absurd sizes are refused rather than overflowing.
  const std::int64_t shelves = std::int64_t{cfg_.columns} * cfg_.column.shelves;
  if (cfg_.discs > shelves) {
    return fail("discs", std::to_string(cfg_.discs) + " discs but only " + std::to_string(shelves) + " shelves (" +
                             std::to_string(cfg_.columns) + " columns x " + std::to_string(cfg_.column.shelves) + ")");
  }
  return std::nullopt;
}

Failure Validator::check_planner() const {
  // The planner's registry is the one list of policies a config may name.
  const auto& policy = cfg_.planner.policy;
  const auto& names = policy_names();
  if (std::find(names.begin(), names.end(), policy) == names.end()) {
    std::string known;
    for (const auto& name : names) known += (known.empty() ? "" : ", ") + name;
    return fail("planner.policy", "unknown policy '" + policy + "' (known: " + known + ")");
  }
  if (auto f = at_least("planner.timeout_factor", cfg_.planner.timeout_factor, 1.0)) return f;
  if (auto f = at_least("planner.timeout_margin_s", cfg_.planner.timeout_margin_s, 0.0)) return f;
  if (auto f = at_least("planner.silence_bound_s", cfg_.planner.silence_bound_s, 1.0)) return f;
  return at_least("planner.never_reached_after_s", cfg_.planner.never_reached_after_s, 0.5);
}

Failure Validator::check_users() const {
  const auto& u = cfg_.users;
  if (auto f = greater_than("users.default_priority", u.default_priority, 0)) return f;
  if (auto f = at_least("users.max_active_requests", u.max_active_requests, 1)) return f;
  if (auto f = at_least("users.max_requests_per_window", u.max_requests_per_window, 1)) return f;
  if (auto f = greater_than("users.window_s", u.window_s, 0)) return f;
  return greater_than("users.disqualify_s", u.disqualify_s, 0);
}

Failure Validator::check_housekeeper() const {
  const auto& h = cfg_.housekeeper;
  if (auto f = greater_than("housekeeper.half_life_h", h.half_life_h, 0)) return f;
  if (auto f = at_least("housekeeper.idle_delay_s", h.idle_delay_s, 0.0)) return f;
  return at_least("housekeeper.hysteresis", h.hysteresis, 0.0);
}

Failure Validator::check_hints() const {
  const auto& h = cfg_.hints;
  if (auto f = greater_than("hints.horizon_s", h.horizon_s, 0)) return f;
  if (auto f = at_least("hints.max_per_user_per_min", h.max_per_user_per_min, 1)) return f;
  if (auto f = at_least("hints.reserve_players", h.reserve_players, 0)) return f;
  if (auto f = greater_than("hints.max_load", h.max_load, 0)) return f;
  if (h.max_load > 1.0) return fail("hints.max_load", "must be at most 1 (a load of 1 is a gripper never idle)");
  if (h.reserve_players >= cfg_.players_per_column())
    return fail("hints.reserve_players",
                "must be below the players per column (" + std::to_string(cfg_.players_per_column()) + ")");
  return std::nullopt;
}

Failure Validator::run() const {
  // Sizes first: the level and disc checks rely on them.
  for (auto check : {&Validator::check_size, &Validator::check_levels, &Validator::check_motion,
                     &Validator::check_durations, &Validator::check_discs, &Validator::check_planner,
                     &Validator::check_users, &Validator::check_housekeeper, &Validator::check_hints}) {
    if (auto f = (this->*check)()) return f;
  }
  return std::nullopt;
}

std::string yaml_problem(const YAML::Exception& e) {
  if (e.mark.is_null()) return e.msg;
  return "line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1) + ": " + e.msg;
}

}  // namespace

std::variant<PlantConfig, ConfigError> validate(PlantConfig cfg) {
  if (auto f = Validator{cfg}.run()) return *f;
  return cfg;
}

std::variant<PlantConfig, ConfigError> parse_plant_config(const std::string& yaml_text,
                                                          const std::string& source_name) {
  try {
    PlantConfig cfg;
    cfg.source = source_name;
    const YAML::Node root = YAML::Load(yaml_text);
    if (auto f = Reader{source_name}.read_document(root, cfg)) return *f;
    return validate(std::move(cfg));
  } catch (const YAML::Exception& e) {
    return ConfigError{source_name, "<yaml>", yaml_problem(e)};
  } catch (const std::exception& e) {
    return ConfigError{source_name, "<yaml>", e.what()};
  }
}

std::variant<PlantConfig, ConfigError> load_plant_config(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return ConfigError{path, "<file>", ec ? "cannot read: " + ec.message() : "cannot read: not a regular file"};
  }
  std::ifstream in{path, std::ios::binary};
  if (!in) return ConfigError{path, "<file>", std::string{"cannot read: "} + std::strerror(errno)};
  std::ostringstream text;
  // Streaming an empty buffer sets failbit on `text`; an empty file is the
  // parser's to refuse, not a read error.
  if (in.peek() != std::ifstream::traits_type::eof()) text << in.rdbuf();
  if (in.bad() || text.fail()) return ConfigError{path, "<file>", "cannot read: input error"};
  return parse_plant_config(text.str(), path);
}

}  // namespace mhm::core
