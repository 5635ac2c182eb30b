#pragma once
// Components and their typed ports.
//
// A component is built from a plain config struct, declares its ports in its constructor and does
// one unit of work per step(Context&), returning whether it did any. It must not block, sleep or
// take a lock in step(); a component that has to wait returns false and is stepped again.
//
//   struct Doubler final : Component {
//     explicit Doubler(const DoublerConfig& c) : config(c) {}
//     bool step(Context&) override {
//       int x;
//       if (!in.try_pop(x)) return false;
//       (void)out.try_push(2 * x);
//       return true;
//     }
//     DoublerConfig config;
//     InputPort<int>& in = add_input<int>("in", kRequired);          // queue input
//     InputPort<Pose>& pose = add_latest_input<Pose>("pose", kOptional);  // latest-value input
//     OutputPort<int>& out = add_output<int>("out");
//   };
//
// Ports are wired by GraphBuilder::connect("a.out", "b.in", {capacity, policy}). Queue inputs get
// their own SpscRing (one producer, one consumer); latest inputs their own LatestSlot, so one
// output may fan out to many latest inputs (and to several queue inputs, one ring each).
//
// Thread safety: an InputPort is used only by its component's thread, an OutputPort only by its
// component's thread; the channel between them is the SPSC structure. has_data() may be called
// from any thread.
#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

#include "vantage/runtime/context.hpp"
#include "vantage/runtime/latest_slot.hpp"
#include "vantage/runtime/spsc_ring.hpp"

namespace vantage::runtime {

class Component;
class GraphBuilder;

enum class PortKind : std::uint8_t {
  kQueue,   // SpscRing with the connection's capacity and overflow policy
  kLatest,  // LatestSlot: only the newest value is kept
};
enum class InputNeed : std::uint8_t { kRequired, kOptional };
inline constexpr InputNeed kRequired = InputNeed::kRequired;
inline constexpr InputNeed kOptional = InputNeed::kOptional;

// Per-connection options; capacity and policy apply to queue inputs only.
struct ConnectionOptions {
  std::size_t capacity = 16;  // items
  OverflowPolicy policy = OverflowPolicy::kReject;
};

// Human-readable name of a type (demangled).
std::string demangled_type_name(const std::type_info& type);

// A counter that producers bump whenever they deliver into one of a component's inputs; the
// executors wait on it (std::atomic wait/notify) to wake data-driven components.
// Thread safety: all functions may be called from any thread.
class WakeSignal {
 public:
  void notify() noexcept {
    counter_.fetch_add(1, std::memory_order_release);
    counter_.notify_one();
  }
  std::uint32_t value() const noexcept { return counter_.load(std::memory_order_acquire); }
  // Blocks until value() != seen (may also return spuriously early; re-check).
  void wait(std::uint32_t seen) const noexcept { counter_.wait(seen, std::memory_order_acquire); }

 private:
  std::atomic<std::uint32_t> counter_{0};
};

class PortBase {
 public:
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;
  virtual ~PortBase() = default;

  const std::string& name() const noexcept { return name_; }
  // "component.port".
  std::string qualified_name() const;
  Component& owner() const noexcept { return *owner_; }
  std::type_index type() const noexcept { return type_; }
  std::string type_name() const { return demangled_type_name(*type_info_); }

 protected:
  PortBase(Component& owner, std::string name, const std::type_info& type)
      : owner_(&owner), name_(std::move(name)), type_(type), type_info_(&type) {}

 private:
  Component* owner_;
  std::string name_;
  std::type_index type_;
  const std::type_info* type_info_;
};

class OutputPortBase;

class InputPortBase : public PortBase {
 public:
  PortKind kind() const noexcept { return kind_; }
  InputNeed need() const noexcept { return need_; }
  bool connected() const noexcept { return producer_ != nullptr; }
  // The output feeding this input, or nullptr.
  const OutputPortBase* producer() const noexcept { return producer_; }
  // Queue: at least one item queued. Latest: a value not read yet. Any thread.
  virtual bool has_data() const noexcept = 0;
  // Items dropped on the way in (reject: refused pushes; drop_oldest: overwritten items).
  virtual std::uint64_t dropped() const noexcept = 0;

 protected:
  InputPortBase(Component& owner, std::string name, const std::type_info& type, PortKind kind,
                InputNeed need)
      : PortBase(owner, std::move(name), type), kind_(kind), need_(need) {}

 private:
  friend class GraphBuilder;
  virtual void create_channel(const ConnectionOptions& options) = 0;

  PortKind kind_;
  InputNeed need_;
  const OutputPortBase* producer_ = nullptr;
};

class OutputPortBase : public PortBase {
 public:
  // Number of inputs this output feeds.
  virtual std::size_t sink_count() const noexcept = 0;

 protected:
  using PortBase::PortBase;

