// Where a mission's events come from (scenario.md, "Events"): the scripted list and the Poisson streams
// of the demand entries, drawn from the scenario's seed. The world's input, not a decision of any block.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "core/vec.hpp"

namespace ef::sim {

// A future event, before it appears.
struct PlannedEvent {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  int uavs = 1;
  std::string source;  // "scripted" or "poisson"
  int order = 0;       // tie-break among equal times
};

// Every event of the scenario, scripted and Poisson, in order of time (ties in file order, then by
// demand entry). A Poisson event's position is drawn from its entry's density (uniform or a Gaussian
// mixture) and redrawn until it falls in a free cell (after 1000 draws it is kept, and rejected later).
std::vector<PlannedEvent> planned_events(const Scenario& scenario);

class EventSource {
 public:
  explicit EventSource(const Scenario& scenario) : events_(planned_events(scenario)) {}
  // The events due by time t that have not been taken yet, in order.
  std::vector<PlannedEvent> take_due(double t);
  bool exhausted() const { return next_ >= events_.size(); }

 private:
  std::vector<PlannedEvent> events_;
  std::size_t next_ = 0;
};

}  // namespace ef::sim
