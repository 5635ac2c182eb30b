#pragma once
// PlanQueue<Plan>: FIFO of at most k plans (default 2: the one being executed and the next one,
// paper §8), storage allocated once in the constructor.
//
// Thread safety: not thread-safe; owned by one component (plans cross components through ports).
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vantage::runtime {

template <class Plan>
class PlanQueue {
 public:
  static constexpr std::size_t kDefaultCapacity = 2;

  // capacity: k >= 1 plans; throws std::invalid_argument otherwise.
  explicit PlanQueue(std::size_t capacity = kDefaultCapacity) : slots_(capacity) {
    if (capacity < 1) throw std::invalid_argument("PlanQueue capacity must be >= 1, got 0");
  }

  // Appends a plan; false (and the plan untouched in the caller) when k plans are queued.
  [[nodiscard]] bool try_push(Plan&& plan) {
    if (full()) return false;
    slots_[(first_ + size_) % slots_.size()].emplace(std::move(plan));
    ++size_;
    return true;
  }
  [[nodiscard]] bool try_push(const Plan& plan) {
    if (full()) return false;
    slots_[(first_ + size_) % slots_.size()].emplace(plan);
    ++size_;
    return true;
  }

  // The oldest plan (the one to execute), or nullptr when empty.
  Plan* front() noexcept { return empty() ? nullptr : &*slots_[first_]; }
  const Plan* front() const noexcept { return empty() ? nullptr : &*slots_[first_]; }
  // The newest plan, or nullptr when empty.
  const Plan* back() const noexcept {
    return empty() ? nullptr : &*slots_[(first_ + size_ - 1) % slots_.size()];
  }
  // The i-th plan from the front (0 = front), or nullptr if i >= size().
  const Plan* at(std::size_t i) const noexcept {
    return i < size_ ? &*slots_[(first_ + i) % slots_.size()] : nullptr;
  }

  // Removes the oldest plan into out; false when empty.
  [[nodiscard]] bool try_pop(Plan& out) {
    if (empty()) return false;
    out = std::move(*slots_[first_]);
    pop();
    return true;
  }
  // Removes the oldest plan, if any.
  void pop() noexcept {
    if (empty()) return;
    slots_[first_].reset();
    first_ = (first_ + 1) % slots_.size();
    --size_;
  }
  // Removes every plan (e.g. when the map invalidated them).
  void clear() noexcept {
    while (!empty()) pop();
  }

  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return slots_.size(); }
  bool empty() const noexcept { return size_ == 0; }
  bool full() const noexcept { return size_ == slots_.size(); }

 private:
  std::vector<std::optional<Plan>> slots_;
  std::size_t first_ = 0;
  std::size_t size_ = 0;
};

}  // namespace vantage::runtime
