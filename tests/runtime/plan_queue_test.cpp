#include "vantage/runtime/plan_queue.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace vantage::runtime {
namespace {

TEST(PlanQueue, DefaultCapacityIsTwo) {
  PlanQueue<int> q;
  EXPECT_EQ(q.capacity(), 2u);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_TRUE(q.full());
  EXPECT_FALSE(q.try_push(3));
  EXPECT_EQ(q.size(), 2u);
}

TEST(PlanQueue, FifoWithWrapAround) {
  PlanQueue<std::string> q(3);
  for (int round = 0; round < 10; ++round) {
    ASSERT_TRUE(q.try_push("a" + std::to_string(round)));
    ASSERT_TRUE(q.try_push("b" + std::to_string(round)));
    ASSERT_NE(q.front(), nullptr);
    EXPECT_EQ(*q.front(), "a" + std::to_string(round));
    EXPECT_EQ(*q.back(), "b" + std::to_string(round));
    EXPECT_EQ(*q.at(1), "b" + std::to_string(round));
    EXPECT_EQ(q.at(2), nullptr);
    std::string out;
    ASSERT_TRUE(q.try_pop(out));
    EXPECT_EQ(out, "a" + std::to_string(round));
    q.pop();
    EXPECT_TRUE(q.empty());
  }
  std::string out;
  EXPECT_FALSE(q.try_pop(out));
  EXPECT_EQ(q.front(), nullptr);
}

TEST(PlanQueue, MoveOnlyPlansAndClear) {
  PlanQueue<std::unique_ptr<std::vector<double>>> q;
  ASSERT_TRUE(q.try_push(std::make_unique<std::vector<double>>(3, 1.0)));
  ASSERT_TRUE(q.try_push(std::make_unique<std::vector<double>>(2, 2.0)));
  EXPECT_EQ((*q.front())->size(), 3u);
  q.clear();
  EXPECT_TRUE(q.empty());
  EXPECT_TRUE(q.try_push(std::make_unique<std::vector<double>>(1, 3.0)));
  EXPECT_EQ(q.size(), 1u);
}

TEST(PlanQueue, RejectsZeroCapacity) {
  EXPECT_THROW(PlanQueue<int>(0), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::runtime
