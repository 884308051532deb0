#pragma once
// Where the parts of a plant stand, seen from above (Eigen), for any view
// that draws a plant. The columns stand star-shaped around the carousel, at
// PlantConfig::column_angle_deg (72 degrees apart for 5). A column's levels
// are unfolded along its arm, outwards from the carousel: the level where the
// gripper meets the carousel (its port) nearest, then the shelves from the
// bottom up, then the players. Lengths are in the plant's metres (a level is
// gripper.shelf_pitch_m), so two plants drawn alike are to scale.

#include <Eigen/Dense>

#include "mhm/core/config.hpp"

namespace mhm::dashboard {

class PlantGeometry {
 public:
  explicit PlantGeometry(const core::PlantConfig& cfg);

  // Unit vector from the carousel's centre along column `column`'s arm.
  Eigen::Vector2d direction(int column) const;
  // Distance from the centre to level `level` of a column (a shelf, a
  // player's level or the carousel level).
  double radius_of_level(int level) const;
  Eigen::Vector2d level_position(int column, int level) const;
  Eigen::Vector2d player_position(int player) const;
  // Where column `column`'s gripper meets the carousel: on the carousel's rim,
  // under the column.
  Eigen::Vector2d port_position(int column) const;
  // Slot `slot` of the carousel turned by `carousel_angle_deg`.
  Eigen::Vector2d slot_position(int slot, double carousel_angle_deg) const;
  // The carousel slot under column `column` at that angle, or -1 when the carousel
  // stands between two slots (none within a tenth of a slot's pitch).
  int slot_at_port(int column, double carousel_angle_deg) const;

  double carousel_radius() const { return carousel_radius_; }
  double level_pitch() const { return pitch_; }
  // Half the width of the square that holds the whole plant.
  double extent() const;
  int lowest_level() const { return lowest_; }
  int highest_level() const { return highest_; }

 private:
  core::PlantConfig cfg_;
  double pitch_;
  double carousel_radius_;
  double arm_start_;  // radius of the lowest level
  int lowest_;
  int highest_;
};

}  // namespace mhm::dashboard
