#include "mhm/core/timing.hpp"

#include <cmath>
#include <cstdlib>

namespace mhm::core {
namespace {

// A valid but absurd plant (a kilometre pitch, a crawling axis) must not
// overflow the integer clock: such a move simply never ends.
TimeUs duration_us(double seconds) {
  constexpr double kLongest = static_cast<double>(kNever / kUsPerSecond);
  return seconds < kLongest ? from_seconds(seconds) : kNever;
}

}  // namespace

TimingModel::TimingModel(const PlantConfig& cfg)
    : geometry_(cfg),
      gripper_(cfg.gripper),
      carousel_(cfg.carousel),
      pick_(duration_us(cfg.gripper.pick_s)),
      place_(duration_us(cfg.gripper.place_s)),
      load_(duration_us(cfg.player.load_s)),
      eject_(duration_us(cfg.player.eject_s)),
      connect_(duration_us(cfg.matrix.connect_s)) {}

double TimingModel::trapezoid_s(double distance, double v_max, double a_max) {
  if (distance <= 0.0) return 0.0;
  // Beyond v^2/a the axis reaches v_max (accelerating and braking each take
  // v/a and cover v^2/(2a)); below it the profile is a triangle.
  if (distance > v_max * v_max / a_max) return distance / v_max + v_max / a_max;
  return 2.0 * std::sqrt(distance / a_max);
}

TimeUs TimingModel::move(int from_level, int to_level) const {
  const double distance = geometry_.travel_m(from_level, to_level);
  return duration_us(trapezoid_s(distance, gripper_.v_max_m_s, gripper_.a_max_m_s2));
}

TimeUs TimingModel::rotate(double from_deg, double to_deg) const {
  const double distance = std::abs(PlantGeometry::angle_delta(from_deg, to_deg));
  return duration_us(trapezoid_s(distance, carousel_.v_max_deg_s, carousel_.a_max_deg_s2));
}

}  // namespace mhm::core
