// The ground process's side of a fleet of UAV processes (remote_fleet.hpp).
#include "bridge/remote_fleet.hpp"

#include <chrono>

#include <fmt/format.h>

#include "bridge/topics.hpp"
#include "sim/local_fleet.hpp"

namespace ef::bridge {

RemoteFleet::RemoteFleet(const Scenario& sc, std::uint32_t domain, const std::string& session)
    : sim::MirroredFleet(sim::vehicle_ids(sc), sim::vehicle_starts(sc), sim::kStepsPerControlPeriod),
      participant_(domain),
      tick_(participant_, &eventfleet_msgs_msg_dds__Tick__desc, kTickTopic, QosProfile::lock_step,
            session_partition(session)),
      clock_(participant_, &rosgraph_msgs_msg_dds__Clock__desc, kClockTopic, QosProfile::ros_default),
      reports_(participant_, &eventfleet_msgs_msg_dds__Report__desc, kReportTopic, QosProfile::lock_step,
               session_partition(session)) {
  // Each UAV process reports once (period 0) when it hears the ground and every other UAV: its status
  // before the first period.
  const auto joined = collect(0, kJoinTimeout);
  for (std::size_t v = 0; v < joined.size(); ++v) set_mirror(v, joined[v].status);
}

RemoteFleet::~RemoteFleet() {
  try {
    const TickOut end(kEndPeriod, 0.0, {});
    tick_.write(end.msg);
  } catch (...) {
    // The UAV processes time out by themselves.
  }
}

std::vector<sim::PeriodAccount> RemoteFleet::collect(std::uint64_t period, std::chrono::seconds timeout) {
  std::vector<std::optional<sim::PeriodAccount>> got(size());
  std::size_t missing = size();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (missing > 0) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      std::string names;
      for (std::size_t v = 0; v < got.size(); ++v)
        if (!got[v]) names += (names.empty() ? "" : ", ") + id(v);
      throw BridgeError(period == 0 ? fmt::format("no UAV process joined for {} within {} s", names, timeout.count())
                                    : fmt::format("no report of period {} from {} within {} s", period, names, timeout.count()));
    }
    reports_.wait(deadline - now);
    reports_.take([&](const ReportMsg& msg) {
      // Late or duplicated reports (another period's) are ignored; so is a vehicle of another fleet.
      if (msg.period != period || msg.vehicle >= got.size() || got[msg.vehicle]) return;
      got[msg.vehicle] = account_of(msg);
      --missing;
    });
  }
  std::vector<sim::PeriodAccount> out;
  out.reserve(got.size());
  for (auto& a : got) out.push_back(std::move(*a));
  return out;
}

std::vector<sim::PeriodAccount> RemoteFleet::exchange(double t, const std::vector<sim::VehicleCommand>& commands) {
  ++period_;
  const TickOut tick(period_, t, commands);
  tick_.write(tick.msg);
  ClockMsg clock{};
  clock.clock = ros_time(t);
  clock_.write(clock);
  auto accounts = collect(period_, kPeriodTimeout);
  for (auto& a : accounts)
    if (a.arrival) a.arrival->time = t;
  return accounts;
}

}  // namespace ef::bridge
