// Many mixers at once: Mixer::mix for four vehicles in the four lanes of a vector register (AVX2 where
// the processor has it, else SSE2 pairs), as the physics of quadcopter_batch.hpp. Every lane does the
// operations of Mixer::mix in the same order (Eigen's included: its products summed column by column, its
// max and min as std::max and std::min), so each output is the scalar one to the last bit (tested against
// it). The lanes keep a group's mixer constants while the group's models stay the same. No allocation.
#pragma once

#include <cstddef>

#include "vehicle/mixer.hpp"
#include "vehicle/quadcopter.hpp"
#include "vehicle/quadcopter_batch.hpp"

namespace ef::vehicle {

// out[k] = quads[k]->mixer().mix(wrenches[k]) for k < n, in any order. `lanes` must be available.
void mix_wrenches(const Quadcopter* const* quads, const Wrench* const* wrenches, MixerOutput* const* out,
                  std::size_t n, BatchLanes lanes = BatchLanes::automatic);

}  // namespace ef::vehicle
