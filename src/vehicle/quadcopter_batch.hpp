// Many quadcopters stepped at once: the RK4 step of Quadcopter::step for four vehicles in the four lanes
// of a vector register (AVX2 where the processor has it, else SSE2 pairs), the states gathered into
// structure-of-arrays form for the step and written back after it. Every lane does exactly the
// operations of the scalar model in the same order, so each vehicle ends where Quadcopter::step would
// have put it, to the last bit (tested against it). No allocation.
#pragma once

#include <cstddef>

#include "vehicle/quadcopter.hpp"

namespace ef::vehicle {

// Steps quads[k] with commands[k] by dt, for k < n: as quads[k]->step(commands[k], dt) for each, in any
// order. Vehicles the lanes do not model (a rotor fault, no motor lag) take the scalar step.
void step_quadcopters(Quadcopter* const* quads, const RotorVector* const* commands, std::size_t n, double dt);

}  // namespace ef::vehicle
