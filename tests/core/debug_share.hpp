// The share of a randomized test's seeds that a build runs: all of them in an optimised build, a third in
// Debug (+ ASan) builds, without NDEBUG, which then expect a third of the counts too.
#pragma once

namespace ef::testing {

#ifdef NDEBUG
inline constexpr int kShare = 1;
#else
inline constexpr int kShare = 3;
#endif

}  // namespace ef::testing
