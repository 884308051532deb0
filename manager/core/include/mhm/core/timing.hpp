#pragma once
// Duration of every elementary action, from the config and the plant's
// geometry (a gripper's travel, the carousel's turns). The planner uses it to
// estimate, the simulated devices to decide how long they really take.

#include "mhm/core/config.hpp"
#include "mhm/core/plant_geometry.hpp"
#include "mhm/core/types.hpp"

namespace mhm::core {

class TimingModel {
 public:
  explicit TimingModel(const PlantConfig& cfg);

  // Trapezoidal profile: d/v + v/a when d > v^2/a, else 2*sqrt(d/a).
  TimeUs move(int from_level, int to_level) const;
  TimeUs pick() const { return pick_; }
  TimeUs place() const { return place_; }
  // Shortest way round, trapezoidal in angle.
  TimeUs rotate(double from_deg, double to_deg) const;
  TimeUs load() const { return load_; }
  TimeUs eject() const { return eject_; }
  TimeUs play() const { return 0; }
  TimeUs connect() const { return connect_; }

  const PlantGeometry& geometry() const { return geometry_; }

 private:
  static double trapezoid_s(double distance, double v_max, double a_max);
  PlantGeometry geometry_;
  GripperSpec gripper_;
  CarouselSpec carousel_;
  TimeUs pick_, place_, load_, eject_, connect_;
};

}  // namespace mhm::core
