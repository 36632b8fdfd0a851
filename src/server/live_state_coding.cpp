// The page's live state, coded for its 10 Hz feed (see live_state_coding.hpp).
#include "server/live_state_coding.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "server/state_json.hpp"

namespace ef::server {

namespace {

using json = nlohmann::json;

// Past this a length is no map coordinate: treated like a value that is not finite.
constexpr double kLargestMetres = 1e12;

json flat(const std::vector<std::int64_t>& values) {
  json a = json::array();
  for (const auto v : values) a.push_back(v == kNotFinite ? json(nullptr) : json(v));
  return a;
}

void append_point(std::vector<std::int64_t>& out, const Vec3& p, bool& finite) {
  for (int d = 0; d < 3; ++d) {
    out.push_back(millimetres(p[d]));
    finite = finite && out.back() != kNotFinite;
  }
}

// True when `tail` is what is left of `path` after some waypoints were flown.
bool is_rest_of(const std::vector<std::int64_t>& tail, const std::vector<std::int64_t>& path) {
  return tail.size() <= path.size() && std::equal(tail.rbegin(), tail.rend(), path.rbegin());
}

}  // namespace

char status_code(sim::VehicleStatus status) {
  switch (status) {
    case sim::VehicleStatus::free: return 'f';
    case sim::VehicleStatus::assigned: return 'a';
    case sim::VehicleStatus::serving: return 's';
    case sim::VehicleStatus::failed: return 'x';
  }
  return 'f';
}

std::int64_t millimetres(double value) {
  if (!std::isfinite(value) || std::abs(value) > kLargestMetres) return kNotFinite;
  // The same rounding as rounded() (half away from zero), so that n / 1000 on the page is the very
  // number /api/state prints.
  return std::llround(value * 1000.0);
}

void LiveStateCoder::advance(const Frame& frame, const Scenario& scenario) {
  ++seq_;
  previous_ = std::move(current_);
  current_ = LiveSnapshot{};
  LiveSnapshot& now = current_;
  now.generation = frame.generation;
  if (previous_.generation != frame.generation) seen_.clear();

  const std::size_t n = frame.vehicles.size();
  now.ids.reserve(n);
  now.position.reserve(3 * n);
  now.distance.reserve(n);
  now.event.reserve(n);
  now.path.reserve(n);
  for (const auto& v : frame.vehicles) {
    now.ids.push_back(v.id);
    append_point(now.position, v.position, now.finite);
    now.distance.push_back(millimetres(v.distance_flown));
    now.finite = now.finite && now.distance.back() != kNotFinite;
    now.status.push_back(status_code(v.status));
    now.event.push_back(v.event);
    std::vector<std::int64_t> path;
    path.reserve(3 * v.path.size());
    for (const auto& w : v.path) append_point(path, w, now.finite);
    now.path.push_back(std::move(path));
  }

  const int dims = scenario.domain.dims;
  changed_.clear();
  for (const auto& e : frame.events) {
    assert(e.id >= 0);
    const auto id = static_cast<std::size_t>(e.id);
    if (seen_.size() <= id) seen_.resize(id + 1, false);
    json item = event_json(e, dims);
    const auto before = previous_.events.find(e.id);
    const bool shown_before = before != previous_.events.end();
    // Events that ended in an earlier tick were sent then, in their last state, and never again.
    if (!seen_[id] || (shown_before && before->second != item)) changed_.push_back(item);
    seen_[id] = true;
    if (!e.done || e.rejected) now.events.emplace(e.id, std::move(item));
  }

  head_ = json{{"type", "live"},
               {"seq", seq_},
               {"generation", frame.generation},
               {"time", rounded(frame.time)},
               {"paused", frame.paused},
               {"speed", frame.speed},
               {"finished", frame.finished},
               {"metrics", metrics_json(frame.metrics)},
               {"log", frame.log}};
  if (!frame.error.empty()) head_["error"] = frame.error;

  has_delta_ = seq_ > 1 && previous_.generation == now.generation && previous_.finite && now.finite &&
               previous_.ids == now.ids;
}

json LiveStateCoder::full() const {
  const LiveSnapshot& now = current_;
  json doc = head_;
  doc["full"] = true;
  doc["ids"] = now.ids;
  doc["position"] = flat(now.position);
  doc["distance"] = flat(now.distance);
  doc["status"] = now.status;
  doc["event"] = now.event;
  json paths = json::array();
  for (const auto& p : now.path) paths.push_back(flat(p));
  doc["paths"] = std::move(paths);
  json events = json::array();
  for (const auto& [id, item] : now.events) events.push_back(item);
  doc["events"] = std::move(events);
  return doc;
}

json LiveStateCoder::delta() const {
  assert(has_delta_);
  const LiveSnapshot& was = previous_;
  const LiveSnapshot& now = current_;
  json doc = head_;
  doc["base"] = seq_ - 1;
  json position = json::array(), distance = json::array();
  for (std::size_t k = 0; k < now.position.size(); ++k) position.push_back(now.position[k] - was.position[k]);
  for (std::size_t k = 0; k < now.distance.size(); ++k) distance.push_back(now.distance[k] - was.distance[k]);
  json status = json::array(), event = json::array(), paths = json::array(), path_left = json::array();
  for (std::size_t i = 0; i < now.ids.size(); ++i) {
    if (now.status[i] != was.status[i]) {
      status.push_back(i);
      status.push_back(std::string(1, now.status[i]));
    }
    if (now.event[i] != was.event[i]) {
      event.push_back(i);
      event.push_back(now.event[i]);
    }
    if (now.path[i] == was.path[i]) continue;
    if (is_rest_of(now.path[i], was.path[i])) {
      path_left.push_back(i);
      path_left.push_back(now.path[i].size() / 3);
    } else {
      paths.push_back(i);
      paths.push_back(flat(now.path[i]));
    }
  }
  doc["position"] = std::move(position);
  doc["distance"] = std::move(distance);
  doc["status"] = std::move(status);
  doc["event"] = std::move(event);
  doc["paths"] = std::move(paths);
  doc["path_left"] = std::move(path_left);
  doc["events"] = changed_;
  return doc;
}

}  // namespace ef::server
