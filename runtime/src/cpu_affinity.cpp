#include "vantage/runtime/cpu_affinity.hpp"

#include <sched.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

namespace vantage::runtime {

int cpu_count() {
  const long n = sysconf(_SC_NPROCESSORS_CONF);
  return n > 0 ? static_cast<int>(n) : 1;
}

std::string pin_thread_to_cpu(pthread_t thread, int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return std::strerror(EINVAL);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int rc = pthread_setaffinity_np(thread, sizeof set, &set);
  return rc == 0 ? std::string() : std::string(std::strerror(rc));
}

ScopedCpuPin::ScopedCpuPin(int cpu, const std::string& what) {
  if (cpu < 0) return;
  const int rc = pthread_getaffinity_np(pthread_self(), sizeof previous_, &previous_);
  std::string reason = rc == 0 ? pin_thread_to_cpu(pthread_self(), cpu) : std::strerror(rc);
  if (!reason.empty()) {
    throw std::runtime_error(what + ": cannot run on CPU " + std::to_string(cpu) + ": " + reason +
                             " (this machine has CPUs 0 .. " + std::to_string(cpu_count() - 1) +
                             ")");
  }
  pinned_ = true;
}

ScopedCpuPin::~ScopedCpuPin() {
  if (!pinned_) return;
  pthread_setaffinity_np(pthread_self(), sizeof previous_, &previous_);
}

}  // namespace vantage::runtime
