#pragma once
// SpscRing<T>: bounded, lock-free single-producer/single-consumer ring with an explicit overflow
// policy chosen per connection.
//
// Thread safety: exactly one producer thread may call the producer functions (try_push,
// try_emplace, note_rejected) and exactly one consumer thread the consumer functions (try_pop).
// size_approx(), empty_approx(), dropped(), capacity() and policy() may be called from any thread.
// Nothing allocates after construction; no function locks; every T is constructed exactly once
// (on push) and destroyed exactly once (on pop, on being overwritten, or in ~SpscRing).
//
// Policies:
//  - kReject: when full, try_push returns false and the drop is counted (dropped()). This mode is
//    the rigtorp design: head and tail on separate cache lines, each side caching the other's
//    index, storage padded so no slot shares a line with a neighbour allocation.
//  - kDropOldest: the producer never fails; when full, the oldest unread item is discarded
//    (counted in dropped()) and the consumer continues with the newest items, in push order.
//    The producer never writes into an item the consumer may be reading: items live in
//    capacity + 1 buffers addressed through an index ring; the producer discards the oldest item
//    by advancing the shared head with a CAS (so it only ever reclaims an item the consumer has
//    not claimed), and the consumer claims an item with the same CAS before reading it and hands
//    the buffer back through a free-index ring. Producer: wait-free. Consumer: lock-free.
#include <algorithm>
#include <atomic>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace vantage::runtime {

// Size of a cache line in bytes, used to keep producer and consumer state apart. (Fixed at 64
// rather than std::hardware_destructive_interference_size, whose value GCC warns may change
// between compiler versions and so must not appear in headers.)
inline constexpr std::size_t kCacheLineBytes = 64;

enum class OverflowPolicy : std::uint8_t {
  kReject,      // producer sees false when full; the drop is counted
  kDropOldest,  // producer always succeeds; the oldest unread item is discarded and counted
};

// "reject" / "drop_oldest".
const char* to_string(OverflowPolicy policy);
// Parses "reject" / "drop_oldest"; throws std::invalid_argument otherwise.
OverflowPolicy parse_overflow_policy(const std::string& text);

template <class T>
class SpscRing {
  static_assert(std::is_nothrow_destructible_v<T>, "SpscRing<T> needs a nothrow destructor");

 public:
  // Largest capacity accepted (buffer indices are 32-bit in kDropOldest mode).
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 30;

  // capacity: number of items the ring holds, 1 .. kMaxCapacity. Allocates all storage here.
  // Throws std::invalid_argument on a capacity out of range.
  explicit SpscRing(std::size_t capacity, OverflowPolicy policy = OverflowPolicy::kReject)
      : capacity_(capacity), policy_(policy) {
    if (capacity < 1 || capacity > kMaxCapacity) {
      throw std::invalid_argument("SpscRing capacity must be in [1, 2^30], got " +
                                  std::to_string(capacity));
    }
    // Both modes keep capacity + 1 item slots; padding slots on both ends keep the item storage
    // off the cache lines of whatever the allocator puts next to it.
    slot_count_ = capacity_ + 1;
    storage_ = static_cast<T*>(
        ::operator new ((slot_count_ + 2 * kPadding) * sizeof(T), std::align_val_t{kAlign}));
    if (policy_ == OverflowPolicy::kDropOldest) {
      order_ = new std::atomic<std::uint32_t>[capacity_];
      free_ = new std::atomic<std::uint32_t>[slot_count_];
      for (std::size_t i = 0; i < capacity_; ++i) order_[i].store(0, std::memory_order_relaxed);
      for (std::size_t i = 0; i < slot_count_; ++i) {
        free_[i].store(static_cast<std::uint32_t>(i), std::memory_order_relaxed);
      }
      free_tail_.store(slot_count_, std::memory_order_relaxed);  // every buffer starts free
    }
  }

  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  ~SpscRing() {
    if (policy_ == OverflowPolicy::kReject) {
      std::size_t read = head_.load(std::memory_order_relaxed);
      const std::size_t write = tail_.load(std::memory_order_relaxed);
      while (read != write) {
        slot(read).~T();
        if (++read == slot_count_) read = 0;
      }
    } else {
      const std::size_t write = tail_.load(std::memory_order_relaxed);
      for (std::size_t i = head_.load(std::memory_order_relaxed); i != write; ++i) {
        slot(order_[i % capacity_].load(std::memory_order_relaxed)).~T();
      }
      delete[] order_;
      delete[] free_;
    }
    ::operator delete (storage_, std::align_val_t{kAlign});
  }

