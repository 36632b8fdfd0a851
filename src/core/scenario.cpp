// The scenario's own queries (see scenario.hpp); reading and validating a file is src/scenario/.
#include "core/scenario.hpp"

#include <algorithm>
#include <cmath>

namespace ef {

double Density::at(const Vec3& p, int dims) const {
  if (uniform) return 1.0;
  double w = 0;
  for (const Gaussian& g : gaussians) {
    double e = 0;
    for (int d = 0; d < dims; ++d) {
      const double z = (p[d] - g.mean[d]) / g.sigma[d];
      e += z * z;
    }
    w += g.weight * std::exp(-0.5 * e);
  }
  return w;
}

int Scenario::max_uavs() const {
  int m = 0;
  for (const DemandEntry& e : demand) m = std::max(m, e.uavs);
  return m;
}

bool Scenario::is_free(const Vec3& p) const {
  auto c = grid.cell_of(p);
  return c && !grid.blocked(grid.index((*c)[0], (*c)[1], (*c)[2]));
}

int Scenario::vehicle_index(std::string_view id) const {
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    if (vehicles[i].id == id) return static_cast<int>(i);
  return -1;
}

}  // namespace ef
