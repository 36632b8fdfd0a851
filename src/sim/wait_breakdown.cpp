// The waiting-time breakdown; see wait_breakdown.hpp.
#include "sim/wait_breakdown.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace ef::sim {

double rest_to_rest_time(double length, double speed, double acceleration) {
  assert(speed > 0.0 && acceleration > 0.0);
  if (!(length > 0.0)) return 0.0;
  if (length >= speed * speed / acceleration) return length / speed + speed / acceleration;
  return 2.0 * std::sqrt(length / acceleration);  // triangular: never reaches full speed
}

double rest_to_rest_time_at(double progress, double length, double speed, double acceleration) {
  assert(speed > 0.0 && acceleration > 0.0);
  if (!(length > 0.0)) return 0.0;
  const double s = std::clamp(progress, 0.0, length);
  const double ramp = std::min(speed * speed / (2.0 * acceleration), 0.5 * length);  // distance to accelerate
  const double total = rest_to_rest_time(length, speed, acceleration);
  if (s <= ramp) return std::sqrt(2.0 * s / acceleration);
  if (s >= length - ramp) return total - std::sqrt(2.0 * (length - s) / acceleration);
  return std::sqrt(2.0 * ramp / acceleration) + (s - ramp) / speed;
}

double rest_to_rest_time(double length, double speed, double speed_up, double brake) {
  if (speed_up == brake) return rest_to_rest_time(length, speed, brake);
  assert(speed > 0.0 && speed_up > 0.0 && brake > 0.0);
  if (!(length > 0.0)) return 0.0;
  const double up = speed * speed / (2.0 * speed_up), down = speed * speed / (2.0 * brake);
  if (length >= up + down) return length / speed + speed / (2.0 * speed_up) + speed / (2.0 * brake);
  // Triangular: the peak u with u^2 / (2 a') + u^2 / (2 a) = L.
  const double peak = std::sqrt(2.0 * length * speed_up * brake / (speed_up + brake));
  return peak / speed_up + peak / brake;
}

double rest_to_rest_time_at(double progress, double length, double speed, double speed_up, double brake) {
  if (speed_up == brake) return rest_to_rest_time_at(progress, length, speed, brake);
  assert(speed > 0.0 && speed_up > 0.0 && brake > 0.0);
  if (!(length > 0.0)) return 0.0;
  const double s = std::clamp(progress, 0.0, length);
  double up = speed * speed / (2.0 * speed_up), down = speed * speed / (2.0 * brake);  // distances to speed up, brake
  if (up + down > length) {
    up = length * brake / (speed_up + brake);
    down = length - up;
  }
  const double total = rest_to_rest_time(length, speed, speed_up, brake);
  if (s <= up) return std::sqrt(2.0 * s / speed_up);
  if (s >= length - down) return total - std::sqrt(2.0 * (length - s) / brake);
  return std::sqrt(2.0 * up / speed_up) + (s - up) / speed;
}

double path_progress(const std::vector<Vec3>& path, const Vec3& p) {
  if (path.size() < 2) return 0.0;
  double best = std::numeric_limits<double>::infinity(), best_s = 0.0, walked = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Vec3 ab = path[i + 1] - path[i];
    const double len = ab.norm();
    const double u = len > 0.0 ? std::clamp((p - path[i]).dot(ab) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (path[i] + u * ab - p).norm();
    if (d < best) {
      best = d;
      best_s = walked + u * len;
    }
    walked += len;
  }
  return best_s;
}

namespace {

double polyline_length(const std::vector<Vec3>& path) {
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) len += (path[i + 1] - path[i]).norm();
  return len;
}

}  // namespace

