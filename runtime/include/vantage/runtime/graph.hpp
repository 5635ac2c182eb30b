#pragma once
// GraphBuilder wires components into a Graph that an executor runs.
//
//   GraphBuilder b;
//   auto& cam = b.add<CameraSim>("camera", ScheduleConfig{.period_s = 1.0 / 30}, camera_config);
//   b.add<Mapper>("mapping", ScheduleConfig{.modeled_duration_s = 0.02}, mapping_config);
//   b.connect("camera.frames", "mapping.frames", {.capacity = 4,
//                                                 .policy = OverflowPolicy::kDropOldest});
//   Graph graph = b.build();
//
// Every configuration error throws std::invalid_argument with a one-line message naming the
// ports ("component.port"): unknown component or port, output/input direction, type mismatch, a
// second producer on one input, a required input left unconnected (at build()).
// Not thread-safe; build on one thread before running.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "vantage/runtime/component.hpp"

namespace vantage::runtime {

// How an executor activates a component. Plain config; units in the names.
struct ScheduleConfig {
  // > 0: periodic, activations at k * period_s after the start. 0: data-driven, stepped again at
  // once while step() returns true, then when an input receives data. Every component is stepped
  // once at the start.
  double period_s = 0.0;
  // SteppedExecutor: virtual duration of each step in seconds (a Context::report_duration_s()
  // overrides it per step). Negative: the measured wall time is used (not deterministic).
  double modeled_duration_s = -1.0;
  // ThreadedExecutor: SCHED_FIFO priority 1..99 for the component's thread; 0 keeps the default.
  int fifo_priority = 0;
  // ThreadedExecutor: CPU to pin the component's thread to; -1 leaves affinity alone.
  int cpu = -1;
  // ThreadedExecutor: a step that takes longer than this (s, wall clock) counts as a deadline
  // miss (ComponentStats::deadline_misses); 0: no deadline.
  double deadline_s = 0.0;
  // ThreadedExecutor: a step still running after this long (s, wall clock) ends the run as
  // failed, naming the component ("stalled"); the run returns once that step does. 0: none.
  double stall_timeout_s = 0.0;
  // ThreadedExecutor, periodic components: this many overruns in a row end the run as failed,
  // naming the component. 0: none (overruns are only counted).
  std::uint32_t max_consecutive_overruns = 0;
};

// Throws std::invalid_argument naming `component` if a field is out of range.
void validate(const ScheduleConfig& schedule, const std::string& component);

// The wired components, in the order they were added (the executors' fixed order).
class Graph {
 public:
  Graph() = default;
  Graph(Graph&&) noexcept = default;
  Graph& operator=(Graph&&) noexcept = default;

  std::size_t size() const noexcept { return components_.size(); }
  Component& component(std::size_t index) const { return *components_.at(index); }
  const ScheduleConfig& schedule(std::size_t index) const { return schedules_.at(index); }
  // nullptr if no component has that name.
  Component* find(std::string_view name) const;
  // The component called `name` as C; throws std::invalid_argument if absent or not a C.
  template <class C>
  C& get(std::string_view name) const {
    C* typed = dynamic_cast<C*>(find(name));
    if (typed == nullptr) {
      throw std::invalid_argument("graph has no component '" + std::string(name) +
                                  "' of the requested type");
    }
    return *typed;
  }

 private:
  friend class GraphBuilder;
  std::vector<std::unique_ptr<Component>> components_;
  std::vector<ScheduleConfig> schedules_;
};

class GraphBuilder {
 public:
  // Constructs C(args...) under `name` (non-empty, no '.', unique) and returns it.
  template <class C, class... Args>
  C& add(std::string name, const ScheduleConfig& schedule, Args&&... args) {
    static_assert(std::is_base_of_v<Component, C>, "add<C>: C must derive from Component");
    return add_owned(std::move(name), std::make_unique<C>(std::forward<Args>(args)...), schedule);
  }
  // Adds an already constructed component (non-null).
  template <class C>
  C& add_owned(std::string name, std::unique_ptr<C> component,
               const ScheduleConfig& schedule = {}) {
    if (!component) throw std::invalid_argument("add_owned: null component '" + name + "'");
    C& ref = *component;
    add_component(std::move(name), std::unique_ptr<Component>(std::move(component)), schedule);
    return ref;
  }

  // Wires output `from` ("component.port") to input `to`. Options apply to queue inputs.
  void connect(std::string_view from, std::string_view to, const ConnectionOptions& options = {});

  // Checks that every required input is connected and hands over the graph; the builder is
  // empty afterwards.
  Graph build();

 private:
  void add_component(std::string name, std::unique_ptr<Component> component,
                     const ScheduleConfig& schedule);
  Graph graph_;
};

}  // namespace vantage::runtime
