// J_exp, its gradient and the regions Z_i^m under the geodesic distance (scenario.md, "Geodesic
// distance"): one multi-source propagation (geodesic_field.hpp) gives every cell its M nearest UAVs
// and the first leg of each one's shortest path. Used by CoverageKernel when problem.distance is
// geodesic; docs/coverage.md, "Geodesic coverage".
#pragma once

#include <vector>

#include "core/vec.hpp"
#include "group/coverage/coverage_cost.hpp"
#include "group/coverage/coverage_problem.hpp"
#include "group/coverage/geodesic_field.hpp"

namespace ef::coverage::detail {

// Positions outside the free space are measured from their projection onto it
// (project_to_free_space), and their gradient is the projection's. `workspace` is kept between calls on
// the same problem (one thread at a time).
CoverageEvaluation evaluate_geodesic(const CoverageProblem& problem, const std::vector<Vec3>& positions,
                                     ResponsibilityRegions* regions, GeodesicWorkspace& workspace);

}  // namespace ef::coverage::detail
