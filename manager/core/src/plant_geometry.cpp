#include "mhm/core/plant_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

namespace mhm::core {

namespace {

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

Eigen::Vector2d unit_at(double deg) { return Eigen::Rotation2Dd(radians(deg)) * Eigen::Vector2d::UnitX(); }

}  // namespace

PlantGeometry::PlantGeometry(const PlantConfig& cfg)
    : cfg_(cfg),
      pitch_(cfg.gripper.shelf_pitch_m),
      lowest_(std::min(0, cfg.column.carousel_level)),
      highest_(cfg.column.shelves - 1) {
  for (int l : cfg.column.player_levels) highest_ = std::max(highest_, l);
  const double arm = pitch_ * (highest_ - lowest_ + 1);
  carousel_radius_ = std::max(arm / 5.0, 4.0 * pitch_ * cfg.carousel.slots / (2.0 * std::numbers::pi));
  arm_start_ = carousel_radius_ + 2.0 * pitch_;
}

double PlantGeometry::travel_m(int from_level, int to_level) const { return std::abs(to_level - from_level) * pitch_; }

double PlantGeometry::port_angle_deg(int slot, int column) const {
  const double a = std::fmod(column_angle_deg(column) - slot_angle_deg(slot), 360.0);
  return a < 0 ? a + 360.0 : a;
}

double PlantGeometry::angle_delta(double from_deg, double to_deg) {
  double delta = std::fmod(to_deg - from_deg, 360.0);  // in (-360, 360)
  if (delta > 180.0) delta -= 360.0;
  if (delta <= -180.0) delta += 360.0;
  return delta;
}

int PlantGeometry::slot_at_port(int column, double carousel_angle_deg) const {
  const double pitch_deg = 360.0 / cfg_.carousel.slots;
  const double relative = column_angle_deg(column) - carousel_angle_deg;
  const double steps = relative / pitch_deg;
  const double nearest = std::round(steps);
  if (std::abs(steps - nearest) > 0.1) return -1;
  const int slots = cfg_.carousel.slots;
  return ((static_cast<int>(nearest) % slots) + slots) % slots;
}

Eigen::Vector2d PlantGeometry::direction(int column) const { return unit_at(column_angle_deg(column)); }

double PlantGeometry::radius_of_level(int level) const { return arm_start_ + pitch_ * (level - lowest_); }

Eigen::Vector2d PlantGeometry::level_position(int column, int level) const {
  return radius_of_level(level) * direction(column);
}

Eigen::Vector2d PlantGeometry::player_position(int player) const {
  return level_position(cfg_.column_of_player(player), cfg_.player_level(player));
}

Eigen::Vector2d PlantGeometry::port_position(int column) const { return carousel_radius_ * direction(column); }

Eigen::Vector2d PlantGeometry::slot_position(int slot, double carousel_angle_deg) const {
  return 0.8 * carousel_radius_ * unit_at(slot_angle_deg(slot) + carousel_angle_deg);
}

double PlantGeometry::extent() const { return radius_of_level(highest_) + 3.0 * pitch_; }

}  // namespace mhm::core
