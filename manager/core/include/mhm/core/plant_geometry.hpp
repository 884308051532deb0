#pragma once
// The plant's geometry: where the shelves, players and carousel ports stand
// around the carousel. The columns stand star-shaped around the carousel's
// axis, 360/columns degrees apart (72 for 5); a column's levels are a shelf
// pitch (gripper.shelf_pitch_m) apart along its linear element; the carousel's
// slots are 360/slots degrees apart, and a slot reaches a column's port when
// the carousel turns it under the column. The timing model takes its
// distances (a gripper's travel) and angles (the carousel's turns) from here;
// the operator's dashboard draws the same plant seen from above, a column's
// levels unfolded along its arm outwards from the carousel: the port level
// nearest, then the shelves from the bottom up, then the players. Lengths are
// in the plant's metres, so two plants drawn alike are to scale.

#include <Eigen/Dense>

#include "mhm/core/config.hpp"

namespace mhm::core {

class PlantGeometry {
 public:
  explicit PlantGeometry(const PlantConfig& cfg);

  // --- along a column and around the carousel (the timing model's)
  // How far a gripper travels between two levels of its column, in metres.
  double travel_m(int from_level, int to_level) const;
  double column_angle_deg(int column) const { return cfg_.column_angle_deg(column); }
  double slot_angle_deg(int slot) const { return cfg_.slot_angle_deg(slot); }
  // The carousel angle that brings `slot` to `column`'s port, in [0, 360).
  double port_angle_deg(int slot, int column) const;
  // Shortest signed angular distance from -> to, in (-180, 180].
  static double angle_delta(double from_deg, double to_deg);
  // The carousel slot under column `column` at that angle, or -1 when the carousel
  // stands between two slots (none within a tenth of a slot's pitch).
  int slot_at_port(int column, double carousel_angle_deg) const;

  // --- seen from above (what the dashboard draws)
  // Unit vector from the carousel's centre along column `column`'s arm.
  Eigen::Vector2d direction(int column) const;
  // Distance from the centre to level `level` of a column (a shelf, a
  // player's level or the carousel level), the arm unfolded.
  double radius_of_level(int level) const;
  Eigen::Vector2d level_position(int column, int level) const;
  Eigen::Vector2d player_position(int player) const;
  // Where column `column`'s gripper meets the carousel: on the carousel's rim,
  // under the column.
  Eigen::Vector2d port_position(int column) const;
  // Slot `slot` of the carousel turned by `carousel_angle_deg`.
  Eigen::Vector2d slot_position(int slot, double carousel_angle_deg) const;

  // The carousel's radius: wide enough for its slots to stand a disc's width
  // (four levels) apart, and never smaller than a fifth of an arm.
  double carousel_radius() const { return carousel_radius_; }
  double level_pitch() const { return pitch_; }
  // Half the width of the square that holds the whole plant.
  double extent() const;
  int lowest_level() const { return lowest_; }
  int highest_level() const { return highest_; }

 private:
  PlantConfig cfg_;
  double pitch_;
  double carousel_radius_;
  double arm_start_;  // radius of the lowest level
  int lowest_;
  int highest_;
};

}  // namespace mhm::core
