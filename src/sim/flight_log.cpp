// The record of the flights to events' slots; see flight_log.hpp.
#include "sim/flight_log.hpp"

#include <utility>

namespace ef::sim {

void FlightLog::dispatched(int vehicle, int event, double time, const Vec3& start, const Vec3& slot,
                           std::vector<Vec3> path) {
  cancelled(vehicle);
  Flight f;
  f.event = event;
  f.vehicle = vehicle;
  f.dispatched = time;
  f.start = start;
  f.slot = slot;
  f.path = std::move(path);
  open_[static_cast<std::size_t>(vehicle)] = static_cast<long>(flights_.size());
  flights_.push_back(std::move(f));
  ticks_[static_cast<std::size_t>(vehicle)] = filtered_[static_cast<std::size_t>(vehicle)] = 0;
}

void FlightLog::cancelled(int vehicle) { open_[static_cast<std::size_t>(vehicle)] = -1; }

void FlightLog::control_tick(int vehicle, bool filtered) {
  const auto v = static_cast<std::size_t>(vehicle);
  if (open_[v] < 0) return;
  ++ticks_[v];
  filtered_[v] += filtered ? 1 : 0;
}

void FlightLog::sample(int vehicle, double time, const Vec3& position) {
  const auto v = static_cast<std::size_t>(vehicle);
  if (open_[v] < 0) return;
  const double share = ticks_[v] > 0 ? static_cast<double>(filtered_[v]) / ticks_[v] : 0.0;
  flights_[static_cast<std::size_t>(open_[v])].samples.push_back({time, position, share});
  ticks_[v] = filtered_[v] = 0;
}

void FlightLog::arrived(int vehicle, double time) {
  const auto v = static_cast<std::size_t>(vehicle);
  if (open_[v] < 0) return;
  flights_[static_cast<std::size_t>(open_[v])].arrived = time;
  open_[v] = -1;
}

}  // namespace ef::sim
