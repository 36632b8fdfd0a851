// The scripted and Poisson events of a scenario; see event_source.hpp.
#include "sim/event_source.hpp"

#include <algorithm>

#include "core/rng.hpp"

namespace ef::sim {

namespace {

// A point drawn from a demand entry's density (scenario.md, "Discretisation": uniform or a Gaussian
// mixture), restricted to the free part of the domain by redrawing.
Vec3 draw_position(const Scenario& sc, const Density& density, Rng& rng) {
  const Grid& grid = sc.grid;
  Vec3 p = Vec3::Zero();
  double total_weight = 0.0;
  for (const auto& g : density.gaussians) total_weight += g.weight;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    p = Vec3::Zero();
    if (density.uniform || density.gaussians.empty() || !(total_weight > 0.0)) {
      for (int d = 0; d < grid.dims(); ++d)
        p[d] = rng.uniform(grid.lo()[static_cast<std::size_t>(d)], grid.hi()[static_cast<std::size_t>(d)]);
    } else {
      double pick = rng.uniform() * total_weight;
      std::size_t k = 0;
      while (k + 1 < density.gaussians.size() && pick >= density.gaussians[k].weight) {
        pick -= density.gaussians[k].weight;
        ++k;
      }
      const Gaussian& g = density.gaussians[k];
      for (int d = 0; d < grid.dims(); ++d) p[d] = g.mean[d] + g.sigma[d] * rng.normal();
    }
    if (sc.is_free(p)) return p;
  }
  return p;  // no free draw: the event is rejected as outside the domain or blocked, and counted
}

}  // namespace

std::vector<PlannedEvent> planned_events(const Scenario& sc) {
  std::vector<PlannedEvent> out;
  int order = 0;
  for (const auto& e : sc.scripted_events) out.push_back({e.time, e.position, e.uavs, "scripted", order++});
  if (sc.poisson_until) {
    for (std::size_t k = 0; k < sc.demand.size(); ++k) {
      const DemandEntry& entry = sc.demand[k];
      if (!(entry.rate > 0.0)) continue;
      Rng rng = Rng(sc.seed).split(0x5EED0000u + k);
      double t = 0.0;
      for (;;) {
        t += rng.exponential(entry.rate);
        if (t > *sc.poisson_until) break;
        out.push_back({t, draw_position(sc, entry.density, rng), entry.uavs, "poisson", order++});
      }
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const PlannedEvent& a, const PlannedEvent& b) {
    return a.time < b.time || (a.time == b.time && a.order < b.order);
  });
  return out;
}

std::vector<PlannedEvent> EventSource::take_due(double t) {
  std::vector<PlannedEvent> due;
  while (next_ < events_.size() && events_[next_].time <= t) due.push_back(events_[next_++]);
  return due;
}

}  // namespace ef::sim