 private:
  friend class GraphBuilder;
  friend class SteppedExecutor;
  virtual void add_sink(InputPortBase& input) = 0;
  // Staged mode (SteppedExecutor): pushes are held until flush_staged() delivers them, so that
  // outputs become visible at the end of the step.
  virtual void set_staged(bool staged) = 0;
  virtual void flush_staged() = 0;
};

template <class T>
class OutputPort;

template <class T>
class InputPort final : public InputPortBase {
 public:
  InputPort(Component& owner, std::string name, PortKind kind, InputNeed need)
      : InputPortBase(owner, std::move(name), typeid(T), kind, need) {}

  // Queue input: moves the oldest item into out. Latest input: copies the newest value into out
  // if it is new since the last read. False when there is nothing (new); always false when
  // unconnected. Never blocks or allocates (beyond T's assignment).
  [[nodiscard]] bool try_pop(T& out) {
    if (ring_) {
      if (!ring_->try_pop(out)) return false;
      // Wake a producer whose push was refused. Pairs with the exchange in OutputPort::deliver:
      // whichever exchange comes second sees the other side's state (acq_rel RMWs on one flag).
      if (producer_blocked_.exchange(false, std::memory_order_acq_rel)) notify_producer();
      return true;
    }
    if (slot_ && slot_->update()) {
      out = slot_->value();
      return true;
    }
    return false;
  }

  // Latest input: the newest value (nullptr before the first) and whether it is new since the
  // previous read()/try_pop(). Queue input: throws std::logic_error (a programming error).
  LatestView<T> read() {
    if (kind() != PortKind::kLatest) {
      throw std::logic_error("read() called on queue input " + qualified_name() +
                             "; use try_pop()");
    }
    if (!slot_) return {};
    return slot_->read();
  }

  bool has_data() const noexcept override {
    if (ring_) return !ring_->empty_approx();
    return slot_ != nullptr && slot_->has_new();
  }
  std::uint64_t dropped() const noexcept override { return ring_ ? ring_->dropped() : 0; }
  // Queue input: items waiting (a snapshot); latest: 1 if has_data().
  std::size_t queued() const noexcept {
    if (ring_) return ring_->size_approx();
    return has_data() ? 1 : 0;
  }
  // Queue input: capacity of the connection's ring (0 for latest or unconnected).
  std::size_t capacity() const noexcept { return ring_ ? ring_->capacity() : 0; }

 private:
  friend class OutputPort<T>;

  void create_channel(const ConnectionOptions& options) override {
    if (kind() == PortKind::kQueue) {
      ring_ = std::make_unique<SpscRing<T>>(options.capacity, options.policy);
    } else {
      slot_ = std::make_unique<LatestSlot<T>>();
    }
  }

  void notify_producer() noexcept;

  std::unique_ptr<SpscRing<T>> ring_;
  std::unique_ptr<LatestSlot<T>> slot_;
  // Set by the producer when a reject-policy push was refused; the consumer's next pop clears it
  // and wakes the producer's component (so a data-driven producer need not poll a full queue).
  std::atomic<bool> producer_blocked_{false};
};

template <class T>
class OutputPort final : public OutputPortBase {
 public:
  OutputPort(Component& owner, std::string name)
      : OutputPortBase(owner, std::move(name), typeid(T)) {}

  // Delivers value to every connected input: queue inputs get it pushed (by their connection's
  // policy), latest inputs get it written; each consumer is woken. Returns false if some
  // reject-policy queue was full (that input counts the drop); true otherwise, including when
  // nothing is connected. Under the SteppedExecutor the value is held until the step ends.
  bool try_push(const T& value) {
    if (staged_) return stage(T(value));
    bool all = true;
    for (InputPort<T>* sink : sinks_) all &= deliver(*sink, value);
    return all;
  }
  bool try_push(T&& value) {
    if (staged_) return stage(std::move(value));
    bool all = true;
    const std::size_t n = sinks_.size();
    for (std::size_t i = 0; i + 1 < n; ++i) all &= deliver(*sinks_[i], value);
    if (n > 0) all &= deliver(*sinks_[n - 1], std::move(value));
    return all;
  }

  std::size_t sink_count() const noexcept override { return sinks_.size(); }

 private:
  template <class V>
  static bool deliver(InputPort<T>& sink, V&& value);

  // Predicts each push now (a ring only gains room until the flush, as only this port pushes
  // into it), so the component gets the same answer it would get from an immediate push.
  bool stage(T&& value) {
    Staged staged{std::move(value), {}};
    bool all = true;
    for (InputPort<T>* sink : sinks_) {
      SpscRing<T>* ring = sink->ring_.get();
      if (ring != nullptr && ring->policy() == OverflowPolicy::kReject &&
          ring->size_approx() + pending_for(sink) >= ring->capacity()) {
        ring->note_rejected();
        sink->producer_blocked_.store(true, std::memory_order_relaxed);
        all = false;
        continue;
      }
      staged.accepted.push_back(sink);
    }
    if (!staged.accepted.empty()) staged_items_.push_back(std::move(staged));
    return all;
  }

