// VANTAGE_SANITIZED: 1 in a build with AddressSanitizer or ThreadSanitizer (GCC defines
// __SANITIZE_*__; clang, the asan and fuzz presets' compiler, answers __has_feature), else 0.
// Tests that interpose malloc or time tight loops check it; kSanitizerSlowdown scales the tests
// whose simulated robot runs against the wall clock.
#pragma once

#include <string>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define VANTAGE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define VANTAGE_SANITIZED 1
#endif
#endif
#ifndef VANTAGE_SANITIZED
#define VANTAGE_SANITIZED 0
#endif

namespace vantage::testing {

// How many times longer the same work takes in a sanitized build (the reduced stepped closed
// loops: 55 s under ASan against 7 s in release). A test whose simulated robot runs against the
// wall clock slows the robot's world by it and waits as many times longer, so that the
// controller sees the world at the pace it does in release.
inline constexpr double kSanitizerSlowdown = VANTAGE_SANITIZED ? 8.0 : 1.0;

// The controller's `--set` value for its stale timeout, which counts wall-clock seconds: where a
// test slows the world by kSanitizerSlowdown, frames come that many times further apart, so the
// timeout (the configs' 0.5 s) stretches with it.
inline std::string stretched_stale_timeout_set() {
  return "robot_io.stale_timeout_s=" + std::to_string(0.5 * kSanitizerSlowdown);
}

}  // namespace vantage::testing
