#include "vantage/runtime/stop_signal.hpp"

#include <atomic>
#include <csignal>

namespace vantage::runtime {
namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "signal flag must be lock-free");

extern "C" void vantage_stop_signal_handler(int signal_number) {
  g_stop_signal.store(signal_number, std::memory_order_relaxed);
}

}  // namespace

void install_stop_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = vantage_stop_signal_handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A write past RLIMIT_FSIZE then fails with EFBIG, which the writers report, instead of the
  // signal killing the process with its results unwritten.
  std::signal(SIGXFSZ, SIG_IGN);
}

void uninstall_stop_signal_handlers() {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGXFSZ, SIG_DFL);
}

int stop_signal_received() noexcept {
  return g_stop_signal.load(std::memory_order_relaxed);
}

void clear_stop_signal() noexcept {
  g_stop_signal.store(0, std::memory_order_relaxed);
}

}  // namespace vantage::runtime
