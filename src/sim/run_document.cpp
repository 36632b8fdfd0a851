// The `run --json` document (cli.md). Key order and number formatting are nlohmann::json's.
#include "sim/run_document.hpp"

#include <map>

namespace ef::sim {

namespace {

nlohmann::json point(const Vec3& p, int dims) {
  nlohmann::json a = nlohmann::json::array();
  for (int d = 0; d < dims; ++d) a.push_back(p[d]);
  return a;
}

nlohmann::json parts_json(const WaitParts& p) {
  nlohmann::json w;
  w["queued"] = p.queued;
  w["straight"] = p.straight;
  w["acceleration"] = p.acceleration;
  w["follower_acceleration"] = p.follower_acceleration;
  w["detour"] = p.detour;
  w["avoidance"] = p.avoidance;
  w["final_approach"] = p.final_approach;
  w["remainder"] = p.remainder;
  w["approach_filtered"] = p.approach_filtered;
  return w;
}

nlohmann::json summary_of(const Mission& mission, const WaitBreakdown& breakdown) {
  const auto metrics = mission.metrics();
  nlohmann::json summary;
  summary["generated"] = metrics.generated;
  summary["served"] = metrics.served;
  summary["unserved"] = metrics.unserved;
  summary["mean_waiting_time"] = metrics.mean_waiting_time;
  summary["p95_waiting_time"] = metrics.p95_waiting_time;
  summary["min_separation"] = metrics.min_separation;
  summary["separation_violations"] = metrics.separation_violations;
  summary["min_separation_1khz"] = metrics.min_separation_1khz;
  summary["separation_steps_below"] = metrics.separation_steps_below;
  summary["distance_flown"] = metrics.distance_flown;
  summary["stalls"] = metrics.stalls;
  summary["stalls_resolved"] = metrics.stalls_resolved;
  summary["stalls_respaced"] = metrics.stalls_respaced;
  summary["stalls_sequenced"] = metrics.stalls_sequenced;
  summary["stalls_yielded"] = metrics.stalls_yielded;
  summary["stall_rejections"] = metrics.stall_rejections;
  summary["planning_failures"] = metrics.planning_failures;
  summary["supervisor"] = {{"holds", metrics.supervisor_holds},
                           {"landings", metrics.supervisor_landings},
                           {"cuts", metrics.supervisor_cuts},
                           {"degraded", metrics.degraded_uavs}};
  summary["coverage_bound"] = mission.coverage_bound();
  {
    // Where the mean waiting time goes (sim/wait_breakdown.hpp, docs/mission.md): parts that sum to it.
    nlohmann::json w = parts_json(breakdown.mean);
    w["events"] = breakdown.events;
    w["missing"] = breakdown.missing;
    w["mean_waiting_time"] = breakdown.mean_waiting_time;
    summary["wait_breakdown"] = w;
  }
  summary["duration"] = mission.time();
  return summary;
}

}  // namespace

nlohmann::json run_summary(const Mission& mission) { return summary_of(mission, mission.wait_breakdown()); }

nlohmann::json run_document(const Mission& mission, const std::string& policy, const std::string& queue) {
  const Scenario& scenario = mission.scenario();
  const int dims = scenario.domain.dims;
  const auto breakdown = mission.wait_breakdown();
  std::map<int, nlohmann::json> event_parts;
  for (const auto& e : breakdown.per_event) event_parts[e.event] = parts_json(e.parts);
  nlohmann::json doc;
  doc["events"] = nlohmann::json::array();
  for (const auto& e : mission.events()) {
    nlohmann::json j;
    j["id"] = e.id;
    j["time"] = e.time;
    j["position"] = point(e.position, dims);
    j["uavs"] = e.uavs;
    j["vehicles"] = e.vehicles;
    j["served"] = e.served;
    j["waiting_time"] = e.waiting_time ? nlohmann::json(*e.waiting_time) : nlohmann::json(nullptr);
    j["source"] = e.source;
    if (!e.served) j["reason"] = e.reason;
    if (auto it = event_parts.find(e.id); it != event_parts.end()) j["wait_parts"] = it->second;
    doc["events"].push_back(std::move(j));
  }
  doc["summary"] = summary_of(mission, breakdown);
  doc["scenario"] = scenario.name;
  doc["policy"] = policy;
  doc["queue"] = queue;
  doc["fleet"] = scenario.vehicles.size();
  return doc;
}

}  // namespace ef::sim
