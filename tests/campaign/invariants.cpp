// The campaign's invariant checks (see invariants.hpp). They read the scenario and the outputs only; the
// slot ring is recomputed from cli.md's rule, and failures are taken from the scenario file.
#include "invariants.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace ef::campaign {

namespace {

// One 50 Hz sample of the whole fleet: [first, last) in the trajectory.
struct Frame {
  double time;
  std::size_t first, last;
};

std::vector<Frame> frames(const std::vector<sim::TrajectorySample>& samples) {
  std::vector<Frame> out;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (out.empty() || samples[k].time != out.back().time) out.push_back({samples[k].time, k, k});
    out.back().last = k + 1;
  }
  return out;
}

// The frame nearest to t (frames are in time order).
const Frame* nearest(const std::vector<Frame>& fs, double t) {
  if (fs.empty()) return nullptr;
  auto it = std::lower_bound(fs.begin(), fs.end(), t, [](const Frame& f, double x) { return f.time < x; });
  if (it == fs.end()) return &fs.back();
  if (it != fs.begin() && t - std::prev(it)->time < it->time - t) --it;
  return &*it;
}

double planar(const Vec3& a, const Vec3& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

std::string vehicle_name(const Scenario& sc, int index) {
  if (index >= 0 && index < static_cast<int>(sc.vehicles.size())) return sc.vehicles[static_cast<std::size_t>(index)].id;
  return fmt::format("#{}", index);
}

// Distance from p to an obstacle box in (x, y), 0 inside.
double box_distance(const Vec3& p, const Box& b) {
  const double dx = std::max({b.min[0] - p[0], 0.0, p[0] - b.max[0]});
  const double dy = std::max({b.min[1] - p[1], 0.0, p[1] - b.max[1]});
  return std::hypot(dx, dy);
}

}  // namespace

double ring_radius(int uavs, double separation) {
  return uavs <= 1 ? 0.0 : separation / (2.0 * std::sin(std::numbers::pi / uavs));
}

double failure_time(const Scenario& sc, int index) {
  for (const auto& f : sc.failures)
    if (sc.vehicle_index(f.vehicle) == index) return f.time;
  return std::numeric_limits<double>::infinity();
}

namespace {
// "No free room for m slots" is a cause only where a wall is near enough to take room from the slots: the
// domain's side or an obstacle box within the ring (ring_radius) plus one separation.
bool near_a_wall(const Scenario& sc, const Vec3& p, int m) {
  const double sep = sc.vehicle.separation;
  const double reach = ring_radius(m, sep) + sep;
  const auto& d = sc.domain;
  for (int k = 0; k < std::min(d.dims, 2); ++k)
    if (p[k] - d.lo[static_cast<std::size_t>(k)] < reach || d.hi[static_cast<std::size_t>(k)] - p[k] < reach) return true;
  for (const auto& b : d.obstacles) {
    double d2 = 0.0;
    for (int k = 0; k < std::min(d.dims, 2); ++k) {
      const double out = std::max({b.min[k] - p[k], 0.0, p[k] - b.max[k]});
      d2 += out * out;
    }
    if (d2 < reach * reach) return true;
  }
  return false;
}
}  // namespace

