#include "mhm/dashboard/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mhm::dashboard {

namespace {

double radians(double deg) { return deg * std::numbers::pi / 180.0; }

Eigen::Vector2d unit_at(double deg) {
  return Eigen::Rotation2Dd(radians(deg)) * Eigen::Vector2d::UnitX();
}

}  // namespace

PlantGeometry::PlantGeometry(const core::PlantConfig& cfg)
    : cfg_(cfg),
      pitch_(cfg.gripper.shelf_pitch_m),
      lowest_(std::min(0, cfg.column.carousel_level)),
      highest_(cfg.column.shelves - 1) {
  for (int l : cfg.column.player_levels) highest_ = std::max(highest_, l);
  // The carousel is drawn wide enough for its slots to stand a disc's width
  // (four levels) apart, and never smaller than a fifth of an arm.
  const double arm = pitch_ * (highest_ - lowest_ + 1);
  carousel_radius_ =
      std::max(arm / 5.0, 4.0 * pitch_ * cfg.carousel.slots / (2.0 * std::numbers::pi));
  arm_start_ = carousel_radius_ + 2.0 * pitch_;
}

Eigen::Vector2d PlantGeometry::direction(int column) const {
  return unit_at(cfg_.column_angle_deg(column));
}

double PlantGeometry::radius_of_level(int level) const {
  return arm_start_ + pitch_ * (level - lowest_);
}

Eigen::Vector2d PlantGeometry::level_position(int column, int level) const {
  return radius_of_level(level) * direction(column);
}

Eigen::Vector2d PlantGeometry::player_position(int player) const {
  return level_position(cfg_.column_of_player(player), cfg_.player_level(player));
}

Eigen::Vector2d PlantGeometry::port_position(int column) const {
  return carousel_radius_ * direction(column);
}

Eigen::Vector2d PlantGeometry::slot_position(int slot, double carousel_angle_deg) const {
  return 0.8 * carousel_radius_ * unit_at(cfg_.slot_angle_deg(slot) + carousel_angle_deg);
}

int PlantGeometry::slot_at_port(int column, double carousel_angle_deg) const {
  const double pitch_deg = 360.0 / cfg_.carousel.slots;
  const double relative = cfg_.column_angle_deg(column) - carousel_angle_deg;
  const double steps = relative / pitch_deg;
  const double nearest = std::round(steps);
  if (std::abs(steps - nearest) > 0.1) return -1;
  const int slots = cfg_.carousel.slots;
  return ((static_cast<int>(nearest) % slots) + slots) % slots;
}

double PlantGeometry::extent() const { return radius_of_level(highest_) + 3.0 * pitch_; }

}  // namespace mhm::dashboard
