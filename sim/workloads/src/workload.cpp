#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "mhm/sim/workload.hpp"

namespace mhm::sim {

namespace {

// The first problem found, as a value; parsing stops at it.
struct Failure {
  WorkloadError error;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    throw Failure{WorkloadError{source_, key, problem}};
  }

  void only_keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(where.empty() ? "<top>" : where, "must be a mapping");
    for (const auto& kv : map) {
      const auto key = kv.first.as<std::string>();
      if (!allowed.count(key)) fail(join(where, key), "unknown key");
    }
  }

  template <class T>
  T get(const YAML::Node& map, const std::string& where, const std::string& key, std::optional<T> fallback = {}) const {
    const YAML::Node n = map[key];
    if (!n) {
      if (fallback) return *fallback;
      fail(join(where, key), "missing");
    }
    if (!n.IsScalar()) fail(join(where, key), "must be a " + type_name<T>());
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(join(where, key), "must be a " + type_name<T>() + ", got '" + n.Scalar() + "'");
    }
  }

  double positive(const YAML::Node& map, const std::string& where, const std::string& key,
                  std::optional<double> fallback = {}) const {
    const double v = get<double>(map, where, key, fallback);
    if (!(v > 0.0) || !std::isfinite(v)) fail(join(where, key), "must be positive, got " + std::to_string(v));
    return v;
  }

  double non_negative(const YAML::Node& map, const std::string& where, const std::string& key,
                      std::optional<double> fallback = {}) const {
    const double v = get<double>(map, where, key, fallback);
    if (!(v >= 0.0) || !std::isfinite(v)) fail(join(where, key), "must be >= 0, got " + std::to_string(v));
    return v;
  }

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

 private:
  template <class T>
  static std::string type_name() {
    if constexpr (std::is_same_v<T, double>) return "number";
    if constexpr (std::is_same_v<T, int>) return "whole number";
    if constexpr (std::is_same_v<T, bool>) return "boolean";
    return "string";
  }
  std::string source_;
};

Distribution read_distribution(const Reader& r, const YAML::Node& n, const std::string& where, bool allow_never) {
  if (!n) r.fail(where, "missing");
  if (!n.IsMap()) r.fail(where, "must be a mapping with a 'distribution' key");
  const auto kind = r.get<std::string>(n, where, "distribution");
  Distribution d;
  if (kind == "constant") {
    r.only_keys(n, where, {"distribution", "value_s"});
    d.kind = Distribution::Kind::Constant;
    d.value_s = r.positive(n, where, "value_s");
  } else if (kind == "exponential") {
    r.only_keys(n, where, {"distribution", "mean_s"});
    d.kind = Distribution::Kind::Exponential;
    d.mean_s = r.positive(n, where, "mean_s");
  } else if (kind == "uniform") {
    r.only_keys(n, where, {"distribution", "min_s", "max_s"});
    d.kind = Distribution::Kind::Uniform;
    d.min_s = r.non_negative(n, where, "min_s");
    d.max_s = r.positive(n, where, "max_s");
    if (d.max_s < d.min_s) r.fail(where + ".max_s", "must not be below min_s");
  } else if (kind == "lognormal") {
    r.only_keys(n, where, {"distribution", "mean_s", "sigma"});
    d.kind = Distribution::Kind::LogNormal;
    d.mean_s = r.positive(n, where, "mean_s");
    d.sigma = r.positive(n, where, "sigma");
  } else if (kind == "never" && allow_never) {
    r.only_keys(n, where, {"distribution"});
    d.kind = Distribution::Kind::Never;
  } else {
    r.fail(where + ".distribution", "unknown distribution '" + kind + "' (constant, exponential, uniform, lognormal" +
                                        (allow_never ? ", never)" : ")"));
  }
  return d;
}

void read_popularity(const Reader& r, const YAML::Node& n, Workload& w) {
  if (!n) return;
  r.only_keys(n, "popularity", {"zipf_exponent", "drift_period_h", "drift_ranks"});
  w.zipf_exponent = r.non_negative(n, "popularity", "zipf_exponent", 0.8);
  w.drift_period_h = r.non_negative(n, "popularity", "drift_period_h", 0.0);
  w.drift_ranks = r.get<int>(n, "popularity", "drift_ranks", 0);
  if (w.drift_ranks < 0) r.fail("popularity.drift_ranks", "must be >= 0");
  if ((w.drift_ranks > 0) != (w.drift_period_h > 0.0))
    r.fail("popularity", "drift_period_h and drift_ranks go together (both set, or both 0)");
}

void read_priorities(const Reader& r, const YAML::Node& n, Workload& w) {
  if (!n) return;
  if (!n.IsSequence() || n.size() == 0) r.fail("priorities", "must be a non-empty list of {factor, share}");
  w.priorities.clear();
  double total = 0.0;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string where = "priorities[" + std::to_string(i) + "]";
    r.only_keys(n[i], where, {"factor", "share"});
    PriorityClass c{r.positive(n[i], where, "factor"), r.positive(n[i], where, "share")};
    total += c.share;
    w.priorities.push_back(c);
  }
  if (std::abs(total - 1.0) > 1e-6) r.fail("priorities", "shares add up to " + std::to_string(total) + ", not 1");
}

