#pragma once
// SIGINT / SIGTERM → clean stop. install_stop_signal_handlers() makes both signals set a
// process-wide atomic flag (async-signal-safe) instead of killing the process; both executors
// check it and end the run with RunStatus::kInterrupted, running every component's shutdown().
// SIGXFSZ is ignored too, so that exceeding a file-size limit is a write error, not a kill.
//
// Thread safety: all functions may be called from any thread.
namespace vantage::runtime {

// Installs the handlers (idempotent; replaces previous SIGINT/SIGTERM handlers).
void install_stop_signal_handlers();
// Restores the default dispositions.
void uninstall_stop_signal_handlers();
// The signal number received since the last clear, or 0.
int stop_signal_received() noexcept;
void clear_stop_signal() noexcept;

}  // namespace vantage::runtime
