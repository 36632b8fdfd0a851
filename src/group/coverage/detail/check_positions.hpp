// Input checks shared by the coverage kernel and its reference: at least M UAVs, one speed each,
// finite positions and positive finite speeds.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "core/vec.hpp"
#include "group/coverage/coverage_problem.hpp"

namespace ef::coverage::detail {

inline void check_positions(const CoverageProblem& problem, const std::vector<Vec3>& positions) {
  if (static_cast<int>(positions.size()) < problem.levels() || positions.empty())
    throw std::invalid_argument("coverage: fewer UAVs than demand levels (M-th closest undefined)");
  if (!problem.speeds.empty() && problem.speeds.size() != positions.size())
    throw std::invalid_argument("coverage: one speed per UAV");
  for (const auto& p : positions)
    for (int d = 0; d < problem.grid.dims(); ++d)
      if (!std::isfinite(p[d])) throw std::invalid_argument("coverage: non-finite position");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!(problem.speed(i) > 0.0) || !std::isfinite(problem.speed(i)))
      throw std::invalid_argument("coverage: speeds must be positive and finite");
}

}  // namespace ef::coverage::detail
