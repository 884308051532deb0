// The posts mhm_loadgen seats its users at: the workload's, as mhm_sim.
#include "mhm/clients/load_setup.hpp"

#include <gtest/gtest.h>

namespace mhm::clients {
namespace {

TEST(LoadPosts, ThePlantsWhenTheWorkloadSetsNone) {
  sim::Workload w;
  EXPECT_EQ(std::get<int>(load_posts(30, w)), 30);
}

TEST(LoadPosts, TheWorkloadsWhenThePlantHasThem) {
  sim::Workload w;
  w.posts = 20;
  EXPECT_EQ(std::get<int>(load_posts(30, w)), 20) << "the extra ten stay free";
  w.posts = 200;
  EXPECT_EQ(std::get<int>(load_posts(200, w)), 200);
}

TEST(LoadPosts, APlantWithFewerIsAnErrorThatSaysHowToStartIt) {
  sim::Workload w;
  w.source = "kiosk.yaml";
  w.posts = 200;
  const auto r = load_posts(30, w);
  ASSERT_TRUE(std::holds_alternative<std::string>(r));
  const auto& why = std::get<std::string>(r);
  EXPECT_NE(why.find("kiosk.yaml"), std::string::npos) << why;
  EXPECT_NE(why.find("--posts 200"), std::string::npos) << why;
}

}  // namespace
}  // namespace mhm::clients
