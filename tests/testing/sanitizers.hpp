// VANTAGE_SANITIZED: 1 in a build with AddressSanitizer or ThreadSanitizer (GCC defines
// __SANITIZE_*__; clang, the asan and fuzz presets' compiler, answers __has_feature), else 0.
// Tests that interpose malloc or time tight loops check it.
#pragma once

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
