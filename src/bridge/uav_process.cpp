// One UAV as its own process (uav_process.hpp).
#include "bridge/uav_process.hpp"

#include <atomic>
#include <chrono>
#include <optional>
#include <random>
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

namespace {
using SteadyClock = std::chrono::steady_clock;

// Heartbeats from a thread of their own, every period, until stopped.
class Heartbeats {
 public:
  Heartbeats(Writer<HeartbeatMsg>& writer, std::size_t vehicle, std::chrono::nanoseconds period)
      : thread_([this, &writer, vehicle, period] {
          HeartbeatMsg msg{};
          msg.vehicle = static_cast<std::uint32_t>(vehicle);
          msg.incarnation = std::random_device{}();
          while (!stop_.load()) {
            msg.period = finished_.load();
            try {
              writer.write(msg);
            } catch (const BridgeError&) {
              // The next one may pass; the ground judges by their absence.
            }
            std::this_thread::sleep_for(period);
          }
        }) {}
  ~Heartbeats() {
    stop_ = true;
    thread_.join();
  }
  void finished(std::uint64_t period) { finished_ = period; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> finished_{0};
  std::thread thread_;
};
}  // namespace

std::uint64_t run_uav_process(const Scenario& sc, const std::string& id, const UavProcessOptions& options) {
  const int index = sc.vehicle_index(id);
  if (index < 0) throw InputError(fmt::format("--id: no vehicle '{}' in the scenario's fleet", id));
  const auto vehicle = static_cast<std::size_t>(index);
  const std::size_t fleet = sc.vehicles.size();
  const std::string partition = session_partition(options.session);
  const auto beat = heartbeat_period();

  Participant participant(options.domain);
  Reader<TickMsg> ticks(participant, &eventfleet_msgs_msg_dds__Tick__desc, kTickTopic, QosProfile::lock_step, partition);
  Writer<NeighbourMsg> to_neighbours(participant, &eventfleet_msgs_msg_dds__Neighbour__desc, kNeighbourTopic,
                                     QosProfile::lock_step, partition);
  Reader<NeighbourMsg> from_neighbours(participant, &eventfleet_msgs_msg_dds__Neighbour__desc, kNeighbourTopic,
                                       QosProfile::lock_step, partition);
  Writer<ReportMsg> reports(participant, &eventfleet_msgs_msg_dds__Report__desc, kReportTopic, QosProfile::lock_step, partition);
  Writer<HeartbeatMsg> heartbeat_writer(participant, &eventfleet_msgs_msg_dds__Heartbeat__desc, kHeartbeatTopic,
                                        QosProfile::heartbeat, partition);
  Writer<PoseStampedMsg> pose(participant, &geometry_msgs_msg_dds__PoseStamped__desc, pose_topic(id), QosProfile::sensor_data);

  sim::VehicleNode node(sc, vehicle, sim::mission_space(sc), sim::mission_avoidance(sc));

  // Join: the ground's Tick writer and Report reader, and every UAV's Neighbour reader and writer (its own
  // among them) are matched, so that nothing of the first period is lost. A process that joins a mission
  // under way (a restart) finds fewer: it waits for the ground alone, then for its place in a Tick.
  const auto deadline = SteadyClock::now() + kJoinTimeout;
  const int peers = static_cast<int>(fleet);
  std::optional<SteadyClock::time_point> ground_seen;
  for (;;) {
    const auto now = SteadyClock::now();
    if (!ground_seen && ticks.matched() >= 1 && reports.matched() >= 1) ground_seen = now;
    const bool all = to_neighbours.matched() >= peers && from_neighbours.matched() >= peers;
    if (ground_seen && (all || now > *ground_seen + std::chrono::seconds(10))) break;
    if (now > deadline)
      throw BridgeError(fmt::format("{}: no ground process appeared within {} s", id, kJoinTimeout.count()));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  Heartbeats heartbeats(heartbeat_writer, vehicle, beat);
  {
    sim::PeriodAccount hello;
    hello.status = node.status();
    const ReportOut joined(0, vehicle, hello);
    reports.write(joined.msg);
  }

  std::uint64_t period = 0;
  std::vector<avoidance::NeighbourMessage> flying;
  std::vector<std::uint8_t> heard(fleet), member(fleet);
  for (;;) {
    // The next Tick it takes part in (an older one, duplicated or late, is ignored). The first after
    // joining may be any period.
    std::optional<double> time;
    std::vector<sim::VehicleCommand> commands;
    std::uint32_t revision = 0;
    bool end = false;
    const auto tick_deadline = SteadyClock::now() + kPeriodTimeout;
    while (!time && !end) {
      const auto now = SteadyClock::now();
      if (now >= tick_deadline)
        throw BridgeError(fmt::format("{}: no Tick of period {} within {} s", id, period + 1, kPeriodTimeout.count()));
      ticks.wait(tick_deadline - now);
      ticks.take([&](const TickMsg& msg) {
        if (msg.period == kEndPeriod) end = true;
        if (end || time || msg.period <= period || (period > 0 && msg.period != period + 1)) return;
        if (!is_member(msg, vehicle)) {
          // Taken out of the lock-step (it was not heard in time): another process must take its place.
          if (period > 0) throw BridgeError(fmt::format("{}: the ground took this UAV out of the mission at period {}", id, msg.period));
          return;  // joined again: not in service yet
        }
        time = msg.time;
        period = msg.period;
        revision = msg.revision;
        commands = commands_of(msg, static_cast<int>(vehicle), fleet);
        for (std::size_t v = 0; v < fleet; ++v) member[v] = is_member(msg, v) ? 1 : 0;
      });
    }
    if (end) return period;
    for (const auto& c : commands) node.apply(c);
    const auto mine = node.begin_period();
    to_neighbours.write(neighbour_msg(period, vehicle, mine));

    // Every member's message of this period (its own comes back too). A Tick of this period with a higher
    // revision takes out a member that stopped answering.
    flying.clear();
    std::fill(heard.begin(), heard.end(), 0);
    const auto missing = [&] {
      std::size_t n = 0;
      for (std::size_t v = 0; v < fleet; ++v) n += member[v] && !heard[v];
      return n;
    };
    const auto heard_deadline = SteadyClock::now() + kPeriodTimeout;
    while (missing() > 0) {
      const auto now = SteadyClock::now();
      if (now >= heard_deadline)
        throw BridgeError(fmt::format("{}: {} neighbour messages of period {} missing after {} s", id, missing(), period,
                                      kPeriodTimeout.count()));
      from_neighbours.wait(std::min<SteadyClock::duration>(heard_deadline - now, beat));
      from_neighbours.take([&](const NeighbourMsg& msg) {
        if (msg.period != period || msg.vehicle >= fleet || heard[msg.vehicle]) return;
        heard[msg.vehicle] = 1;
        if (msg.flying) flying.push_back(neighbour_of(msg));
      });
      ticks.take([&](const TickMsg& msg) {
        if (msg.period != period || msg.revision <= revision) return;
        if (!is_member(msg, vehicle))
          throw BridgeError(fmt::format("{}: the ground took this UAV out of the mission at period {}", id, period));
        revision = msg.revision;
        for (std::size_t v = 0; v < fleet; ++v) member[v] = is_member(msg, v) ? 1 : 0;
      });
    }
    // Only the members' messages count (one taken out may have spoken first).
    std::erase_if(flying, [&](const avoidance::NeighbourMessage& m) { return !member[static_cast<std::size_t>(m.id)]; });
    const sim::PeriodAccount account = node.finish_period(*time, flying, sim::kStepsPerControlPeriod);
    const ReportOut report(period, vehicle, account);
    reports.write(report.msg);
    heartbeats.finished(period);
    pose.write(pose_msg(account.status.state, account.status.state.time));
  }
}

}  // namespace ef::bridge
