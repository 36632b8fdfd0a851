// The JSON documents of the ground station: the live state (cli.md's `GET /api/state` plus the product's
// keys) and the scenario description the page draws. The page's own coded feed is live_state_coding.hpp's
// and regions_coding.hpp's.
#pragma once

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "sim/mission.hpp"

namespace ef::server {

struct Frame;

// A length or a time in metres or seconds, rounded to the millimetre (millisecond); null when not finite.
nlohmann::json rounded(double value);

// One event as /api/state lists it: {"id","position","uavs","served","time","vehicles","done",...}.
nlohmann::json event_json(const sim::EventView& event, int dims);
// The mission's figures that the page shows: {"generated","served",...,"real_time_factor"}.
nlohmann::json metrics_json(const sim::MissionMetrics& metrics);

// {"type":"state","time","vehicles":[{"id","position","status",...}],"events":[...],"metrics":{...},...}
nlohmann::json live_state_json(const Frame& frame, const Scenario& scenario);

// The map layer of the page: grid, blocked cells (run-length), obstacles, and the summed event demand
// sum_m phi_m per cell (scenario.md, "Discretisation") quantised to 0..255 and base64-coded.
// 3-D domains are shown as the horizontal slice at the flight altitude.
nlohmann::json scenario_description_json(const Scenario& scenario);

// The map slice of a grid: the cell indices, x fastest, of the k-layer shown (all cells when dims <= 2).
std::vector<std::size_t> map_slice(const Scenario& scenario);

}  // namespace ef::server
