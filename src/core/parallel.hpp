// The process's one pool of threads, for work that its caller cuts into parts: the coverage kernel's
// tiles, the fleet's vehicles. The caller decides what each part computes, so a result never depends on
// how many threads ran the parts, or in which order (docs/mission.md, "Threads").
#pragma once

#include <type_traits>

namespace ef {

// Every hardware thread of this machine (at least 1): what a threads option of 0 means.
int hardware_threads();

// `requested` threads, or every hardware thread for 0 (a threads option's meaning; >= 1).
inline int resolve_threads(int requested) { return requested > 0 ? requested : hardware_threads(); }

// Calls part(0), ..., part(parts - 1), each once, and returns when all have returned: on the pool's
// threads, the calling thread among them. Parts may run at the same time or one after another, so none
// may wait for another. parts <= 1 runs part(0) on the calling thread alone. An exception from a part is
// rethrown here (the first one, once every part has returned).
void run_parts(int parts, void (*call)(void* context, int part), void* context);

template <class Part>
void run_parts(int parts, Part&& part) {
  using Body = std::remove_reference_t<Part>;
  run_parts(parts, [](void* context, int k) { (*static_cast<Body*>(context))(k); }, const_cast<void*>(static_cast<const void*>(&part)));
}

}  // namespace ef