std::vector<Violation> check_accounting(const Scenario& sc, const MissionOutput& out) {
  std::vector<Violation> v;
  int served = 0, unserved = 0, open = 0;
  double wait_sum = 0.0;
  const int never_failing = static_cast<int>(sc.vehicles.size() - sc.failures.size());
  for (const auto& e : out.events) {
    if (e.served) {
      ++served;
      if (e.rejected) v.push_back({"accounting", fmt::format("event {} is both served and rejected", e.id)});
      if (!e.waiting_time || *e.waiting_time < 0.0 || e.time + *e.waiting_time > out.end_time + 1e-6) {
        v.push_back({"accounting", fmt::format("event {} (t = {}) served with waiting time {}", e.id, e.time,
                                               e.waiting_time ? fmt::format("{}", *e.waiting_time) : "none")});
      } else {
        wait_sum += *e.waiting_time;
      }
      continue;
    }
    if (!e.done) {
      ++open;
      continue;
    }
    ++unserved;
    if (e.reason.empty()) v.push_back({"accounting", fmt::format("unserved event {} (t = {}) has no reason", e.id, e.time)});
    if (!e.rejected && e.reason.find("ended") == std::string::npos)
      v.push_back({"accounting", fmt::format("event {} (t = {}) was open at the end, but its reason is '{}'", e.id, e.time, e.reason)});
    // Rejection is for the impossible only (cli.md): outside, blocked, or more UAVs than can ever be active.
    // The last rung of the stall resolution gives an event up: the mission stays live, but the event was
    // possible, so it is a failure of its own kind (docs/liveness.md).
    if (e.rejected && e.reason.find("could not reach their slots") != std::string::npos)
      v.push_back({"given-up", fmt::format("event {} (t = {}, m = {}, at [{:.3f}, {:.3f}]) rejected: '{}'", e.id, e.time,
                                           e.uavs, e.position[0], e.position[1], e.reason)});
    else if (e.rejected && sc.is_free(e.position) && e.uavs <= never_failing &&
             !((e.reason == "no room for its slots beside the UAVs out of service" ||
                e.reason == "no room for its open slot beside the UAVs out of service") &&
               !sc.failures.empty()) &&
             !(e.reason.rfind("no free room", 0) == 0 && near_a_wall(sc, e.position, e.uavs)))
      v.push_back({"rejected-without-cause", fmt::format("event {} (t = {}, m = {}, at [{:.3f}, {:.3f}]) rejected: '{}'", e.id, e.time,
                                                         e.uavs, e.position[0], e.position[1], e.reason)});
  }
  const auto& m = out.metrics;
  const int generated = static_cast<int>(out.events.size());
  if (m.generated != generated || m.served != served || m.unserved != unserved || generated != served + unserved)
    v.push_back({"accounting", fmt::format("events: {} generated, {} served, {} unserved, {} open; summary: {} generated, {} served, {} unserved",
                                           generated, served, unserved, open, m.generated, m.served, m.unserved)});
  if (served > 0) {
    const double mean = wait_sum / served;
    if (std::abs(mean - m.mean_waiting_time) > 1e-9 * std::max(1.0, mean))
      v.push_back({"accounting", fmt::format("mean waiting time {} in the summary, {} from the events", m.mean_waiting_time, mean)});
  }
  return v;
}

std::vector<Violation> check_arrivals(const Scenario& sc, const MissionOutput& out) {
  std::vector<Violation> v;
  const auto fs = frames(out.trajectory);
  const double sep = sc.vehicle.separation;
  for (const auto& e : out.events) {
    if (!e.served || !e.waiting_time) continue;
    const double t = e.time + *e.waiting_time;
    const double reach = ring_radius(e.uavs, sep) + sep + sc.vehicle.arrival_radius + 0.05;
    const Frame* f = nearest(fs, t);
    if (!f) {
      v.push_back({"arrival", fmt::format("event {} served at t = {:.2f}, but there is no trajectory", e.id, t)});
      continue;
    }
    std::set<int> candidates;
    for (const auto& id : e.vehicles) {
      const int k = sc.vehicle_index(id);
      if (k >= 0 && failure_time(sc, k) > t - 0.2) candidates.insert(k);  // a failed vehicle cannot have arrived
    }
    int near = 0;
    double nearest_far = std::numeric_limits<double>::infinity();
    for (std::size_t s = f->first; s < f->last; ++s) {
      const auto& smp = out.trajectory[s];
      if (!candidates.count(smp.vehicle)) continue;
      const double d = planar(smp.position, e.position);
      if (d <= reach)
        ++near;
      else
        nearest_far = std::min(nearest_far, d);
    }
    if (near < e.uavs)
      v.push_back({"arrival", fmt::format("event {} (t = {}, m = {}, at [{:.3f}, {:.3f}]) served at t = {:.2f} with {} of its vehicles [{}] "
                                          "within {:.3f} m (the nearest other at {:.3f} m)",
                                          e.id, e.time, e.uavs, e.position[0], e.position[1], t, near,
                                          fmt::join(e.vehicles, ", "), reach, nearest_far)});
  }
  return v;
}

