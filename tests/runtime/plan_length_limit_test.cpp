#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "vantage/runtime/timing.hpp"

namespace vantage::runtime {
namespace {

TEST(PlanLengthLimit, IsEquationSix) {
  // D_planmax = T_plan * D_map / T_map
  EXPECT_DOUBLE_EQ(plan_length_limit(0.5, 0.25, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(plan_length_limit(1.0, 2.0, 3.0), 1.5);
  EXPECT_DOUBLE_EQ(plan_length_limit(0.2, 0.2, 0.0), 0.0);
  // Doubling the planning time doubles the limit; doubling the map time halves it.
  EXPECT_DOUBLE_EQ(plan_length_limit(2.0, 1.0, 1.0), 2.0 * plan_length_limit(1.0, 1.0, 1.0));
  EXPECT_DOUBLE_EQ(plan_length_limit(1.0, 2.0, 1.0), 0.5 * plan_length_limit(1.0, 1.0, 1.0));
}

TEST(PlanLengthLimit, RejectsInvalidInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THROW(plan_length_limit(0.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(plan_length_limit(1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(plan_length_limit(1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(plan_length_limit(1.0, 1.0, -0.1), std::invalid_argument);
  EXPECT_THROW(plan_length_limit(nan, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(plan_length_limit(1.0, inf, 1.0), std::invalid_argument);
  EXPECT_THROW(plan_length_limit(1.0, 1.0, inf), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::runtime
