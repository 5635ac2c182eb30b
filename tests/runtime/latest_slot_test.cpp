#include "vantage/runtime/latest_slot.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "vantage/testing/allocation_counter.hpp"

namespace vantage::runtime {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr std::uint64_t kWrites = 200'000;
#else
constexpr std::uint64_t kWrites = 5'000'000;
#endif

TEST(LatestSlot, EmptyUntilFirstWrite) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.has_new());
  const LatestView<int> view = slot.read();
  EXPECT_FALSE(view);
  EXPECT_FALSE(view.is_new);
  EXPECT_FALSE(slot.has_value());
}

TEST(LatestSlot, ReaderGetsNewestAndKnowsWhetherNew) {
  LatestSlot<int> slot;
  slot.write(1);
  slot.write(2);
  slot.write(3);
  EXPECT_TRUE(slot.has_new());
  LatestView<int> view = slot.read();
  ASSERT_TRUE(view);
  EXPECT_TRUE(view.is_new);
  EXPECT_EQ(*view.value, 3);
  view = slot.read();
  ASSERT_TRUE(view);
  EXPECT_FALSE(view.is_new);
  EXPECT_EQ(*view.value, 3);
  slot.write(4);
  EXPECT_TRUE(slot.update());
  EXPECT_EQ(slot.value(), 4);
  EXPECT_FALSE(slot.update());
}

TEST(LatestSlot, WriteWithFillsInPlace) {
  LatestSlot<std::vector<int>> slot;
  for (int round = 0; round < 5; ++round) {
    slot.write_with([&](std::vector<int>& v) { v.assign(3, round); });
  }
  const auto view = slot.read();
  ASSERT_TRUE(view);
  EXPECT_EQ(*view.value, std::vector<int>(3, 4));
}

TEST(LatestSlot, SteadyStateWriteAndReadAllocateNothing) {
  LatestSlot<std::array<double, 32>> fixed;
  LatestSlot<std::vector<double>> sized;
  const std::vector<double> payload(256, 1.5);
  for (int i = 0; i < 4; ++i) {  // warm-up: every one of the three buffers gets its capacity
    sized.write(payload);
    (void)sized.read();
  }
  std::array<double, 32> a{};
  vantage::testing::AllocationScope scope;
  double checksum = 0.0;
  for (int i = 0; i < 10'000; ++i) {
    a[0] = i;
    fixed.write(a);
    checksum += fixed.read().value->at(0);
    sized.write(payload);
    checksum += sized.read().value->at(1);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(checksum, 0.0);
}

// The writer publishes records whose fields are all derived from one sequence number; the
// reader must only ever see complete records with a non-decreasing sequence, and is_new exactly
// when the sequence advanced.
struct Record {
  std::uint64_t sequence = 0;
  std::array<std::uint64_t, 7> derived{};
};

TEST(LatestSlotStress, TwoThreadsSeeCompleteNewestValues) {
  LatestSlot<Record> slot;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    Record r;
    for (std::uint64_t i = 1; i <= kWrites; ++i) {
      r.sequence = i;
      for (std::size_t k = 0; k < r.derived.size(); ++k) r.derived[k] = i * (k + 3);
      slot.write(r);
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0;
  std::uint64_t new_reads = 0;
  bool consistent = true;
  bool monotonic = true;
  bool new_flag_correct = true;
  for (;;) {
    const bool writer_done = done.load(std::memory_order_acquire);
    const LatestView<Record> view = slot.read();
    if (view) {
      const Record& r = *view.value;
      for (std::size_t k = 0; k < r.derived.size(); ++k) {
        consistent &= r.derived[k] == r.sequence * (k + 3);
      }
      monotonic &= r.sequence >= last;
      new_flag_correct &= view.is_new == (r.sequence != last);
      if (view.is_new) ++new_reads;
      last = r.sequence;
    }
    if (writer_done && !slot.has_new()) break;
  }
  writer.join();
  EXPECT_TRUE(consistent);
  EXPECT_TRUE(monotonic);
  EXPECT_TRUE(new_flag_correct);
  EXPECT_EQ(last, kWrites) << "the last write must be seen";
  EXPECT_GT(new_reads, 0u);
}

}  // namespace
}  // namespace vantage::runtime
