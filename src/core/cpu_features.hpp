// What the processor offers beyond the x86-64 baseline, asked once: the kernels that have an AVX2 build
// (coverage/travel_run.cpp, vehicle/quadcopter_batch.cpp) pick it by this, and give the same bits either way.
#pragma once

namespace ef {

inline bool has_avx2() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
#else
  return false;
#endif
}

}  // namespace ef