  // Producer. Constructs the item in place from args. kReject: returns false (and counts a drop)
  // when full. kDropOldest: always returns true.
  template <class... Args>
  [[nodiscard]] bool try_emplace(Args&&... args) noexcept(
      std::is_nothrow_constructible_v<T, Args&&...>) {
    return emplace<true>(std::forward<Args>(args)...);
  }
  // Producer. Like try_emplace, but a refusal is not counted as a drop (for callers that retry).
  template <class... Args>
  [[nodiscard]] bool try_emplace_uncounted(Args&&... args) noexcept(
      std::is_nothrow_constructible_v<T, Args&&...>) {
    return emplace<false>(std::forward<Args>(args)...);
  }

 private:
  template <bool kCountDrop, class... Args>
  bool emplace(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args&&...>) {
    if (policy_ == OverflowPolicy::kDropOldest) {
      emplace_overwriting(std::forward<Args>(args)...);
      return true;
    }
    const std::size_t write = tail_.load(std::memory_order_relaxed);
    std::size_t next = write + 1;
    if (next == slot_count_) next = 0;
    if (next == cached_head_) {
      cached_head_ = head_.load(std::memory_order_acquire);
      if (next == cached_head_) {
        if constexpr (kCountDrop) note_rejected();
        return false;
      }
    }
    ::new (static_cast<void*>(&slot(write))) T(std::forward<Args>(args)...);
    tail_.store(next, std::memory_order_release);
    return true;
  }

 public:
  // Producer. Same contract as try_emplace.
  [[nodiscard]] bool try_push(const T& value) noexcept(std::is_nothrow_copy_constructible_v<T>) {
    return try_emplace(value);
  }
  [[nodiscard]] bool try_push(T&& value) noexcept(std::is_nothrow_move_constructible_v<T>) {
    return try_emplace(std::move(value));
  }

