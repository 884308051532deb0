// The figures every console prints (mhm/core/human_units.hpp).
#include "mhm/core/human_units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mhm::core {
namespace {

TEST(Figure, KeepsThreeSignificantDigitsAndTheWholeIntegerPart) {
  EXPECT_EQ(figure(10.4865), "10.5");
  EXPECT_EQ(figure(12.6862), "12.7");
  EXPECT_EQ(figure(0.012345), "0.0123");
  EXPECT_EQ(figure(12345.6), "12346");
  EXPECT_EQ(figure(-3.14159), "-3.14");
  EXPECT_EQ(figure(3.14159, 1), "3");
}

TEST(Figure, DropsZerosThatSayNothing) {
  EXPECT_EQ(figure(2.0), "2");
  EXPECT_EQ(figure(2.5), "2.5");
  EXPECT_EQ(figure(0.0), "0");
  EXPECT_EQ(figure(-0.0), "0");
}

TEST(Figure, RoundingUpToANewDigitKeepsTheDigitsAskedFor) {
  EXPECT_EQ(figure(9.996), "10");
  EXPECT_EQ(figure(0.09996), "0.1");
  EXPECT_EQ(figure(99.96), "100");
}

TEST(Figure, NotANumberIsADash) {
  EXPECT_EQ(figure(std::numeric_limits<double>::quiet_NaN()), "-");
  EXPECT_EQ(figure(std::numeric_limits<double>::infinity()), "-");
}

TEST(DurationText, PicksTheUnitThatSuitsIt) {
  EXPECT_EQ(duration_text(0.000850), "850 us");
  EXPECT_EQ(duration_text(0.004070), "4.07 ms");
  EXPECT_EQ(duration_text(0.114258), "114 ms");
  EXPECT_EQ(duration_text(12.6862), "12.7 s");
  EXPECT_EQ(duration_text(125.3), "2 min 05 s");
  EXPECT_EQ(duration_text(3725.0), "1 h 02 min");
  EXPECT_EQ(duration_text(0.0), "0 us");
  EXPECT_EQ(duration_text(-1.0), "-");
  EXPECT_EQ(duration_text_us(4070), "4.07 ms");
}

TEST(SinceStart, HoursMinutesSecondsAndATenth) {
  EXPECT_EQ(since_start(0), "+00:00:00.0");
  EXPECT_EQ(since_start((12 * 60 + 31) * kUsPerSecond + 450'000), "+00:12:31.4");
  EXPECT_EQ(since_start(100 * 3600 * kUsPerSecond), "+100:00:00.0");
  EXPECT_EQ(since_start(-kUsPerSecond), "-00:00:01.0");
}

TEST(Percent, OfAWholeOrADash) {
  EXPECT_EQ(percent(1, 8), "12.5 %");
  EXPECT_EQ(percent(0, 8), "0 %");
  EXPECT_EQ(percent(1, 0), "-");
}

}  // namespace
}  // namespace mhm::core
