#include "vantage/runtime/graph.hpp"

#include <cxxabi.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace vantage::runtime {

std::string demangled_type_name(const std::type_info& type) {
  int status = 0;
  char* name = abi::__cxa_demangle(type.name(), nullptr, nullptr, &status);
  if (status != 0 || name == nullptr) return type.name();
  std::string result(name);
  std::free(name);
  return result;
}

const char* to_string(OverflowPolicy policy) {
  return policy == OverflowPolicy::kReject ? "reject" : "drop_oldest";
}

OverflowPolicy parse_overflow_policy(const std::string& text) {
  if (text == "reject") return OverflowPolicy::kReject;
  if (text == "drop_oldest") return OverflowPolicy::kDropOldest;
  throw std::invalid_argument("unknown overflow policy '" + text +
                              "' (expected reject or drop_oldest)");
}

std::string PortBase::qualified_name() const {
  return owner_->name() + "." + name_;
}

InputPortBase* Component::find_input(const std::string& port_name) const {
  for (const auto& port : inputs_) {
    if (port->name() == port_name) return port.get();
  }
  return nullptr;
}

OutputPortBase* Component::find_output(const std::string& port_name) const {
  for (const auto& port : outputs_) {
    if (port->name() == port_name) return port.get();
  }
  return nullptr;
}

bool Component::any_input_has_data() const noexcept {
  for (const auto& port : inputs_) {
    if (port->has_data()) return true;
  }
  return false;
}

std::uint64_t Component::input_drops() const noexcept {
  std::uint64_t total = 0;
  for (const auto& port : inputs_) total += port->dropped();
  return total;
}

void Component::check_port_name(const std::string& port_name) const {
  if (port_name.empty() || port_name.find('.') != std::string::npos) {
    throw std::invalid_argument("invalid port name '" + port_name +
                                "' (must be non-empty without '.')");
  }
  if (find_input(port_name) != nullptr || find_output(port_name) != nullptr) {
    throw std::invalid_argument("duplicate port name '" + port_name + "'");
  }
}

void validate(const ScheduleConfig& schedule, const std::string& component) {
  if (!std::isfinite(schedule.period_s) || schedule.period_s < 0.0) {
    throw std::invalid_argument(component + ": period_s must be finite and >= 0, got " +
                                std::to_string(schedule.period_s));
  }
  if (!std::isfinite(schedule.modeled_duration_s)) {
    throw std::invalid_argument(component + ": modeled_duration_s must be finite");
  }
  if (schedule.fifo_priority < 0 || schedule.fifo_priority > 99) {
    throw std::invalid_argument(component + ": fifo_priority must be in [0, 99], got " +
                                std::to_string(schedule.fifo_priority));
  }
  if (schedule.cpu < -1) {
    throw std::invalid_argument(component + ": cpu must be >= -1, got " +
                                std::to_string(schedule.cpu));
  }
  if (!std::isfinite(schedule.deadline_s) || schedule.deadline_s < 0.0) {
    throw std::invalid_argument(component + ": deadline_s must be finite and >= 0, got " +
                                std::to_string(schedule.deadline_s));
  }
  if (!std::isfinite(schedule.stall_timeout_s) || schedule.stall_timeout_s < 0.0) {
    throw std::invalid_argument(component + ": stall_timeout_s must be finite and >= 0, got " +
                                std::to_string(schedule.stall_timeout_s));
  }
}

Component* Graph::find(std::string_view name) const {
  for (const auto& component : components_) {
    if (component->name() == name) return component.get();
  }
  return nullptr;
}

void GraphBuilder::add_component(std::string name, std::unique_ptr<Component> component,
                                 const ScheduleConfig& schedule) {
  if (!component) throw std::invalid_argument("add: null component '" + name + "'");
  if (name.empty() || name.find('.') != std::string::npos) {
    throw std::invalid_argument("invalid component name '" + name +
                                "' (must be non-empty without '.')");
  }
  if (graph_.find(name) != nullptr) {
    throw std::invalid_argument("duplicate component name '" + name + "'");
  }
  validate(schedule, name);
  component->name_ = std::move(name);
  graph_.components_.push_back(std::move(component));
  graph_.schedules_.push_back(schedule);
}

namespace {

struct PortRef {
  Component* component;
  std::string port;
};

PortRef resolve(const Graph& graph, std::string_view qualified) {
  const std::size_t dot = qualified.rfind('.');
  if (dot == std::string_view::npos || dot == 0 || dot + 1 == qualified.size()) {
    throw std::invalid_argument("port '" + std::string(qualified) +
                                "' must be written component.port");
  }
  Component* component = graph.find(qualified.substr(0, dot));
  if (component == nullptr) {
    throw std::invalid_argument("no component '" + std::string(qualified.substr(0, dot)) +
                                "' for port '" + std::string(qualified) + "'");
  }
  return {component, std::string(qualified.substr(dot + 1))};
}

}  // namespace

void GraphBuilder::connect(std::string_view from, std::string_view to,
                           const ConnectionOptions& options) {
  const std::string link = std::string(from) + " -> " + std::string(to);
  const PortRef source = resolve(graph_, from);
  const PortRef sink = resolve(graph_, to);
  OutputPortBase* output = source.component->find_output(source.port);
  if (output == nullptr) {
    const bool is_input = source.component->find_input(source.port) != nullptr;
    throw std::invalid_argument("connect " + link + ": " + std::string(from) +
                                (is_input ? " is an input, not an output" : " is not a port"));
  }
  InputPortBase* input = sink.component->find_input(sink.port);
  if (input == nullptr) {
    const bool is_output = sink.component->find_output(sink.port) != nullptr;
    throw std::invalid_argument("connect " + link + ": " + std::string(to) +
                                (is_output ? " is an output, not an input" : " is not a port"));
  }
  if (output->type() != input->type()) {
    throw std::invalid_argument("connect " + link + ": type mismatch, " + std::string(from) +
                                " carries " + output->type_name() + " but " + std::string(to) +
                                " expects " + input->type_name());
  }
  if (input->producer_ != nullptr) {
    throw std::invalid_argument("connect " + link + ": " + std::string(to) +
                                " already has producer " + input->producer_->qualified_name() +
                                " (an input takes one producer)");
  }
  if (input->kind() == PortKind::kQueue &&
      (options.capacity < 1 || options.capacity > SpscRing<int>::kMaxCapacity)) {
    throw std::invalid_argument("connect " + link + ": capacity must be in [1, 2^30], got " +
                                std::to_string(options.capacity));
  }
  input->create_channel(options);
  input->producer_ = output;
  output->add_sink(*input);
}

Graph GraphBuilder::build() {
  for (const auto& component : graph_.components_) {
    for (const auto& input : component->inputs()) {
      if (input->need() == InputNeed::kRequired && !input->connected()) {
        throw std::invalid_argument("required input " + input->qualified_name() +
                                    " is not connected");
      }
    }
  }
  Graph graph = std::move(graph_);
  graph_ = Graph{};
  return graph;
}

}  // namespace vantage::runtime
