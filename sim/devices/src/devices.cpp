#include "mhm/sim/devices.hpp"

#include <cmath>
#include <stdexcept>

namespace mhm::sim {

using core::ActionKind;
using core::AgentKind;
using core::Place;
using core::PlaceKind;
using core::PlayerMode;

namespace {

constexpr double kAlignToleranceDeg = 0.5;
constexpr DiscId kAny = core::kNoDisc;

std::size_t ix(int i) { return static_cast<std::size_t>(i); }

// Either a duration or the reason the action is physically impossible.
struct Check {
  std::string refusal;
  TimeUs duration{0};
  static Check refuse(std::string why) { return {std::move(why), 0}; }
  static Check takes(TimeUs d) { return {{}, d}; }
};

std::string disc_text(DiscId d) { return d == core::kNoDisc ? "nothing" : "disc " + std::to_string(d); }

// The shared skeleton: routing and busy; each kind only
// says whether an action is possible now and how long it takes. begin() and
// end() are final so a kind cannot skip the common checks.
class SimulatedDevice : public Device {
 public:
  explicit SimulatedDevice(AgentId id) : id_(id) {}
  AgentId id() const final { return id_; }

  Begun begin(const Action& a, PhysicalPlant& plant) final {
    if (a.agent != id_) return refuse("action for " + core::to_string(a.agent) + " sent to " + core::to_string(id_));
    if (busy_) return refuse("busy with action " + std::to_string(current_));
    Check c = check(a, plant);
    if (!c.refusal.empty()) return refuse(core::to_string(a.kind) + std::string(": ") + c.refusal);
    busy_ = true;
    current_ = a.id;
    started(a, plant);
    return Begun{true, {}, c.duration, false};
  }

  std::optional<std::string> end(const Action& a, PhysicalPlant& plant) final {
    stop(a, plant);
    // The checks in begin() hold until end(): one device acts on its own
    // containers only, and the carousel interlock keeps slots still.
    if (auto err = plant.truth.apply(a)) return "effect impossible at end: " + *err;
    return std::nullopt;
  }

  // Nothing of the effect is applied before end(): stopping is freeing.
  void halt(const Action& a, PhysicalPlant& plant) final { stop(a, plant); }

  bool busy() const final { return busy_; }

 protected:
  virtual Check check(const Action& a, const PhysicalPlant& plant) const = 0;
  virtual void started(const Action& /*a*/, PhysicalPlant& /*plant*/) {}
  virtual void finished(const Action& /*a*/, PhysicalPlant& /*plant*/) {}

 private:
  static Begun refuse(std::string why) { return Begun{false, std::move(why), 0, false}; }
  void stop(const Action& a, PhysicalPlant& plant) {
    if (!busy_ || a.id != current_)
      throw std::logic_error("end or halt of an action that was not begun on " + core::to_string(id_));
    busy_ = false;
    finished(a, plant);
  }
  AgentId id_;
  bool busy_{false};
  core::ActionId current_{0};
};

class LinearElementDevice final : public SimulatedDevice {
 public:
  using SimulatedDevice::SimulatedDevice;

 protected:
  Check check(const Action& a, const PhysicalPlant& plant) const override {
    switch (a.kind) {
      case ActionKind::Move:
        return check_move(a, plant);
      case ActionKind::Pick:
        return check_pick(a, plant);
      case ActionKind::Place:
        return check_place(a, plant);
      default:
        return Check::refuse("a linear element cannot do this");
    }
  }
  void started(const Action& a, PhysicalPlant& plant) override { engage(a, plant, true); }
  void finished(const Action& a, PhysicalPlant& plant) override { engage(a, plant, false); }

 private:
  int column() const { return id().index; }
  int level(const PhysicalPlant& plant) const { return plant.truth.gripper_level(column()); }

  static void engage(const Action& a, PhysicalPlant& plant, bool on) {
    if ((a.kind == ActionKind::Pick || a.kind == ActionKind::Place) && a.place.kind == PlaceKind::CarouselSlot)
      plant.engaged_with_carousel[ix(a.agent.index)] = on;
  }

  Check check_move(const Action& a, const PhysicalPlant& plant) const {
    const auto& col = plant.config.column;
    const bool shelf = a.level >= 0 && a.level < col.shelves;
    bool player = false;
    for (int l : col.player_levels) player = player || l == a.level;
    if (!shelf && !player && a.level != col.carousel_level)
      return Check::refuse("level " + std::to_string(a.level) + " is neither a shelf, a player nor the carousel");
    return Check::takes(plant.timing.move(level(plant), a.level));
  }

