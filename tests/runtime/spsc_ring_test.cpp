#include "vantage/runtime/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "vantage/testing/allocation_counter.hpp"

namespace vantage::runtime {
namespace {

#if defined(__SANITIZE_THREAD__)
constexpr std::uint64_t kStressItems = 1'000'000;  // TSan is ~10x slower; CI time budget
#else
constexpr std::uint64_t kStressItems = 10'000'000;
#endif

// Records constructions and destructions of every instance (thread-safe counters).
struct Tracked {
  static std::atomic<std::int64_t> constructed;
  static std::atomic<std::int64_t> destroyed;
  static void reset() {
    constructed = 0;
    destroyed = 0;
  }
  Tracked() : value(0) { ++constructed; }
  explicit Tracked(std::uint64_t v) : value(v) { ++constructed; }
  Tracked(const Tracked& other) : value(other.value) { ++constructed; }
  Tracked(Tracked&& other) noexcept : value(other.value) { ++constructed; }
  Tracked& operator=(const Tracked&) = default;
  Tracked& operator=(Tracked&&) noexcept = default;
  ~Tracked() { ++destroyed; }
  std::uint64_t value;
};
std::atomic<std::int64_t> Tracked::constructed{0};
std::atomic<std::int64_t> Tracked::destroyed{0};

TEST(SpscRing, RejectsBadCapacity) {
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(SpscRing<int>::kMaxCapacity + 1), std::invalid_argument);
  EXPECT_THROW(parse_overflow_policy("newest"), std::invalid_argument);
  EXPECT_EQ(parse_overflow_policy("drop_oldest"), OverflowPolicy::kDropOldest);
  EXPECT_STREQ(to_string(OverflowPolicy::kReject), "reject");
}

TEST(SpscRing, FifoAndRejectWhenFull) {
  SpscRing<int> ring(3);
  EXPECT_EQ(ring.capacity(), 3u);
  EXPECT_TRUE(ring.empty_approx());
  EXPECT_TRUE(ring.try_push(1));
  EXPECT_TRUE(ring.try_emplace(2));
  EXPECT_TRUE(ring.try_push(3));
  EXPECT_FALSE(ring.try_push(4));
  EXPECT_FALSE(ring.try_push(5));
  EXPECT_EQ(ring.dropped(), 2u);
  EXPECT_EQ(ring.size_approx(), 3u);
  int v = 0;
  ASSERT_TRUE(ring.try_pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(ring.try_push(6));  // room again
  for (int expected : {2, 3, 6}) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, expected);
  }
  EXPECT_FALSE(ring.try_pop(v));
  // Wrap around many times.
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(ring.try_push(i));
    ASSERT_TRUE(ring.try_pop(v));
    ASSERT_EQ(v, i);
  }
}

TEST(SpscRing, DropOldestKeepsNewestAndCounts) {
  SpscRing<int> ring(4, OverflowPolicy::kDropOldest);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(ring.try_push(i));
  EXPECT_EQ(ring.dropped(), 6u);
  EXPECT_EQ(ring.size_approx(), 4u);
  int v = 0;
  for (int expected : {6, 7, 8, 9}) {
    ASSERT_TRUE(ring.try_pop(v));
    EXPECT_EQ(v, expected);
  }
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_TRUE(ring.try_push(10));
  ASSERT_TRUE(ring.try_pop(v));
  EXPECT_EQ(v, 10);
}

TEST(SpscRing, DropOldestCapacityOne) {
  SpscRing<std::string> ring(1, OverflowPolicy::kDropOldest);
  EXPECT_TRUE(ring.try_push("a"));
  EXPECT_TRUE(ring.try_push("b"));
  std::string s;
  ASSERT_TRUE(ring.try_pop(s));
  EXPECT_EQ(s, "b");
  EXPECT_EQ(ring.dropped(), 1u);
}

TEST(SpscRing, NonTrivialTypeConstructedAndDestroyedOnce) {
  for (OverflowPolicy policy : {OverflowPolicy::kReject, OverflowPolicy::kDropOldest}) {
    Tracked::reset();
    {
      SpscRing<Tracked> ring(8, policy);
      EXPECT_EQ(Tracked::constructed.load(), 0) << "storage must not construct T";
      for (std::uint64_t i = 0; i < 20; ++i) (void)ring.try_emplace(i);
      Tracked out;
      for (int i = 0; i < 3; ++i) ASSERT_TRUE(ring.try_pop(out));
      // Items still queued are destroyed by the ring's destructor.
    }
    EXPECT_EQ(Tracked::constructed.load(), Tracked::destroyed.load()) << to_string(policy);
    // 20 emplaced (reject keeps 8) + 1 `out`.
    const std::int64_t expected = policy == OverflowPolicy::kReject ? 8 + 1 : 20 + 1;
    EXPECT_EQ(Tracked::constructed.load(), expected) << to_string(policy);
  }
}

