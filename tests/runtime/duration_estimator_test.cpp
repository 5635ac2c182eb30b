#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "vantage/runtime/timing.hpp"

namespace vantage::runtime {
namespace {

TEST(DurationEstimator, StartsAtPriorThenFollowsEwma) {
  DurationEstimator e(0.5, 0.25);
  EXPECT_DOUBLE_EQ(e.estimate_s(), 0.5);
  EXPECT_EQ(e.measurements(), 0u);
  ASSERT_TRUE(e.add_measurement(1.0));
  EXPECT_DOUBLE_EQ(e.estimate_s(), 0.75 * 0.5 + 0.25 * 1.0);
  ASSERT_TRUE(e.add_measurement(1.0));
  EXPECT_DOUBLE_EQ(e.estimate_s(), 0.75 * (0.75 * 0.5 + 0.25) + 0.25);
  EXPECT_EQ(e.measurements(), 2u);
  e.reset();
  EXPECT_DOUBLE_EQ(e.estimate_s(), 0.5);
}

TEST(DurationEstimator, ConvergesToSteadyMeasurement) {
  DurationEstimator e(1.0);
  for (int i = 0; i < 200; ++i) ASSERT_TRUE(e.add_measurement(0.02));
  EXPECT_NEAR(e.estimate_s(), 0.02, 1e-9);
}

TEST(DurationEstimator, AlphaOneTracksLastMeasurement) {
  DurationEstimator e(1.0, 1.0);
  ASSERT_TRUE(e.add_measurement(0.3));
  EXPECT_DOUBLE_EQ(e.estimate_s(), 0.3);
}

TEST(DurationEstimator, IgnoresInvalidMeasurements) {
  DurationEstimator e(0.1);
  EXPECT_FALSE(e.add_measurement(-1.0));
  EXPECT_FALSE(e.add_measurement(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(e.add_measurement(std::numeric_limits<double>::infinity()));
  EXPECT_EQ(e.measurements(), 0u);
  EXPECT_DOUBLE_EQ(e.estimate_s(), 0.1);
}

TEST(DurationEstimator, RejectsBadConfiguration) {
  EXPECT_THROW(DurationEstimator(0.0), std::invalid_argument);
  EXPECT_THROW(DurationEstimator(-1.0), std::invalid_argument);
  EXPECT_THROW(DurationEstimator(std::nan("")), std::invalid_argument);
  EXPECT_THROW(DurationEstimator(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(DurationEstimator(1.0, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::runtime
