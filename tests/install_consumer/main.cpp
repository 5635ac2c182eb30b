// Pushes through an installed vantage::runtime SpscRing and checks what comes out.
#include <cstdio>

#include "vantage/runtime/spsc_ring.hpp"
#include "vantage/runtime/timing.hpp"

int main() {
  vantage::runtime::SpscRing<int> ring(4, vantage::runtime::OverflowPolicy::kDropOldest);
  for (int i = 0; i < 10; ++i) (void)ring.try_push(i);
  int sum = 0;
  int value = 0;
  while (ring.try_pop(value)) sum += value;  // 6 + 7 + 8 + 9
  const double limit = vantage::runtime::plan_length_limit(0.5, 0.25, 1.0);
  if (sum != 30 || ring.dropped() != 6 || limit != 2.0) {
    std::printf("install consumer: unexpected results sum=%d dropped=%llu limit=%g\n", sum,
                static_cast<unsigned long long>(ring.dropped()), limit);
    return 1;
  }
  std::printf("install consumer: vantage::runtime works (sum %d, dropped %llu)\n", sum,
              static_cast<unsigned long long>(ring.dropped()));
  return 0;
}