TEST(SpscRing, SteadyStatePushPopAllocatesNothing) {
  for (OverflowPolicy policy : {OverflowPolicy::kReject, OverflowPolicy::kDropOldest}) {
    SpscRing<std::uint64_t> ring(16, policy);
    std::uint64_t v = 0;
    vantage::testing::AllocationScope scope;
    for (std::uint64_t i = 0; i < 10'000; ++i) {
      (void)ring.try_push(i);
      (void)ring.try_push(i);
      (void)ring.try_pop(v);
    }
    EXPECT_EQ(scope.allocations(), 0u) << to_string(policy);
  }
  // The helper itself sees allocations (so the zero above can fail).
  vantage::testing::AllocationScope scope;
  auto* p = new SpscRing<int>(4);
  delete p;
  EXPECT_GE(scope.allocations(), 2u);
}

// Producer retries every refused push: nothing may be lost, order and sum must hold.
TEST(SpscRingStress, RejectTwoThreadsNothingLost) {
  SpscRing<std::uint64_t> ring(1024);
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kStressItems; ++i) {
      while (!ring.try_push(i)) ++refused;
    }
  });
  std::uint64_t expected = 0;
  std::uint64_t sum = 0;
  bool in_order = true;
  std::uint64_t v = 0;
  while (expected < kStressItems) {
    if (ring.try_pop(v)) {
      in_order &= (v == expected);
      sum += v;
      ++expected;
    }
  }
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_EQ(sum, kStressItems * (kStressItems - 1) / 2);
  EXPECT_FALSE(ring.try_pop(v));
  EXPECT_EQ(ring.dropped(), refused);
  std::printf("reject stress: %llu items, %llu refused pushes retried\n",
              static_cast<unsigned long long>(kStressItems),
              static_cast<unsigned long long>(refused));
}

// Producer never fails; consumer sees a strictly increasing subsequence; received + dropped
// must equal pushed exactly.
TEST(SpscRingStress, DropOldestTwoThreadsExactAccounting) {
  SpscRing<std::uint64_t> ring(64, OverflowPolicy::kDropOldest);
  std::atomic<bool> producer_done{false};
  bool producer_ok = true;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kStressItems; ++i) producer_ok &= ring.try_push(i);
    producer_done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0;
  std::uint64_t last = 0;
  bool increasing = true;
  std::uint64_t v = 0;
  for (;;) {
    if (ring.try_pop(v)) {
      increasing &= (received == 0 || v > last);
      last = v;
      ++received;
    } else if (producer_done.load(std::memory_order_acquire)) {
      while (ring.try_pop(v)) {
        increasing &= (received == 0 || v > last);
        last = v;
        ++received;
      }
      break;
    }
  }
  producer.join();
  EXPECT_TRUE(producer_ok);
  EXPECT_TRUE(increasing);
  EXPECT_EQ(last, kStressItems - 1) << "the newest item must arrive";
  EXPECT_EQ(received + ring.dropped(), kStressItems);
  EXPECT_GT(received, 0u);
  std::printf("drop_oldest stress: %llu pushed, %llu received, %llu dropped\n",
              static_cast<unsigned long long>(kStressItems),
              static_cast<unsigned long long>(received),
              static_cast<unsigned long long>(ring.dropped()));
}

// Non-trivial payload under drop_oldest with two threads: contents intact, lifecycle balanced.
TEST(SpscRingStress, DropOldestNonTrivialPayload) {
  constexpr std::uint64_t kItems = kStressItems / 20;
  Tracked::reset();
  std::uint64_t received = 0;
  std::uint64_t dropped = 0;
  bool intact = true;
  {
    SpscRing<std::pair<Tracked, std::string>> ring(8, OverflowPolicy::kDropOldest);
    std::atomic<bool> done{false};
    std::thread producer([&] {
      for (std::uint64_t i = 0; i < kItems; ++i) {
        (void)ring.try_emplace(Tracked(i), std::string(40, static_cast<char>('a' + i % 26)));
      }
      done.store(true, std::memory_order_release);
    });
    std::pair<Tracked, std::string> item;
    for (;;) {
      const bool was_done = done.load(std::memory_order_acquire);
      if (ring.try_pop(item)) {
        intact &= item.second == std::string(40, static_cast<char>('a' + item.first.value % 26));
        ++received;
      } else if (was_done) {
        break;
      }
    }
    producer.join();
    dropped = ring.dropped();
  }
  EXPECT_TRUE(intact);
  EXPECT_EQ(received + dropped, kItems);
  EXPECT_EQ(Tracked::constructed.load(), Tracked::destroyed.load());
}

}  // namespace
}  // namespace vantage::runtime