  // The level of a place in this column, or the reason it is out of reach.
  std::variant<int, std::string> place_level(const Place& p, const PhysicalPlant& plant) const {
    const auto& cfg = plant.config;
    switch (p.kind) {
      case PlaceKind::Shelf:
        if (p.column != column() || p.index < 0 || p.index >= cfg.column.shelves)
          return core::to_string(p) + " is not a shelf of column " + std::to_string(column());
        return p.index;
      case PlaceKind::Player:
        if (p.index < 0 || p.index >= cfg.players() || cfg.column_of_player(p.index) != column())
          return core::to_string(p) + " is not a player of column " + std::to_string(column());
        return cfg.player_level(p.index);
      case PlaceKind::CarouselSlot: {
        if (p.index < 0 || p.index >= cfg.carousel.slots) return core::to_string(p) + " is not a carousel slot";
        if (plant.carousel_rotating) return "the carousel is rotating";
        const double delta = core::PlantGeometry::angle_delta(
            cfg.column_angle_deg(column()), cfg.slot_angle_deg(p.index) + plant.truth.carousel_angle());
        if (std::abs(delta) >= kAlignToleranceDeg)
          return "slot " + std::to_string(p.index) + " is not aligned with column " + std::to_string(column()) + " (" +
                 std::to_string(delta) + " deg off)";
        return cfg.column.carousel_level;
      }
      default:
        return core::to_string(p) + " is not a place a gripper reaches";
    }
  }

  static DiscId content(const Place& p, const PhysicalPlant& plant) {
    const auto& t = plant.truth;
    switch (p.kind) {
      case PlaceKind::Shelf:
        return t.shelf(p.column, p.index);
      case PlaceKind::Player:
        return t.player_disc(p.index);
      case PlaceKind::CarouselSlot:
        return t.slot(p.index);
      default:
        return core::kNoDisc;
    }
  }

  std::optional<std::string> reach(const Place& p, const PhysicalPlant& plant) const {
    auto lvl = place_level(p, plant);
    if (auto* why = std::get_if<std::string>(&lvl)) return *why;
    const int target = std::get<int>(lvl);
    if (target != level(plant))
      return "gripper at level " + std::to_string(level(plant)) + ", " + core::to_string(p) + " is at level " +
             std::to_string(target);
    return std::nullopt;
  }

  Check check_pick(const Action& a, const PhysicalPlant& plant) const {
    const DiscId held = plant.truth.gripper(column());
    if (held != core::kNoDisc) return Check::refuse("gripper already holds " + disc_text(held));
    if (auto why = reach(a.place, plant)) return Check::refuse(*why);
    const DiscId there = content(a.place, plant);
    if (there == core::kNoDisc) return Check::refuse(core::to_string(a.place) + " is empty");
    if (a.place.kind == PlaceKind::Player && plant.truth.player_mode(a.place.index) != PlayerMode::Tray)
      return Check::refuse("the disc in " + core::to_string(a.place) + " is not ejected");
    if (a.disc != kAny && a.disc != there)
      return Check::refuse(core::to_string(a.place) + " holds " + disc_text(there) + ", not " + disc_text(a.disc));
    return Check::takes(plant.timing.pick());
  }

  Check check_place(const Action& a, const PhysicalPlant& plant) const {
    const DiscId held = plant.truth.gripper(column());
    if (held == core::kNoDisc) return Check::refuse("gripper is empty");
    if (a.disc != kAny && a.disc != held)
      return Check::refuse("gripper holds " + disc_text(held) + ", not " + disc_text(a.disc));
    if (auto why = reach(a.place, plant)) return Check::refuse(*why);
    const DiscId there = content(a.place, plant);
    if (there != core::kNoDisc) return Check::refuse(core::to_string(a.place) + " is occupied by " + disc_text(there));
    if (a.place.kind == PlaceKind::Player && plant.truth.player_mode(a.place.index) != PlayerMode::Empty)
      return Check::refuse(core::to_string(a.place) + " is not empty");
    return Check::takes(plant.timing.place());
  }
};

class CarouselDevice final : public SimulatedDevice {
 public:
  using SimulatedDevice::SimulatedDevice;

