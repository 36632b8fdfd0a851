// The pool behind run_parts (parallel.hpp): oneTBB's, one for the process, shared by every caller.
// oneTBB rather than OpenMP (docs/mission.md, "Threads"): on a machine whose cores other work also
// wants, a TBB part that no worker takes in time is run by the caller itself, where an OpenMP team
// waits for every one of its threads; and missions run side by side (sweep) share TBB's workers
// instead of each starting a team.
//
// Under ThreadSanitizer the parts run on threads started for the call instead: neither libtbb nor
// libgomp is built with it, so it cannot see their synchronisation and reports races that are not
// there. The parts' own code, the part that can be wrong, is then still checked on real threads.
#include "core/parallel.hpp"

#include <algorithm>
#include <exception>
#include <thread>
#include <vector>

#if defined(__SANITIZE_THREAD__)
#define EF_PARALLEL_STD_THREADS 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define EF_PARALLEL_STD_THREADS 1
#endif
#endif

#ifndef EF_PARALLEL_STD_THREADS
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#endif

namespace ef {

int hardware_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

void run_parts(int parts, void (*call)(void*, int), void* context) {
  if (parts <= 1) {
    call(context, 0);
    return;
  }
#ifdef EF_PARALLEL_STD_THREADS
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(parts));
  auto run = [&](int k) {
    try {
      call(context, k);
    } catch (...) {
      errors[static_cast<std::size_t>(k)] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(parts - 1));
  for (int k = 1; k < parts; ++k) threads.emplace_back(run, k);
  run(0);
  for (auto& t : threads) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
#else
  // One task per part (grain 1, never grouped), so that a part is the unit a thread takes. TBB rethrows
  // a part's exception once the others are cancelled or done.
  tbb::parallel_for(
      tbb::blocked_range<int>(0, parts, 1),
      [&](const tbb::blocked_range<int>& range) {
        for (int k = range.begin(); k != range.end(); ++k) call(context, k);
      },
      tbb::simple_partitioner());
#endif
}

}  // namespace ef
