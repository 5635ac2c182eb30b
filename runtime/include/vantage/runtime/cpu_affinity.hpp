// Pinning threads to one CPU. Used by the ThreadedExecutor (a component's `cpu`), by the telemetry
// hub (`telemetry.cpu`: its thread and the threads DDS starts) and by `vantage telemetry --cpu`.
//
// Why telemetry pins: on a VM (this project's CI machines are 2-vCPU Firecracker guests), a UDP
// packet on loopback that wakes a thread blocked on another, idle vCPU can take ~3 ms to be
// delivered; within one CPU it takes ~0.1 ms (docs/telemetry.md, "Latency"). Keeping the DDS
// sender and receiver on one housekeeping CPU removes that tail.
//
// Thread safety: each function affects only the thread it names.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <string>

namespace vantage::runtime {

// Number of CPUs the OS could schedule on (>= 1).
int cpu_count();

// Pins `thread` to CPU `cpu` (>= 0). Returns "" on success, else the OS's reason (e.g.
// "Invalid argument" for a CPU this machine does not have).
std::string pin_thread_to_cpu(pthread_t thread, int cpu);

// Pins the calling thread to `cpu` while alive and restores the previous CPU set on destruction;
// cpu < 0 does nothing. Threads created meanwhile inherit the pinning (what the telemetry hub
// relies on for DDS's threads). Throws std::runtime_error "<what>: cannot run on CPU N: <reason>".
class ScopedCpuPin {
 public:
  ScopedCpuPin(int cpu, const std::string& what);
  ~ScopedCpuPin();
  ScopedCpuPin(const ScopedCpuPin&) = delete;
  ScopedCpuPin& operator=(const ScopedCpuPin&) = delete;

 private:
  bool pinned_ = false;
  cpu_set_t previous_;  // the caller's CPU set
};

}  // namespace vantage::runtime