void read_over_requesting(const Reader& r, const YAML::Node& n, Workload& w) {
  if (!n) return;
  r.only_keys(n, "over_requesting", {"share", "users"});
  w.over_requesting_share = r.non_negative(n, "over_requesting", "share");
  if (w.over_requesting_share >= 1.0) r.fail("over_requesting.share", "must be below 1");
  w.over_requesting_users = r.get<int>(n, "over_requesting", "users");
  if (w.over_requesting_users < 1) r.fail("over_requesting.users", "must be at least 1");
}

void read_hints(const Reader& r, const YAML::Node& n, Workload& w) {
  if (!n) return;
  r.only_keys(n, "hints", {"share", "lead", "accuracy"});
  HintModel h;
  h.share = r.non_negative(n, "hints", "share");
  if (h.share > 1.0) r.fail("hints.share", "must be at most 1");
  h.lead = read_distribution(r, n["lead"], "hints.lead", false);
  h.accuracy = r.non_negative(n, "hints", "accuracy");
  if (h.accuracy > 1.0) r.fail("hints.accuracy", "must be at most 1");
  w.hints = h;
}

Workload read(const Reader& r, const YAML::Node& root, const std::string& source) {
  r.only_keys(root, "",
              {"name", "description", "rate_per_min", "popularity", "listening", "patience", "priorities",
               "over_requesting", "posts", "resample_busy_discs", "population", "hints"});
  Workload w;
  w.source = source;
  w.name = r.get<std::string>(root, "", "name");
  w.description = r.get<std::string>(root, "", "description", std::string{});
  w.rate_per_min = r.positive(root, "", "rate_per_min");
  read_popularity(r, root["popularity"], w);
  w.listening = read_distribution(r, root["listening"], "listening", false);
  w.patience = read_distribution(r, root["patience"], "patience", true);
  read_priorities(r, root["priorities"], w);
  read_over_requesting(r, root["over_requesting"], w);
  if (root["posts"]) {
    w.posts = r.get<int>(root, "", "posts");
    if (*w.posts < 1) r.fail("posts", "must be at least 1");
  }
  w.resample_busy_discs = r.get<bool>(root, "", "resample_busy_discs", false);
  if (root["population"]) {
    w.population = r.get<int>(root, "", "population");
    if (*w.population < 1) r.fail("population", "must be at least 1");
  }
  read_hints(r, root["hints"], w);
  return w;
}

}  // namespace

std::variant<Workload, WorkloadError> parse_workload(const std::string& yaml_text, const std::string& source_name) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root || root.IsNull()) return WorkloadError{source_name, "<top>", "empty file"};
    return read(Reader(source_name), root, source_name);
  } catch (const Failure& f) {
    return f.error;
  } catch (const YAML::Exception& e) {
    return WorkloadError{source_name, "<yaml>", e.what()};
  }
}

std::variant<Workload, WorkloadError> load_workload(const std::string& path) {
  std::ifstream in(path);
  if (!in) return WorkloadError{path, "<file>", "cannot be read"};
  std::ostringstream text;
  text << in.rdbuf();
  return parse_workload(text.str(), path);
}

std::optional<WorkloadError> validate(const Workload& w) {
  const auto bad = [&](const std::string& key, const std::string& problem) {
    return std::optional<WorkloadError>(WorkloadError{w.source, key, problem});
  };
  if (!(w.rate_per_min > 0.0)) return bad("rate_per_min", "must be positive");
  if (!(w.zipf_exponent >= 0.0)) return bad("popularity.zipf_exponent", "must be >= 0");
  if (w.priorities.empty()) return bad("priorities", "must not be empty");
  if (w.listening.kind == Distribution::Kind::Never) return bad("listening", "listeners must stop some day");
  if (w.over_requesting_share < 0.0 || w.over_requesting_share >= 1.0)
    return bad("over_requesting.share", "must be in [0, 1)");
  if (w.over_requesting_share > 0.0 && w.over_requesting_users < 1)
    return bad("over_requesting.users", "must be at least 1");
  if (w.posts && *w.posts < 1) return bad("posts", "must be at least 1");
  if (w.population && *w.population < 1) return bad("population", "must be at least 1");
  if (w.hints) {
    if (!(w.hints->share >= 0.0 && w.hints->share <= 1.0)) return bad("hints.share", "must be in [0, 1]");
    if (!(w.hints->accuracy >= 0.0 && w.hints->accuracy <= 1.0)) return bad("hints.accuracy", "must be in [0, 1]");
    if (w.hints->lead.kind == Distribution::Kind::Never)
      return bad("hints.lead", "a hint must come some time before its request");
  }
  return std::nullopt;
}

std::variant<core::PlantConfig, std::string> plant_for(core::PlantConfig plant, const Workload& w) {
  if (w.posts) plant.posts = *w.posts;
  auto checked = core::validate(plant);
  if (auto* e = std::get_if<core::ConfigError>(&checked)) {
    return e->message() + (w.posts ? " (posts overridden by workload " + w.source + ")" : "");
  }
  return std::get<core::PlantConfig>(std::move(checked));
}

}  // namespace mhm::sim