Closest closest_pair(const Scenario& sc, const MissionOutput& out) {
  Closest c;
  const double sep = sc.vehicle.separation;
  std::vector<double> fail(sc.vehicles.size());
  for (std::size_t i = 0; i < fail.size(); ++i) fail[i] = failure_time(sc, static_cast<int>(i));
  auto alive = [&](int k, double t) { return k < 0 || k >= static_cast<int>(fail.size()) || t < fail[static_cast<std::size_t>(k)]; };
  for (const auto& f : frames(out.trajectory)) {
    for (std::size_t i = f.first; i < f.last; ++i) {
      const auto& a = out.trajectory[i];
      if (!alive(a.vehicle, f.time)) continue;
      for (std::size_t j = i + 1; j < f.last; ++j) {
        const auto& b = out.trajectory[j];
        if (!alive(b.vehicle, f.time)) continue;
        const double d = (a.position - b.position).norm();
        if (d < sep) ++c.violations;
        if (d < c.distance) c = {d, f.time, a.vehicle, b.vehicle, c.violations};
      }
    }
  }
  return c;
}

std::vector<Violation> check_separation(const Scenario& sc, const MissionOutput& out) {
  const Closest c = closest_pair(sc, out);
  // The mission's own watch at every 1 ms step (sim/separation_watch.hpp) catches what falls between samples.
  const auto& m = out.metrics;
  const std::string fine =
      m.separation_steps_below > 0
          ? fmt::format("; at the 1 kHz physics rate {} pair-steps below, closest {:.4f} m", m.separation_steps_below,
                        m.min_separation_1khz)
          : std::string();
  if (c.violations == 0 && fine.empty()) return {};
  if (c.violations == 0) return {{"separation", fmt::format("no sample below {} m{}", sc.vehicle.separation, fine)}};
  return {{"separation", fmt::format("{} sample pairs below {} m; the closest: {} and {} at {:.4f} m, t = {:.2f} s{}", c.violations,
                                     sc.vehicle.separation, vehicle_name(sc, c.a), vehicle_name(sc, c.b), c.distance, c.time,
                                     fine)}};
}

std::vector<Violation> check_bounds(const Scenario& sc, const MissionOutput& out) {
  std::vector<Violation> v;
  const auto& d = sc.domain;
  int outside = 0, inside_box = 0;
  std::string first_outside, farthest, deepest;
  double depth = 0.0, farthest_by = 0.0;
  for (const auto& s : out.trajectory) {
    const Vec3& p = s.position;
    const double eps = 1e-9;
    const double out_by = std::max({d.lo[0] - p[0], p[0] - d.hi[0], d.lo[1] - p[1], p[1] - d.hi[1]});
    if (out_by > eps) {
      if (outside++ == 0)
        first_outside = fmt::format("{} at [{:.4f}, {:.4f}], t = {:.2f} s", vehicle_name(sc, s.vehicle), p[0], p[1], s.time);
      if (out_by > farthest_by) {
        farthest_by = out_by;
        farthest = fmt::format("{} at [{:.4f}, {:.4f}], t = {:.2f} s, {:.4f} m out", vehicle_name(sc, s.vehicle), p[0], p[1], s.time, out_by);
      }
    }
    for (const auto& b : d.obstacles) {
      if (!(p[0] > b.min[0] && p[0] < b.max[0] && p[1] > b.min[1] && p[1] < b.max[1])) continue;
      ++inside_box;
      const double in = std::min({p[0] - b.min[0], b.max[0] - p[0], p[1] - b.min[1], b.max[1] - p[1]});
      if (in > depth) {
        depth = in;
        deepest = fmt::format("{} at [{:.4f}, {:.4f}], t = {:.2f} s, {:.4f} m inside the box [{}, {}]-[{}, {}]", vehicle_name(sc, s.vehicle),
                              p[0], p[1], s.time, in, b.min[0], b.min[1], b.max[0], b.max[1]);
      }
    }
  }
  if (outside)
    v.push_back({"bounds", fmt::format("{} samples outside the domain [{}, {}]x[{}, {}]; the first: {}; the farthest: {}", outside, d.lo[0],
                                       d.hi[0], d.lo[1], d.hi[1], first_outside, farthest)});
  if (inside_box) v.push_back({"obstacle", fmt::format("{} samples inside an obstacle; the deepest: {}", inside_box, deepest)});
  return v;
}