  // Consumer. Moves the oldest item into out and destroys it in the ring; false when empty.
  [[nodiscard]] bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    if (policy_ == OverflowPolicy::kDropOldest) return pop_claiming(out);
    const std::size_t read = head_.load(std::memory_order_relaxed);
    if (read == cached_tail_) {
      cached_tail_ = tail_.load(std::memory_order_acquire);
      if (read == cached_tail_) return false;
    }
    T& item = slot(read);
    out = std::move(item);
    item.~T();
    std::size_t next = read + 1;
    if (next == slot_count_) next = 0;
    head_.store(next, std::memory_order_release);
    return true;
  }

  // Producer. Counts one rejected item without touching the ring (used by callers that decide
  // on their own that an item does not fit, e.g. the stepped executor's staged outputs).
  void note_rejected() noexcept {
    dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  // Any thread. Items currently queued; exact when called from the producer or consumer thread
  // while the other side is idle, otherwise a snapshot.
  std::size_t size_approx() const noexcept {
    const std::size_t read = head_.load(std::memory_order_acquire);
    const std::size_t write = tail_.load(std::memory_order_acquire);
    if (policy_ == OverflowPolicy::kDropOldest) return write >= read ? write - read : 0;
    return write >= read ? write - read : write + slot_count_ - read;
  }
  bool empty_approx() const noexcept { return size_approx() == 0; }

  // Any thread. kReject: pushes refused so far. kDropOldest: items discarded unread so far.
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

  std::size_t capacity() const noexcept { return capacity_; }
  OverflowPolicy policy() const noexcept { return policy_; }

 private:
  static constexpr std::size_t kAlign = std::max(alignof(T), kCacheLineBytes);
  static constexpr std::size_t kPadding = (kCacheLineBytes - 1) / sizeof(T) + 1;

  T& slot(std::size_t index) noexcept { return storage_[index + kPadding]; }

  // kDropOldest producer. Indices head_/tail_ count items since construction (64-bit, no wrap).
  template <class... Args>
  void emplace_overwriting(Args&&... args) {
    const std::size_t write = tail_.load(std::memory_order_relaxed);
    std::size_t read = head_.load(std::memory_order_acquire);
    std::uint32_t buffer = 0;
    bool have_buffer = false;
    if (write - read >= capacity_) {
      // Full: try to discard the oldest item. Only the producer writes order_, and the entry for
      // item `read` is not rewritten before item read + capacity, i.e. this push.
      const std::uint32_t oldest = order_[read % capacity_].load(std::memory_order_relaxed);
      if (head_.compare_exchange_strong(read, read + 1, std::memory_order_acq_rel,
                                        std::memory_order_acquire)) {
        slot(oldest).~T();
        buffer = oldest;
        have_buffer = true;
        note_rejected();
      }
      // else: the consumer claimed it first, so the ring is no longer full.
    }
    if (!have_buffer) {
      // At most capacity - 1 items are queued and the consumer holds at most one buffer, so at
      // least one of the capacity + 1 buffers is in the free ring.
      const std::size_t free_read = free_head_.load(std::memory_order_relaxed);
      // Pairs with the consumer's release store of free_tail_ that handed the buffer back.
      [[maybe_unused]] const std::size_t free_write = free_tail_.load(std::memory_order_acquire);
      assert(free_write != free_read && "SpscRing: free-buffer ring unexpectedly empty");
      buffer = free_[free_read % slot_count_].load(std::memory_order_relaxed);
      free_head_.store(free_read + 1, std::memory_order_relaxed);
    }
    ::new (static_cast<void*>(&slot(buffer))) T(std::forward<Args>(args)...);
    order_[write % capacity_].store(buffer, std::memory_order_relaxed);
    tail_.store(write + 1, std::memory_order_release);
  }

  // kDropOldest consumer.
  bool pop_claiming(T& out) {
    std::size_t read = head_.load(std::memory_order_acquire);
    for (;;) {
      if (read >= cached_tail_) {
        cached_tail_ = tail_.load(std::memory_order_acquire);
        if (read >= cached_tail_) return false;
      }
      const std::uint32_t buffer = order_[read % capacity_].load(std::memory_order_relaxed);
      // Claim item `read`; if the producer discarded it meanwhile, `read` is refreshed and the
      // (never dereferenced) buffer index is thrown away.
      if (head_.compare_exchange_weak(read, read + 1, std::memory_order_acq_rel,
                                      std::memory_order_acquire)) {
        T& item = slot(buffer);
        out = std::move(item);
        item.~T();
        const std::size_t free_write = free_tail_.load(std::memory_order_relaxed);
        free_[free_write % slot_count_].store(buffer, std::memory_order_relaxed);
        free_tail_.store(free_write + 1, std::memory_order_release);
        return true;
      }
    }
  }

  // Shared, read-only after construction.
  alignas(kCacheLineBytes) std::size_t capacity_;
  std::size_t slot_count_ = 0;
  OverflowPolicy policy_;
  T* storage_ = nullptr;
  std::atomic<std::uint32_t>* order_ = nullptr;  // kDropOldest: buffer of each queued item
  std::atomic<std::uint32_t>* free_ = nullptr;   // kDropOldest: free-buffer ring

  // Producer-owned line.
  alignas(kCacheLineBytes) std::atomic<std::size_t> tail_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::size_t> free_head_{0};  // kDropOldest: next free buffer to take
  alignas(kCacheLineBytes) std::size_t cached_head_ = 0;

  // Consumer-owned line.
  alignas(kCacheLineBytes) std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> free_tail_{0};  // kDropOldest: where the next freed buffer goes
  alignas(kCacheLineBytes) std::size_t cached_tail_ = 0;
};

}  // namespace vantage::runtime