WaitParts break_down_wait(double event_time, double waiting_time, const Flight& last, const WaitModel& model) {
  const double v = model.max_speed, a_air = model.airframe_acceleration, a_fol = model.follower_acceleration;
  const double a_up = model.follower_speed_up > 0.0 ? model.follower_speed_up : a_fol;
  assert(v > 0.0 && a_air > 0.0 && a_fol > 0.0);
  WaitParts parts;
  const double arrival = event_time + waiting_time;
  parts.queued = last.dispatched - event_time;
  const double flight = waiting_time - parts.queued;

  // The model flight along the planned path (the straight line when none was recorded).
  std::vector<Vec3> path = last.path;
  if (path.size() < 2) path = {last.start, last.slot};
  const double straight = (last.slot - last.start).norm();
  const double length = std::max(polyline_length(path), straight);
  // The model arrives with progress L - arrival_radius; it starts its final approach at L - approach_radius.
  const double arrive_at = std::max(0.0, length - model.arrival_radius);
  const double approach_at = std::clamp(length - model.approach_radius, 0.0, arrive_at);
  auto air_time = [&](double s) { return rest_to_rest_time_at(s, length, v, a_air); };
  auto model_time = [&](double s) { return rest_to_rest_time_at(s, length, v, a_up, a_fol); };  // the follower's
  const double tau_air = air_time(arrive_at), tau_fol = model_time(arrive_at);
  parts.straight = straight / v;
  parts.detour = (length - straight) / v;
  parts.acceleration = tau_air - length / v;
  parts.follower_acceleration = tau_fol - tau_air;

  // t_w: the first moment within approach_radius of the slot (the dispatch itself, or a sample).
  double approach_start = arrival;
  if ((last.start - last.slot).norm() <= model.approach_radius) {
    approach_start = last.dispatched;
  } else {
    for (const auto& s : last.samples) {
      if (s.time > arrival) break;
      if ((s.position - last.slot).norm() <= model.approach_radius) {
        approach_start = s.time;
        break;
      }
    }
  }
  parts.final_approach = (arrival - approach_start) - (tau_fol - model_time(approach_at));

  // Before t_w: each sample interval's time beyond the model's time for the progress made in it.
  double t_prev = last.dispatched;
  double s_prev = std::min(path_progress(path, last.start), approach_at);
  for (const auto& s : last.samples) {
    if (s.time <= last.dispatched) continue;
    if (s.time > arrival) break;
    const double progress = std::min(path_progress(path, s.position), approach_at);
    if (s.time <= approach_start) {
      const double excess = (s.time - t_prev) - (model_time(progress) - model_time(s_prev));
      parts.avoidance += s.filtered * excess;
    } else {
      parts.approach_filtered += s.filtered * (s.time - t_prev);
    }
    t_prev = s.time;
    s_prev = progress;
  }
  parts.remainder = flight - (parts.straight + parts.detour + parts.acceleration + parts.follower_acceleration +
                              parts.final_approach + parts.avoidance);
  return parts;
}

WaitBreakdown break_down_waits(const std::vector<EventWait>& events, const std::vector<Flight>& flights,
                               const WaitModel& model) {
  // Per event: its flight that arrived last at or before the serving time (the m-th arrival ends the wait).
  constexpr double kStampTolerance = 1e-6;
  std::vector<const EventWait*> by_id;
  for (const EventWait& e : events) {
    if (e.event < 0) continue;
    if (static_cast<std::size_t>(e.event) >= by_id.size()) by_id.resize(static_cast<std::size_t>(e.event) + 1, nullptr);
    by_id[static_cast<std::size_t>(e.event)] = &e;
  }
  std::vector<const Flight*> last(by_id.size(), nullptr);
  for (const Flight& f : flights) {
    if (f.event < 0 || static_cast<std::size_t>(f.event) >= by_id.size() || !f.arrived) continue;
    const auto k = static_cast<std::size_t>(f.event);
    const EventWait* e = by_id[k];
    if (!e || !e->waiting_time || *f.arrived > e->time + *e->waiting_time + kStampTolerance) continue;
    if (!last[k] || *f.arrived >= *last[k]->arrived) last[k] = &f;
  }
  WaitBreakdown out;
  WaitParts sum;
  double waits = 0.0;
  for (const EventWait& e : events) {
    if (!e.waiting_time) continue;
    const auto k = static_cast<std::size_t>(e.event);
    const Flight* f = e.event >= 0 && k < last.size() ? last[k] : nullptr;
    if (!f || std::abs(*f->arrived - (e.time + *e.waiting_time)) > kStampTolerance) {
      ++out.missing;
      continue;
    }
    const WaitParts p = break_down_wait(e.time, *e.waiting_time, *f, model);
    out.per_event.push_back({e.event, p});
    ++out.events;
    waits += *e.waiting_time;
    sum.queued += p.queued;
    sum.straight += p.straight;
    sum.acceleration += p.acceleration;
    sum.follower_acceleration += p.follower_acceleration;
    sum.detour += p.detour;
    sum.avoidance += p.avoidance;
    sum.final_approach += p.final_approach;
    sum.remainder += p.remainder;
    sum.approach_filtered += p.approach_filtered;
  }
  if (out.events > 0) {
    const double n = out.events;
    out.mean_waiting_time = waits / n;
    out.mean = {sum.queued / n,         sum.straight / n,       sum.acceleration / n,
                sum.follower_acceleration / n, sum.detour / n, sum.avoidance / n,
                sum.final_approach / n, sum.remainder / n,      sum.approach_filtered / n};
  }
  return out;
}

}  // namespace ef::sim
