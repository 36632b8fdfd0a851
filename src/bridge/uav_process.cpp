// One UAV as its own process (uav_process.hpp).
#include "bridge/uav_process.hpp"

#include <chrono>
#include <optional>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "bridge/dds.hpp"
#include "bridge/messages.hpp"
#include "bridge/topics.hpp"
#include "core/error.hpp"
#include "sim/local_fleet.hpp"
#include "sim/vehicle_node.hpp"

namespace ef::bridge {

std::uint64_t run_uav_process(const Scenario& sc, const std::string& id, const UavProcessOptions& options) {
  const int index = sc.vehicle_index(id);
  if (index < 0) throw InputError(fmt::format("--id: no vehicle '{}' in the scenario's fleet", id));
  const auto vehicle = static_cast<std::size_t>(index);
  const std::size_t fleet = sc.vehicles.size();
  const std::string partition = session_partition(options.session);

  Participant participant(options.domain);
  Reader<TickMsg> ticks(participant, &eventfleet_msgs_msg_dds__Tick__desc, kTickTopic, QosProfile::lock_step, partition);
  Writer<NeighbourMsg> to_neighbours(participant, &eventfleet_msgs_msg_dds__Neighbour__desc, kNeighbourTopic,
                                     QosProfile::lock_step, partition);
  Reader<NeighbourMsg> from_neighbours(participant, &eventfleet_msgs_msg_dds__Neighbour__desc, kNeighbourTopic,
                                       QosProfile::lock_step, partition);
  Writer<ReportMsg> reports(participant, &eventfleet_msgs_msg_dds__Report__desc, kReportTopic, QosProfile::lock_step, partition);
  Writer<PoseStampedMsg> pose(participant, &geometry_msgs_msg_dds__PoseStamped__desc, pose_topic(id), QosProfile::sensor_data);

  sim::VehicleNode node(sc, vehicle, sim::mission_space(sc), sim::mission_avoidance(sc));

  // Join: the ground's Tick writer and Report reader, and every UAV's Neighbour reader and writer (its own
  // among them) are matched, so that nothing of the first period is lost.
  const auto deadline = std::chrono::steady_clock::now() + kJoinTimeout;
  const int peers = static_cast<int>(fleet);
  while (ticks.matched() < 1 || reports.matched() < 1 || to_neighbours.matched() < peers ||
         from_neighbours.matched() < peers) {
    if (std::chrono::steady_clock::now() > deadline)
      throw BridgeError(fmt::format("{}: the ground process and {} UAV processes did not all appear within {} s", id,
                                    fleet, kJoinTimeout.count()));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  {
    sim::PeriodAccount hello;
    hello.status = node.status();
    const ReportOut joined(0, vehicle, hello);
    reports.write(joined.msg);
  }

  std::uint64_t period = 0;
  std::vector<avoidance::NeighbourMessage> flying;
  std::vector<std::uint8_t> heard(fleet);
  for (;;) {
    // The next Tick (an older one, duplicated or late, is ignored).
    std::optional<double> time;
    std::vector<sim::VehicleCommand> commands;
    bool end = false;
    const auto tick_deadline = std::chrono::steady_clock::now() + kPeriodTimeout;
    while (!time && !end) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= tick_deadline)
        throw BridgeError(fmt::format("{}: no Tick of period {} within {} s", id, period + 1, kPeriodTimeout.count()));
      ticks.wait(tick_deadline - now);
      ticks.take([&](const TickMsg& msg) {
        if (msg.period == kEndPeriod) end = true;
        if (end || time || msg.period != period + 1) return;
        time = msg.time;
        commands = commands_of(msg, static_cast<int>(vehicle), fleet);
      });
    }
    if (end) return period;
    ++period;
    for (const auto& c : commands) node.apply(c);
    const auto mine = node.begin_period();
    to_neighbours.write(neighbour_msg(period, vehicle, mine));

    // Every UAV's message of this period (its own comes back too).
    flying.clear();
    std::fill(heard.begin(), heard.end(), 0);
    std::size_t missing = fleet;
    const auto heard_deadline = std::chrono::steady_clock::now() + kPeriodTimeout;
    while (missing > 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= heard_deadline)
        throw BridgeError(fmt::format("{}: {} of {} neighbour messages of period {} missing after {} s", id, missing,
                                      fleet, period, kPeriodTimeout.count()));
      from_neighbours.wait(heard_deadline - now);
      from_neighbours.take([&](const NeighbourMsg& msg) {
        if (msg.period != period || msg.vehicle >= fleet || heard[msg.vehicle]) return;
        heard[msg.vehicle] = 1;
        --missing;
        if (msg.flying) flying.push_back(neighbour_of(msg));
      });
    }
    const sim::PeriodAccount account = node.finish_period(*time, flying, sim::kStepsPerControlPeriod);
    const ReportOut report(period, vehicle, account);
    reports.write(report.msg);
    pose.write(pose_msg(account.status.state, account.status.state.time));
  }
}

}  // namespace ef::bridge
