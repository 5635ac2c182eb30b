#pragma once
// LatestSlot<T>: triple buffer for "newest value wins" data (map snapshots, object sets, poses).
//
// Thread safety: one writer thread (write, write_with) and one reader thread (read, update,
// value, has_value); has_new() may be called from any thread. Neither side ever blocks or
// allocates (beyond what T's own copy/move assignment does: assigning equal-sized vectors reuses
// their capacity once all three buffers have been written). The reader always sees the newest
// *complete* value and knows whether it is new since its last read. For several readers, use one
// LatestSlot per reader (OutputPort fans out that way).
#include <atomic>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "vantage/runtime/spsc_ring.hpp"  // kCacheLineBytes

namespace vantage::runtime {

// Result of LatestSlot::read(): a pointer to the reader's current value (nullptr until the first
// write has been seen) and whether that value is new since the previous read.
template <class T>
struct LatestView {
  const T* value = nullptr;
  bool is_new = false;
  explicit operator bool() const noexcept { return value != nullptr; }
};

template <class T>
class LatestSlot {
  static_assert(std::is_default_constructible_v<T>, "LatestSlot<T> needs a default constructor");

 public:
  LatestSlot() = default;
  LatestSlot(const LatestSlot&) = delete;
  LatestSlot& operator=(const LatestSlot&) = delete;

  // Writer. Publishes a copy / the moved value as the newest value.
  void write(const T& value) {
    buffers_[back_].value = value;
    publish();
  }
  void write(T&& value) {
    buffers_[back_].value = std::move(value);
    publish();
  }
  // Writer. fill(T&) overwrites the back buffer in place (it holds a value two writes old, or a
  // default-constructed T), then publishes it. Lets large values be refreshed without reallocating.
  template <class Fill>
  void write_with(Fill&& fill) {
    std::forward<Fill>(fill)(buffers_[back_].value);
    publish();
  }

  // Reader. Takes the newest value if one was published since the last update; returns whether
  // it did.
  bool update() noexcept {
    if ((state_.load(std::memory_order_relaxed) & kNewBit) == 0) return false;
    const std::uint8_t previous = state_.exchange(front_, std::memory_order_acq_rel);
    front_ = previous & kIndexMask;
    has_value_ = true;
    return true;
  }
  // Reader. update(), then a view of the current value. The pointer stays valid until the next
  // update()/read() by this reader.
  LatestView<T> read() noexcept {
    const bool is_new = update();
    return {has_value_ ? &buffers_[front_].value : nullptr, is_new};
  }
  // Reader. Whether any value has been taken by update()/read().
  bool has_value() const noexcept { return has_value_; }
  // Reader. The current value (a default T before the first update that returned true).
  const T& value() const noexcept { return buffers_[front_].value; }

  // Any thread. Whether a value was published that the reader has not taken yet.
  bool has_new() const noexcept { return (state_.load(std::memory_order_acquire) & kNewBit) != 0; }

 private:
  static constexpr std::uint8_t kIndexMask = 0x3;
  static constexpr std::uint8_t kNewBit = 0x4;

  void publish() noexcept {
    const std::uint8_t previous =
        state_.exchange(static_cast<std::uint8_t>(back_ | kNewBit), std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  struct alignas(kCacheLineBytes) Buffer {
    T value{};
  };
  Buffer buffers_[3];
  // Index of the middle buffer, plus kNewBit when it holds a value the reader has not taken.
  alignas(kCacheLineBytes) std::atomic<std::uint8_t> state_{1};
  alignas(kCacheLineBytes) std::uint8_t back_ = 0;   // writer-owned
  alignas(kCacheLineBytes) std::uint8_t front_ = 2;  // reader-owned
  bool has_value_ = false;                           // reader-owned
};

}  // namespace vantage::runtime
