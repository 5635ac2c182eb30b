#include "vantage/runtime/cpu_affinity.hpp"

#include <gtest/gtest.h>
#include <sched.h>

#include <stdexcept>
#include <string>
#include <thread>

namespace vantage::runtime {
namespace {

// The calling thread's CPUs as a set.
cpu_set_t current_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
  return set;
}

bool only_cpu(const cpu_set_t& set, int cpu) {
  return CPU_COUNT(&set) == 1 && CPU_ISSET(cpu, &set);
}

TEST(CpuAffinity, ScopedPinPinsTheCallerAndThreadsItStartsThenRestores) {
  const cpu_set_t before = current_cpus();
  const int cpu = cpu_count() - 1;
  {
    const ScopedCpuPin pin(cpu, "test");
    EXPECT_TRUE(only_cpu(current_cpus(), cpu));
    bool child_pinned = false;
    std::thread child([&] { child_pinned = only_cpu(current_cpus(), cpu); });
    child.join();
    EXPECT_TRUE(child_pinned) << "a thread started while pinned inherits the CPU";
  }
  const cpu_set_t after = current_cpus();
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
}

TEST(CpuAffinity, NegativeCpuLeavesAffinityAlone) {
  const cpu_set_t before = current_cpus();
  { const ScopedCpuPin pin(-1, "test"); }
  const cpu_set_t after = current_cpus();
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
}

TEST(CpuAffinity, MissingCpuIsAOneLineErrorNamingIt) {
  const cpu_set_t before = current_cpus();
  try {
    const ScopedCpuPin pin(cpu_count() + 3, "telemetry.cpu");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("telemetry.cpu: cannot run on CPU " + std::to_string(cpu_count() + 3), 0),
              0u)
        << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  const cpu_set_t after = current_cpus();
  EXPECT_TRUE(CPU_EQUAL(&before, &after));
  EXPECT_FALSE(pin_thread_to_cpu(pthread_self(), -2).empty());
  EXPECT_TRUE(pin_thread_to_cpu(pthread_self(), 0).empty());
  EXPECT_TRUE(only_cpu(current_cpus(), 0));
  pthread_setaffinity_np(pthread_self(), sizeof before, &before);
}

}  // namespace
}  // namespace vantage::runtime
