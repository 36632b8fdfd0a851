// One UAV as its own process (uav_process.hpp).
#include "bridge/uav_process.hpp"

#include <algorithm>
#include <atomic>
#include <iostream>
#include <chrono>
#include <optional>
#include <random>

#include <unistd.h>
#include <random>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "bridge/crazyflie_link.hpp"
#include "bridge/dds.hpp"
#include "bridge/heartbeats.hpp"
#include "bridge/messages.hpp"
#include "bridge/topics.hpp"
#include "core/error.hpp"
#include "core/frame.hpp"
#include "sim/local_fleet.hpp"
#include "sim/vehicle_node.hpp"

namespace ef::bridge {

namespace {
using SteadyClock = std::chrono::steady_clock;

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The vehicle's side of a period: a Crazyflie's newest pose before it (the last one again when none came:
// the state is as old as the last measurement), and the set-point after it.
struct VehicleSide {
  std::optional<CrazyflieLink>& cf;
  std::optional<PoseSample> last;
  void before(sim::VehicleNode& node, const std::string& id, double t) {
    if (!cf) return;
    if (auto p = cf->latest()) last = p;
    else if (SteadyClock::now() - cf->heard() > kPoseSilence)
      throw BridgeError(fmt::format("{}: no pose from the Crazyflie {} for {} ms: its process ends", id, cf->name(),
                                    kPoseSilence.count()));
    if (last) node.observe(last->position, last->attitude, last->stamp, t);
  }
  void after(const sim::VehicleNode& node) {
    if (cf && node.external_command()) cf->send(*node.external_command(), wall_seconds());
  }
};

// The ground fell silent (no Tick and no heartbeat of its own): the lock-step is over for this UAV. It holds
// where it is, lands once the silence has lasted land_after, flying on wall time (one control period every
// 10 ms) and publishing its pose, and ends once it is down.
template <class PublishPose>
[[noreturn]] void fail_safe(sim::VehicleNode& node, VehicleSide& side, PublishPose&& publish, const std::string& id, double t,
                            SteadyClock::time_point last_heard, std::chrono::nanoseconds land_after) {
  const auto since = [&] { return std::chrono::duration<double>(SteadyClock::now() - last_heard).count(); };
  std::cerr << fmt::format("{}: nothing from the ground for {:.2f} s: holding\n", id, since());
  node.hold();
  bool landing = false;
  auto next = SteadyClock::now();
  for (;;) {
    if (!landing && SteadyClock::now() - last_heard > land_after) {
      std::cerr << fmt::format("{}: nothing from the ground for {:.2f} s: landing\n", id, since());
      node.apply(sim::VehicleCommand{sim::VehicleCommand::Kind::land, static_cast<int>(node.vehicle()), Goal{}, 0.0, 0, true});
      landing = true;
    }
    side.before(node, id, t);
    const sim::PeriodAccount account = node.fly_alone(t, sim::kStepsPerControlPeriod);
    side.after(node);
    t += sim::kStepsPerControlPeriod * control::FlightStack::step_seconds;
    publish(account.status.state);
    if (landing && !account.status.airborne)
      throw BridgeError(fmt::format("{}: the ground fell silent; held, then landed", id));
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
}

// The mission is over: a Crazyflie is landed where it is before its set-points stop (without them its
// firmware's watchdog would stop its motors in the air), flying on wall time as fail_safe does.
template <class PublishPose>
void land_at_end(sim::VehicleNode& node, VehicleSide& side, PublishPose&& publish, const std::string& id, double t) {
  if (!side.cf || !node.status().airborne) return;
  std::cerr << fmt::format("{}: the mission is over: landing the Crazyflie {}\n", id, side.cf->name());
  node.apply(sim::VehicleCommand{sim::VehicleCommand::Kind::land, static_cast<int>(node.vehicle()), Goal{}, 0.0, 0, true});
  const double height = node.status().state.position.z();
  const auto deadline = SteadyClock::now() + std::chrono::duration_cast<SteadyClock::duration>(
                                                 std::chrono::duration<double>(height / individual::ExternalVehicle::landing_speed + 5.0));
  auto next = SteadyClock::now();
  while (node.status().airborne) {
    if (SteadyClock::now() > deadline)
      throw BridgeError(fmt::format("{}: the Crazyflie {} was not down {:.0f} s after the mission's end", id,
                                    side.cf->name(), height / individual::ExternalVehicle::landing_speed + 5.0));
    side.before(node, id, t);
    const sim::PeriodAccount account = node.fly_alone(t, sim::kStepsPerControlPeriod);
    side.after(node);
    t += sim::kStepsPerControlPeriod * control::FlightStack::step_seconds;
    publish(account.status.state);
    next += std::chrono::milliseconds(10);
    std::this_thread::sleep_until(next);
  }
}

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
  std::optional<CrazyflieLink> cf;
  if (!options.crazyflie.empty()) cf.emplace(participant, options.crazyflie);
  // rt/<id>/pose: this process's; with a Crazyflie of the vehicle's own name, that is its own pose topic.
  std::optional<Writer<PoseStampedMsg>> pose;
  if (!cf || cf->name() != id)
    pose.emplace(participant, &geometry_msgs_msg_dds__PoseStamped__desc, pose_topic(id), QosProfile::sensor_data);
  const auto publish_pose = [&](const VehicleState& s) {
    if (pose) pose->write(pose_msg(s, s.time));
  };

  sim::VehicleNode node(sc, vehicle, sim::mission_space(sc), sim::mission_avoidance(sc), cf.has_value());
  VehicleSide side{cf, std::nullopt};
  if (cf) {
    side.last = cf->first_pose(kJoinTimeout);
    if (!side.last)
      throw BridgeError(fmt::format("{}: no pose on /{}/pose within {} s (is Crazyswarm2's server running?)", id,
                                    cf->name(), kJoinTimeout.count()));
    const Vec3 start = to_flight(sc, sc.vehicles[vehicle].start);
    const double off = (side.last->position - start).norm();
    if (off > kStartTolerance)
      throw InputError(fmt::format("{}: the Crazyflie {} is at ({:.3f}, {:.3f}, {:.3f}), {:.2f} m from the vehicle's start "
                                   "({:.3f}, {:.3f}, {:.3f}): fly it there first (more than {} m off)",
                                   id, cf->name(), side.last->position.x(), side.last->position.y(),
                                   side.last->position.z(), off, start.x(), start.y(), start.z(), kStartTolerance));
    node.observe(side.last->position, side.last->attitude, side.last->stamp, 0.0);
  }

  Reader<HeartbeatMsg> ground_beats(participant, &eventfleet_msgs_msg_dds__Heartbeat__desc, kHeartbeatTopic,
                                    QosProfile::heartbeat, partition);
  // This process's incarnation: its heartbeats, hello and reports carry it, so that the ground tells it
  // from a process that ran for the same vehicle before (or runs after).
  const std::uint64_t drawn = (static_cast<std::uint64_t>(std::random_device{}()) << 32) ^ std::random_device{}() ^
                              static_cast<std::uint64_t>(::getpid());
  const std::uint64_t incarnation = drawn | 1u;  // never 0: "none" to the ground
  Heartbeats heartbeats(heartbeat_writer, static_cast<std::uint32_t>(vehicle), incarnation, beat);
  // Its watchdog on the ground: it holds after hearing nothing for hold_after, and lands after land_after
  // (0.5 s and 2 s, or longer where the heartbeat period is long).
  const std::chrono::nanoseconds hold_after = std::max<std::chrono::nanoseconds>(std::chrono::milliseconds(500), 2 * beat);
  const std::chrono::nanoseconds land_after = std::max<std::chrono::nanoseconds>(std::chrono::seconds(2), 8 * beat);
  auto ground_heard = SteadyClock::now();
  double last_time = 0.0;
  // Joining (period 0), with no trust in matched counts (another vendor's or a relay's readers count too):
  // it publishes its presence (a Neighbour of period 0) every 50 ms until its first period; once it has
  // heard every UAV's presence, it answers each of the ground's probes (Ticks of period 0) with its hello
  // (a Report of period 0). Whoever it heard, hears it: reliable delivery has begun both ways. A process
  // that joins a mission under way (a restart) hears Ticks of later periods instead, and says hello to
  // those, once a second, until a Tick names it a member.
  const auto join_deadline = SteadyClock::now() + kJoinTimeout;
  std::vector<std::uint8_t> present(fleet);
  std::vector<NeighbourMsg> early;  // Neighbour messages of a period taken while joining
  std::uint64_t early_period = 0;
  auto next_presence = SteadyClock::now();
  auto next_late_hello = SteadyClock::now();
  const auto say_hello = [&] {
    sim::PeriodAccount hello;
    hello.status = node.status();
    ReportOut joined(0, vehicle, hello);
    joined.msg.incarnation = incarnation;
    reports.write(joined.msg);
  };

  std::uint64_t period = 0, flown = 0;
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
      ground_beats.take([&](const HeartbeatMsg& msg) {
        if (msg.vehicle == kGroundSender) ground_heard = SteadyClock::now();
      });
      if (period == 0) {
        if (now >= next_presence) {
          to_neighbours.write(neighbour_msg(0, vehicle, std::nullopt));
          next_presence = now + std::chrono::milliseconds(50);
        }
        from_neighbours.take([&](const NeighbourMsg& msg) {
          if (msg.vehicle < fleet) present[msg.vehicle] = 1;
          // A faster UAV's message of the period this one is about to join, before it has its Tick: kept
          // for it (the latest period's only: a restarted process waits while the others fly on).
          if (msg.period == 0 || msg.period < early_period) return;
          if (msg.period > early_period) {
            early.clear();
            early_period = msg.period;
          }
          early.push_back(msg);
        });
        if (now > join_deadline)
          throw BridgeError(fmt::format("{}: not in a mission {} s after starting (is the ground process running?)", id,
                                        kJoinTimeout.count()));
      }
      if (period > 0 && SteadyClock::now() - ground_heard > hold_after)
        fail_safe(node, side, publish_pose, id, last_time + sim::kStepsPerControlPeriod * control::FlightStack::step_seconds,
                  ground_heard, land_after);
      if (period > 0 && now >= tick_deadline)
        throw BridgeError(fmt::format("{}: no Tick of period {} within {} s", id, period + 1, kPeriodTimeout.count()));
      ticks.wait(std::chrono::milliseconds(period == 0 ? 20 : 50));
      ticks.take([&](const TickMsg& msg) {
        if (msg.period == kEndPeriod) end = true;
        if (end || time) return;
        if (msg.period == 0) {  // the ground's probe while the fleet joins
          if (period == 0 && std::all_of(present.begin(), present.end(), [](std::uint8_t p) { return p != 0; })) say_hello();
          return;
        }
        if (msg.period <= period || (period > 0 && msg.period != period + 1)) return;
        if (!is_member(msg, vehicle)) {
          // Taken out of the lock-step (it was not heard in time): another process must take its place.
          if (period > 0) throw BridgeError(fmt::format("{}: the ground took this UAV out of the mission at period {}", id, msg.period));
          if (SteadyClock::now() >= next_late_hello) {  // joined a mission under way: not in service yet
            say_hello();
            next_late_hello = SteadyClock::now() + std::chrono::seconds(1);
          }
          return;
        }
        time = msg.time;
        last_time = msg.time;
        ground_heard = SteadyClock::now();
        period = msg.period;
        revision = msg.revision;
        commands = commands_of(msg, static_cast<int>(vehicle), fleet);
        for (std::size_t v = 0; v < fleet; ++v) member[v] = is_member(msg, v) ? 1 : 0;
      });
    }
    if (end) {
      land_at_end(node, side, publish_pose, id, last_time + sim::kStepsPerControlPeriod * control::FlightStack::step_seconds);
      return flown;
    }
    side.before(node, id, *time);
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
    const auto hear = [&](const NeighbourMsg& msg) {
      if (msg.period != period || msg.vehicle >= fleet || heard[msg.vehicle]) return;
      heard[msg.vehicle] = 1;
      if (msg.flying) flying.push_back(neighbour_of(msg));
    };
    for (const auto& msg : early) hear(msg);
    early.clear();
    const auto heard_deadline = SteadyClock::now() + kPeriodTimeout;
    while (missing() > 0) {
      const auto now = SteadyClock::now();
      // The ground can fall silent between the Ticks of a period: those that had this period's Tick wait
      // here for the messages of those that did not (they hold already, and send none). They hold too,
      // from this period on, instead of waiting out kPeriodTimeout with no set-point.
      ground_beats.take([&](const HeartbeatMsg& msg) {
        if (msg.vehicle == kGroundSender) ground_heard = SteadyClock::now();
      });
      if (now - ground_heard > hold_after) fail_safe(node, side, publish_pose, id, *time, ground_heard, land_after);
      if (now >= heard_deadline)
        throw BridgeError(fmt::format("{}: {} neighbour messages of period {} missing after {} s", id, missing(), period,
                                      kPeriodTimeout.count()));
      from_neighbours.wait(std::min<SteadyClock::duration>(heard_deadline - now, beat));
      from_neighbours.take(hear);
      ticks.take([&](const TickMsg& msg) {
        if (msg.period != period || msg.revision <= revision) return;
        ground_heard = SteadyClock::now();
        if (!is_member(msg, vehicle))
          throw BridgeError(fmt::format("{}: the ground took this UAV out of the mission at period {}", id, period));
        revision = msg.revision;
        for (std::size_t v = 0; v < fleet; ++v) member[v] = is_member(msg, v) ? 1 : 0;
      });
    }
    // Only the members' messages count (one taken out may have spoken first).
    std::erase_if(flying, [&](const avoidance::NeighbourMessage& m) { return !member[static_cast<std::size_t>(m.id)]; });
    const sim::PeriodAccount account = node.finish_period(*time, flying, sim::kStepsPerControlPeriod);
    side.after(node);
    ReportOut report(period, vehicle, account);
    report.msg.incarnation = incarnation;
    reports.write(report.msg);
    ++flown;
    heartbeats.finished(period);
    publish_pose(account.status.state);
  }
}

}  // namespace ef::bridge
