// The page's live state, coded for its 10 Hz feed (issue 14): a whole message for a client that has
// nothing or missed a tick, and otherwise only what changed since the previous tick. Positions and
// distances go as millimetre differences, statuses as one-letter codes, a vehicle's path only when it
// is not the rest of the one the client has, and events only while the page shows them.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "server/station.hpp"

namespace ef::server {

// The statuses on the wire: f(ree), a(ssigned), s(erving), x (failed).
char status_code(sim::VehicleStatus status);

// A length in whole millimetres; kNotFinite for a value that is not a finite number.
inline constexpr std::int64_t kNotFinite = std::numeric_limits<std::int64_t>::min();
std::int64_t millimetres(double value);

// One tick's state in the integers that go on the wire.
struct LiveSnapshot {
  std::uint64_t generation = 0;
  bool finite = true;  // no kNotFinite anywhere: only then can a difference lead to or from it
  std::vector<std::string> ids;
  std::vector<std::int64_t> position;             // x, y, z per vehicle
  std::vector<std::int64_t> distance;             // distance flown per vehicle
  std::string status;                             // status_code per vehicle
  std::vector<int> event;                         // the event served, or -1, per vehicle
  std::vector<std::vector<std::int64_t>> path;    // the waypoints still to fly, x, y, z each
  std::map<int, nlohmann::json> events;           // what the page draws: open and rejected events (event_json)
};

// Keeps the previous tick's snapshot, so that each tick's difference is made once for every client.
//
// Whole: {"type":"live","full":true,"seq","generation","time","paused","speed","finished","error"?,
//   "metrics","log","ids":[..],"position":[x,y,z,..],"distance":[..],"status":"faa..","event":[..],
//   "paths":[[x,y,z,..],..],"events":[..]}
// Difference: {"type":"live","base":seq-1,"seq",... the same head ...,"position":[dx,dy,dz,..],
//   "distance":[d,..],"status":[i,"a",..],"event":[i,e,..],"paths":[i,[x,y,z,..],..],
//   "path_left":[i,n,..] (the path is now its last n waypoints),"events":[new or changed ones]}.
// An event that ends is sent once more, in the tick it ends; a rejected one stays on the page.
class LiveStateCoder {
 public:
  // The next tick: its snapshot becomes the current one, the current one the previous.
  void advance(const Frame& frame, const Scenario& scenario);
  // The current tick, counted from 1 (0 before the first).
  std::uint64_t seq() const { return seq_; }
  // Whether a difference from tick seq() - 1 exists (same scenario, finite values both).
  bool has_delta() const { return has_delta_; }
  nlohmann::json full() const;
  nlohmann::json delta() const;  // only when has_delta()
  const LiveSnapshot& snapshot() const { return current_; }

 private:
  std::uint64_t seq_ = 0;
  bool has_delta_ = false;
  LiveSnapshot previous_, current_;
  nlohmann::json head_;                    // the tick's clock, controls, metrics and log lines
  std::vector<nlohmann::json> changed_;    // events new or changed since the previous tick
  std::vector<bool> seen_;                 // event ids seen in an earlier tick of this scenario
};

}  // namespace ef::server
