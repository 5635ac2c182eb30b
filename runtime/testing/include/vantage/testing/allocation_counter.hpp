#pragma once
// Heap-allocation counting for tests. Linking vantage::testing replaces the global operator
// new/delete (every form) of the binary with versions that count calls, per thread and in total,
// then forward to malloc/free.
//
//   vantage::testing::AllocationScope scope;
//   ... code under test ...
//   EXPECT_EQ(scope.allocations(), 0u);
//
// Thread safety: counters are atomics (total) or thread_local (per thread); AllocationScope
// itself is used on one thread and counts that thread's allocations.
#include <cstdint>

namespace vantage::testing {

// Allocations (operator new calls) made by the calling thread since it started.
std::uint64_t thread_allocations() noexcept;
// Allocations made by all threads since the process started.
std::uint64_t total_allocations() noexcept;
// Deallocations of a non-null pointer by the calling thread.
std::uint64_t thread_deallocations() noexcept;

// Counts the calling thread's allocations and deallocations between construction and the call.
class AllocationScope {
 public:
  AllocationScope() noexcept
      : allocations_at_start_(thread_allocations()),
        deallocations_at_start_(thread_deallocations()) {}
  std::uint64_t allocations() const noexcept {
    return thread_allocations() - allocations_at_start_;
  }
  std::uint64_t deallocations() const noexcept {
    return thread_deallocations() - deallocations_at_start_;
  }

 private:
  std::uint64_t allocations_at_start_;
  std::uint64_t deallocations_at_start_;
};

}  // namespace vantage::testing