std::vector<Violation> check_liveness(const Scenario& sc, const MissionOutput& out, double wall_budget_seconds) {
  std::vector<Violation> v;
  const double duration = sc.duration.value_or(std::numeric_limits<double>::infinity());
  if (!out.finished) v.push_back({"liveness", fmt::format("not finished at t = {:.2f} s (duration {})", out.end_time, duration)});
  if (out.end_time > duration + 0.1 + 1e-9)
    v.push_back({"liveness", fmt::format("ran to t = {:.3f} s, past its duration {}", out.end_time, duration)});
  if (out.wall_seconds > wall_budget_seconds)
    v.push_back({"liveness", fmt::format("took {:.1f} s of wall-clock time (budget {:.0f} s)", out.wall_seconds, wall_budget_seconds)});
  return v;
}

std::vector<Violation> check_same(const MissionOutput& a, const MissionOutput& b) {
  std::vector<Violation> v;
  const auto& x = a.metrics;
  const auto& y = b.metrics;
  if (x.generated != y.generated || x.served != y.served || x.unserved != y.unserved || x.queued != y.queued ||
      x.mean_waiting_time != y.mean_waiting_time || x.p95_waiting_time != y.p95_waiting_time || x.min_separation != y.min_separation ||
      x.separation_violations != y.separation_violations || x.distance_flown != y.distance_flown)
    v.push_back({"determinism", fmt::format("summaries differ: served {} / {}, mean wait {} / {}, distance {} / {}", x.served, y.served,
                                            x.mean_waiting_time, y.mean_waiting_time, x.distance_flown, y.distance_flown)});
  if (a.events.size() != b.events.size()) {
    v.push_back({"determinism", fmt::format("{} events, then {}", a.events.size(), b.events.size())});
    return v;
  }
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    const auto& e = a.events[k];
    const auto& f = b.events[k];
    if (e.id != f.id || e.time != f.time || e.position != f.position || e.uavs != f.uavs || e.vehicles != f.vehicles ||
        e.served != f.served || e.done != f.done || e.rejected != f.rejected || e.reason != f.reason ||
        e.waiting_time != f.waiting_time || e.source != f.source) {
      v.push_back({"determinism", fmt::format("event {} differs between two runs of the same seed", e.id)});
      break;
    }
  }
  if (a.trajectory.size() != b.trajectory.size() ||
      !std::equal(a.trajectory.begin(), a.trajectory.end(), b.trajectory.begin(), [](const auto& p, const auto& q) {
        return p.time == q.time && p.vehicle == q.vehicle && p.position == q.position;
      }))
    v.push_back({"determinism", "the trajectories differ between two runs of the same seed"});
  return v;
}

FcfsReport fcfs(const Scenario& sc, const MissionOutput& out) {
  FcfsReport r;
  const double sep = sc.vehicle.separation;
  const auto& d = sc.domain;
  auto served_at = [](const sim::EventView& e) { return e.time + *e.waiting_time; };
  auto uncrowded = [&](const sim::EventView& a) {
    const double reach = ring_radius(a.uavs, sep) + sep;
    const Vec3& p = a.position;
    if (p[0] - d.lo[0] < reach || d.hi[0] - p[0] < reach || p[1] - d.lo[1] < reach || d.hi[1] - p[1] < reach) return false;
    for (const auto& b : d.obstacles)
      if (box_distance(p, b) < reach) return false;
    for (const auto& f : sc.failures)
      if (f.time >= a.time && f.time <= served_at(a)) return false;  // a hand-over reorders legitimately
    for (const auto& e : out.events) {
      if (e.id == a.id || e.time > served_at(a)) continue;
      const bool over = e.served ? served_at(e) + sc.service_time < a.time : e.done && e.time < a.time && e.rejected;
      if (over) continue;
      if (planar(e.position, p) < ring_radius(a.uavs, sep) + ring_radius(e.uavs, sep) + 2.0 * sep) return false;
    }
    return true;
  };
  for (const auto& a : out.events) {
    if (!a.served || !a.waiting_time || !uncrowded(a)) continue;
    for (const auto& b : out.events) {
      if (!b.served || !b.waiting_time || b.uavs != a.uavs || !(b.time > a.time) || b.time >= served_at(a)) continue;
      ++r.pairs;
      if (served_at(b) < served_at(a)) ++r.inversions;
    }
  }
  return r;
}

}  // namespace ef::campaign