 protected:
  Check check(const Action& a, const PhysicalPlant& plant) const override {
    if (a.kind != ActionKind::Rotate) return Check::refuse("the carousel can only rotate");
    if (!std::isfinite(a.angle_deg)) return Check::refuse("angle is not a number");
    for (std::size_t c = 0; c < plant.engaged_with_carousel.size(); ++c)
      if (plant.engaged_with_carousel[c])
        return Check::refuse("gripper of column " + std::to_string(c) + " is engaged with the carousel");
    return Check::takes(plant.timing.rotate(plant.truth.carousel_angle(), a.angle_deg));
  }
  void started(const Action&, PhysicalPlant& plant) override { plant.carousel_rotating = true; }
  void finished(const Action&, PhysicalPlant& plant) override { plant.carousel_rotating = false; }
};

class PlayerDevice final : public SimulatedDevice {
 public:
  using SimulatedDevice::SimulatedDevice;

 protected:
  Check check(const Action& a, const PhysicalPlant& plant) const override {
    const PlayerMode m = plant.truth.player_mode(id().index);
    switch (a.kind) {
      case ActionKind::Load:
        if (m != PlayerMode::Tray) return Check::refuse("no disc on the tray");
        return Check::takes(plant.timing.load());
      case ActionKind::Play:
        if (m != PlayerMode::Loaded) return Check::refuse("no disc loaded");
        return Check::takes(plant.timing.play());
      case ActionKind::Eject:
        if (m != PlayerMode::Loaded && m != PlayerMode::Playing) return Check::refuse("not loaded");
        return Check::takes(plant.timing.eject());
      default:
        return Check::refuse("a player cannot do this");
    }
  }
};

class SwitchingMatrixDevice final : public SimulatedDevice {
 public:
  using SimulatedDevice::SimulatedDevice;

 protected:
  Check check(const Action& a, const PhysicalPlant& plant) const override {
    const auto& t = plant.truth;
    if (a.kind != ActionKind::Connect && a.kind != ActionKind::Disconnect)
      return Check::refuse("the switching matrix can only connect and disconnect");
    if (a.post < 0 || a.post >= t.posts()) return Check::refuse("unknown post " + std::to_string(a.post));
    if (a.player < 0 || a.player >= t.players()) return Check::refuse("unknown player " + std::to_string(a.player));
    const int connected = t.post_player(a.post);
    if (a.kind == ActionKind::Disconnect) {
      if (connected != a.player)
        return Check::refuse("post " + std::to_string(a.post) + " is not connected to player " +
                             std::to_string(a.player));
      return Check::takes(plant.timing.connect());
    }
    if (connected != -1)
      return Check::refuse("post " + std::to_string(a.post) + " is already connected to player " +
                           std::to_string(connected));
    for (int p = 0; p < t.posts(); ++p)
      if (t.post_player(p) == a.player)
        return Check::refuse("player " + std::to_string(a.player) + " is already connected to post " +
                             std::to_string(p));
    return Check::takes(plant.timing.connect());
  }
};

int agents_of(AgentKind k, const core::PlantConfig& cfg) {
  switch (k) {
    case AgentKind::LinearElement:
      return cfg.columns;
    case AgentKind::Player:
      return cfg.players();
    case AgentKind::Carousel:
    case AgentKind::SwitchingMatrix:
      return 1;
  }
  return 0;
}

}  // namespace

std::unique_ptr<Device> make_device(AgentId id, const core::PlantConfig& cfg) {
  if (id.index < 0 || id.index >= agents_of(id.kind, cfg))
    throw std::invalid_argument("no such agent in this plant: " + core::to_string(id));
  switch (id.kind) {
    case AgentKind::LinearElement:
      return std::make_unique<LinearElementDevice>(id);
    case AgentKind::Carousel:
      return std::make_unique<CarouselDevice>(id);
    case AgentKind::Player:
      return std::make_unique<PlayerDevice>(id);
    case AgentKind::SwitchingMatrix:
      return std::make_unique<SwitchingMatrixDevice>(id);
  }
  throw std::invalid_argument("unknown agent kind");
}

std::vector<std::unique_ptr<Device>> make_devices(const core::PlantConfig& cfg) {
  std::vector<std::unique_ptr<Device>> devices;
  for (AgentKind k : {AgentKind::LinearElement, AgentKind::Carousel, AgentKind::Player, AgentKind::SwitchingMatrix})
    for (int i = 0; i < agents_of(k, cfg); ++i) devices.push_back(make_device(AgentId{k, i}, cfg));
  return devices;
}

}  // namespace mhm::sim