  struct Staged {
    T value;
    std::vector<InputPort<T>*> accepted;
    bool accepted_by(const InputPort<T>* sink) const {
      for (const InputPort<T>* a : accepted) {
        if (a == sink) return true;
      }
      return false;
    }
  };

  std::size_t pending_for(const InputPort<T>* sink) const {
    std::size_t pending = 0;
    for (const Staged& s : staged_items_) pending += s.accepted_by(sink) ? 1 : 0;
    return pending;
  }

  void add_sink(InputPortBase& input) override {
    sinks_.push_back(static_cast<InputPort<T>*>(&input));
  }
  void set_staged(bool staged) override { staged_ = staged; }
  void flush_staged() override {
    for (Staged& s : staged_items_) {
      const std::size_t n = s.accepted.size();
      for (std::size_t i = 0; i + 1 < n; ++i) (void)deliver(*s.accepted[i], s.value);
      if (n > 0) (void)deliver(*s.accepted[n - 1], std::move(s.value));
    }
    staged_items_.clear();
  }

  std::vector<InputPort<T>*> sinks_;
  bool staged_ = false;
  std::vector<Staged> staged_items_;
};

// Base class of every component. Not copyable or movable (ports refer to it).
class Component {
 public:
  Component() = default;
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;
  virtual ~Component() = default;

  // One unit of work; returns whether any was done. Must not block. Exceptions stop the run
  // (RunStatus::kFailed, the error names this component).
  virtual bool step(Context& context) = 0;
  // Called exactly once when a run ends, however it ends (after the last step, on the run()
  // caller's thread). Exceptions are reported like step() failures.
  virtual void shutdown() {}

  // The name given in GraphBuilder::add (empty before).
  const std::string& name() const noexcept { return name_; }
  const std::vector<std::unique_ptr<InputPortBase>>& inputs() const noexcept { return inputs_; }
  const std::vector<std::unique_ptr<OutputPortBase>>& outputs() const noexcept { return outputs_; }
  InputPortBase* find_input(const std::string& port_name) const;
  OutputPortBase* find_output(const std::string& port_name) const;
  // Whether any connected input has data (any thread).
  bool any_input_has_data() const noexcept;
  // Sum of dropped() over the inputs.
  std::uint64_t input_drops() const noexcept;
  WakeSignal& wake_signal() noexcept { return wake_; }

 protected:
  // Declare ports in the constructor (member initializers work: the base is built first).
  // Throws std::invalid_argument on an empty, dotted or duplicate port name.
  template <class T>
  InputPort<T>& add_input(std::string port_name, InputNeed need = kRequired) {
    return add_input_of_kind<T>(std::move(port_name), PortKind::kQueue, need);
  }
  template <class T>
  InputPort<T>& add_latest_input(std::string port_name, InputNeed need = kRequired) {
    return add_input_of_kind<T>(std::move(port_name), PortKind::kLatest, need);
  }
  template <class T>
  OutputPort<T>& add_output(std::string port_name) {
    check_port_name(port_name);
    auto port = std::make_unique<OutputPort<T>>(*this, std::move(port_name));
    OutputPort<T>& ref = *port;
    outputs_.push_back(std::move(port));
    return ref;
  }

 private:
  friend class GraphBuilder;

  template <class T>
  InputPort<T>& add_input_of_kind(std::string port_name, PortKind kind, InputNeed need) {
    check_port_name(port_name);
    auto port = std::make_unique<InputPort<T>>(*this, std::move(port_name), kind, need);
    InputPort<T>& ref = *port;
    inputs_.push_back(std::move(port));
    return ref;
  }
  void check_port_name(const std::string& port_name) const;

  std::string name_;
  std::vector<std::unique_ptr<InputPortBase>> inputs_;
  std::vector<std::unique_ptr<OutputPortBase>> outputs_;
  WakeSignal wake_;
};

template <class T>
template <class V>
bool OutputPort<T>::deliver(InputPort<T>& sink, V&& value) {
  bool accepted = true;
  if (sink.ring_) {
    accepted = sink.ring_->try_emplace_uncounted(std::forward<V>(value));
    if (!accepted && sink.ring_->policy() == OverflowPolicy::kReject) {
      // Announce the refusal, then look again: if the consumer's last flag exchange came first,
      // ours synchronizes with it and the retry sees the room its pop made; otherwise the
      // consumer's next pop sees the flag and wakes this component.
      (void)sink.producer_blocked_.exchange(true, std::memory_order_acq_rel);
      accepted = sink.ring_->try_emplace_uncounted(std::forward<V>(value));
      if (!accepted) sink.ring_->note_rejected();
    }
  } else if (sink.slot_) {
    sink.slot_->write(std::forward<V>(value));
  }
  if (accepted) sink.owner().wake_signal().notify();
  return accepted;
}

template <class T>
void InputPort<T>::notify_producer() noexcept {
  if (const OutputPortBase* p = producer()) p->owner().wake_signal().notify();
}

}  // namespace vantage::runtime
