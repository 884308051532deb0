// The loadgen's waits in fixed memory: its percentiles against the exact
// nearest-rank ones of the same samples, within the documented error.
#include "mhm/clients/wait_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace mhm::clients {
namespace {

// The definition the loadgen used when it kept every wait.
double exact_percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

void expect_close_to_exact(const std::vector<double>& samples, const char* what) {
  WaitHistogram h;
  double sum = 0;
  for (double x : samples) {
    h.add(x);
    sum += x;
  }
  ASSERT_EQ(h.count(), samples.size());
  EXPECT_NEAR(h.mean_s(), sum / static_cast<double>(samples.size()), 1e-9 * sum) << what;
  EXPECT_EQ(h.max_s(), *std::max_element(samples.begin(), samples.end())) << what;
  EXPECT_EQ(h.percentile(1.0), h.max_s()) << what;
  EXPECT_EQ(h.percentile(0.0), *std::min_element(samples.begin(), samples.end())) << what;
  for (double q : {0.01, 0.10, 0.50, 0.90, 0.95, 0.99, 0.999}) {
    const double exact = exact_percentile(samples, q);
    const double estimate = h.percentile(q);
    // A hair over the bound for the log's rounding at a bucket's edge.
    EXPECT_LE(std::abs(estimate - exact), exact * WaitHistogram::kRelativeError * (1 + 1e-9))
        << what << ": q " << q << " exact " << exact << " estimate " << estimate;
  }
}

TEST(WaitHistogram, TheDocumentedBoundIsUnderOnePercent) {
  EXPECT_LT(WaitHistogram::kRelativeError, 0.01);
  EXPECT_GT(WaitHistogram::kHighestS, 1e7) << "116 days of waiting fit inside";
  EXPECT_LT(WaitHistogram::kHighestS, 1.1e7);
}

TEST(WaitHistogram, PercentilesOfKioskLikeWaitsAreWithinTheBound) {
  // Waits of a loaded plant: a lognormal body with a long tail.
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> wait(std::log(40.0), 1.0);
  std::vector<double> samples(200'000);
  for (double& x : samples) x = wait(rng);
  expect_close_to_exact(samples, "lognormal");
}

TEST(WaitHistogram, PercentilesOverManyDecadesAreWithinTheBound) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> decade(-2.0, 6.0);  // 10 ms .. 11 days
  std::vector<double> samples(50'000);
  for (double& x : samples) x = std::pow(10.0, decade(rng));
  expect_close_to_exact(samples, "log-uniform");
}

TEST(WaitHistogram, FewOrEqualSamplesAreExact) {
  WaitHistogram h;
  EXPECT_EQ(h.percentile(0.99), 0.0) << "empty";
  EXPECT_EQ(h.mean_s(), 0.0);
  h.add(12.5);
  EXPECT_EQ(h.percentile(0.5), 12.5);
  EXPECT_EQ(h.percentile(0.99), 12.5);
  for (int i = 0; i < 99; ++i) h.add(12.5);
  EXPECT_EQ(h.percentile(0.5), 12.5) << "clamped to the smallest and largest seen";
  EXPECT_EQ(h.mean_s(), 12.5);
}

TEST(WaitHistogram, WaitsOutsideItsRangeAreStillCounted) {
  WaitHistogram h;
  h.add(-1.0);    // counts as 0
  h.add(0.0004);  // below 1 ms
  h.add(0.0006);
  h.add(2e7);  // above the top
  EXPECT_EQ(h.count(), 4u);
  EXPECT_EQ(h.min_s(), 0.0);
  EXPECT_LE(std::abs(h.percentile(0.5) - 0.0004), WaitHistogram::kLowestS) << "within 1 ms below 1 ms";
  EXPECT_EQ(h.percentile(1.0), 2e7) << "the largest, exact";
  EXPECT_LE(std::abs(h.percentile(0.75) - 0.0006), WaitHistogram::kLowestS) << "rank 3 of 4";
}

TEST(WaitHistogram, ItsMemoryDoesNotGrowWithTheRun) {
  // Fixed storage: what a million waits take is what none take.
  EXPECT_LT(sizeof(WaitHistogram), 16u * 1024u);
  WaitHistogram h;
  for (int i = 0; i < 1'000'000; ++i) h.add(1.0 + (i % 1000));
  EXPECT_EQ(h.count(), 1'000'000u);
  EXPECT_NEAR(h.percentile(0.5), 500.0, 500.0 * WaitHistogram::kRelativeError);
}

}  // namespace
}  // namespace mhm::clients
