// Many quadcopters stepped at once: the RK4 step of Quadcopter::step for four vehicles in the four lanes
// of a vector register (AVX2 where the processor has it, else SSE2 pairs), the states gathered into
// structure-of-arrays form for the step and written back after it. Every lane does exactly the
// operations of the scalar model in the same order, so each vehicle ends where Quadcopter::step would
// have put it, to the last bit (tested against it). No allocation.
#pragma once

#include <cstddef>

#include "vehicle/quadcopter.hpp"

namespace ef::vehicle {

// Which lanes step the vehicles: AVX2 where the processor has it (automatic), or one named (for tests
// and benchmarks; each gives the same bits). Eight AVX-512 lanes were measured and left out: 36.4 ->
// 34.4 ns per vehicle step for the RK4, 96 -> 93.5 ns for the whole stack.
enum class BatchLanes { automatic, sse2, avx2 };
bool batch_lanes_available(BatchLanes lanes);

// Steps quads[k] with commands[k] by dt, for k < n: as quads[k]->step(commands[k], dt) for each, in any
// order. Vehicles the lanes do not model (a rotor fault, no motor lag) take the scalar step. `lanes`
// must be available.
void step_quadcopters(Quadcopter* const* quads, const RotorVector* const* commands, std::size_t n, double dt,
                      BatchLanes lanes = BatchLanes::automatic);

}  // namespace ef::vehicle
