// The route estimator on its own: the route of a delivery from the predicted
// state, through the carousel when its column has no free player, and none
// when it cannot start.

#include <gtest/gtest.h>

#include "mhm/core/route_estimator.hpp"

namespace mhm::core {
namespace {

struct RouteEstimatorTest : ::testing::Test {
  PlantConfig cfg;  // the defaults of DESIGN.md section 1
  TimingModel timing{cfg};
  Housekeeper housekeeper{cfg, timing};
  PlantState current = PlantState::initial(cfg);
  Plan plan{current};
  AgentService service;
  FaultPolicy faults{cfg.discs};
  std::vector<double> popularity = std::vector<double>(static_cast<std::size_t>(cfg.discs), 1.0);
  RouteEstimator routes{cfg,
                        timing,
                        plan,
                        service,
                        faults,
                        housekeeper,
                        [this](TimeUs) -> const std::vector<double>& { return popularity; }};
  const DiscId disc = 0;
  const Place shelf = current.where(disc);

  MacroAction deliver() const {
    MacroAction m;
    m.kind = MacroKind::Deliver;
    m.disc = disc;
    m.column = shelf.column;
    return m;
  }
};

TEST_F(RouteEstimatorTest, ADeliveryGoesToAFreePlayerOfItsColumn) {
  const auto r = routes.route(deliver(), 0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->source, shelf);
  EXPECT_EQ(r->column, shelf.column);
  EXPECT_EQ(r->to_column, shelf.column);
  EXPECT_EQ(cfg.column_of_player(r->player), shelf.column);
  EXPECT_GT(r->estimate_s, 0.0);
}

TEST_F(RouteEstimatorTest, WithoutAFreePlayerItGoesThroughTheCarousel) {
  for (int i = 0; i < cfg.players_per_column(); ++i)
    service.take_out(player(shelf.column * cfg.players_per_column() + i), OutOfService::Operator, "maintenance");
  const auto r = routes.route(deliver(), 0);
  ASSERT_TRUE(r.has_value());
  EXPECT_NE(r->to_column, shelf.column);
  EXPECT_GE(r->slot, 0);
  EXPECT_EQ(cfg.column_of_player(r->player), r->to_column);
}

TEST_F(RouteEstimatorTest, NoRouteForAnUncertainDiscOrAGripperOutOfService) {
  faults.set_uncertain(disc, true);
  EXPECT_EQ(routes.route(deliver(), 0), std::nullopt);
  faults.set_uncertain(disc, false);
  service.take_out(linear_element(shelf.column), OutOfService::Dead, "its process is gone");
  EXPECT_EQ(routes.route(deliver(), 0), std::nullopt);
  EXPECT_EQ(routes.first_column_in_service(), shelf.column == 0 ? 1 : 0);
}

}  // namespace
}  // namespace mhm::core
