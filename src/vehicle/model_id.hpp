// One number per distinct set of model parameters: equal parameters (bit for bit, name included) get the
// same id, different ones different ids, for the life of the process. The batched step
// (quadcopter_batch.cpp) keeps a group's constants in its vector lanes while the group's ids stay the same,
// instead of gathering them again at every step.
#pragma once

#include <cstdint>

#include "vehicle/quadcopter_params.hpp"

namespace ef::vehicle {

// Thread-safe; looked up once per Quadcopter built (not on the stepping path).
std::uint32_t model_id(const QuadcopterParams& params);

}  // namespace ef::vehicle
