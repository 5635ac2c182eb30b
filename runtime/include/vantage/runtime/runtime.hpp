#pragma once
// Everything in vantage::runtime.
#include "vantage/runtime/component.hpp"
#include "vantage/runtime/context.hpp"
#include "vantage/runtime/graph.hpp"
#include "vantage/runtime/latest_slot.hpp"
#include "vantage/runtime/plan_queue.hpp"
#include "vantage/runtime/run_result.hpp"
#include "vantage/runtime/spsc_ring.hpp"
#include "vantage/runtime/stepped_executor.hpp"
#include "vantage/runtime/stop_signal.hpp"
#include "vantage/runtime/threaded_executor.hpp"
#include "vantage/runtime/timing.hpp"
