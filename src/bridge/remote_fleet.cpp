// The ground process's side of a fleet of UAV processes (remote_fleet.hpp).
#include "bridge/remote_fleet.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include <fmt/format.h>

#include "bridge/topics.hpp"
#include "sim/local_fleet.hpp"

namespace ef::bridge {

namespace {
using SteadyClock = std::chrono::steady_clock;

// A UAV the ground cannot reach, to the Group System's side: down, as if its watchdog had landed it, where
// it was last seen, its link down until a new process joins for it.
sim::VehicleStatusReport unreachable(sim::VehicleStatusReport s) {
  s.airborne = false;
  s.landing_or_landed = true;
  s.link_up = false;
  s.verdict = control::SupervisorVerdict::landing;
  s.state.velocity = Vec3::Zero();
  s.has_goal = false;
  s.path.clear();
  s.distance_to_goal = 0.0;
  return s;
}
}  // namespace

RemoteFleet::RemoteFleet(const Scenario& sc, std::uint32_t domain, const std::string& session,
                         std::shared_ptr<FleetStats> stats)
    : sim::MirroredFleet(sim::vehicle_ids(sc), sim::vehicle_starts(sc), sim::kStepsPerControlPeriod),
      participant_(domain),
      tick_(participant_, &eventfleet_msgs_msg_dds__Tick__desc, kTickTopic, QosProfile::lock_step,
            session_partition(session)),
      clock_(participant_, &rosgraph_msgs_msg_dds__Clock__desc, kClockTopic, QosProfile::ros_default),
      reports_(participant_, &eventfleet_msgs_msg_dds__Report__desc, kReportTopic, QosProfile::lock_step,
               session_partition(session)),
      heartbeats_(participant_, &eventfleet_msgs_msg_dds__Heartbeat__desc, kHeartbeatTopic, QosProfile::heartbeat,
                  session_partition(session)),
      heartbeat_out_(participant_, &eventfleet_msgs_msg_dds__Heartbeat__desc, kHeartbeatTopic, QosProfile::heartbeat,
                     session_partition(session)),
      heartbeat_(heartbeat_period()),
      members_(size(), 1),
      rejoined_(size(), 0),
      heard_(size(), SteadyClock::now()),
      incarnation_(size(), 0),
      rejoined_incarnation_(size(), 0),
      beating_(size(), 0),
      stats_(std::move(stats)) {
  // Each UAV process says hello (a Report of period 0: its status before the first period) to the ground's
  // probes (Ticks of period 0) once it hears every other UAV (uav_process.cpp).
  const auto joined = collect(0, kJoinTimeout);
  for (std::size_t v = 0; v < joined.size(); ++v) set_mirror(v, joined[v].status);
  ground_beat_ = std::make_unique<Heartbeats>(heartbeat_out_, kGroundSender, 0, heartbeat_);
  std::fill(heard_.begin(), heard_.end(), SteadyClock::now());  // every UAV said hello just now
}

RemoteFleet::~RemoteFleet() {
  ground_beat_.reset();
  try {
    const TickOut end(kEndPeriod, 0, 0.0, {}, members_);
    tick_.write(end.msg);
  } catch (...) {
    // The UAV processes time out by themselves.
  }
}

void RemoteFleet::take_heartbeats() {
  const auto now = SteadyClock::now();
  heartbeats_.take([&](const HeartbeatMsg& msg) {
    // Only the member's own process counts: a new one for the same vehicle (a restart) beats too.
    if (msg.vehicle >= heard_.size() || msg.incarnation != incarnation_[msg.vehicle]) return;
    heard_[msg.vehicle] = now;
    beating_[msg.vehicle] = 1;
  });
}

// How long a member may stay unheard: 3 heartbeat periods; before its first heartbeat has come through
// (discovery of the heartbeat endpoints may lag on a loaded machine), at least 5 s since it joined.
std::chrono::nanoseconds RemoteFleet::silence_limit(std::size_t v) const {
  const std::chrono::nanoseconds beats = kMissedHeartbeats * heartbeat_;
  return beating_[v] ? beats : std::max<std::chrono::nanoseconds>(beats, std::chrono::seconds(5));
}

void RemoteFleet::lose(std::size_t v, double t) {
  members_[v] = 0;
  ++unreachable_count_;
  std::cerr << fmt::format("fleet: {} is unreachable at t = {:.2f} s (no heartbeat for {} periods); its work is handed on\n",
                           id(v), t, kMissedHeartbeats);
}

std::vector<sim::PeriodAccount> RemoteFleet::collect(std::uint64_t period, std::chrono::seconds timeout) {
  std::vector<std::optional<sim::PeriodAccount>> got(size());
  const auto deadline = SteadyClock::now() + timeout;
  const auto missing = [&] {
    std::size_t n = 0;
    for (std::size_t v = 0; v < got.size(); ++v) n += members_[v] && !got[v];
    return n;
  };
  while (missing() > 0) {
    const auto now = SteadyClock::now();
    if (now >= deadline) {
      std::string names;
      for (std::size_t v = 0; v < got.size(); ++v)
        if (members_[v] && !got[v]) names += (names.empty() ? "" : ", ") + id(v);
      throw BridgeError(period == 0 ? fmt::format("no UAV process joined for {} within {} s", names, timeout.count())
                                    : fmt::format("no report of period {} from {} within {} s", period, names, timeout.count()));
    }
    if (period == 0) {
      const TickOut probe(0, 0, 0.0, {}, members_);
      tick_.write(probe.msg);
    }
    reports_.wait(std::min<SteadyClock::duration>(deadline - now, period == 0 ? std::chrono::milliseconds(50) : heartbeat_));
    reports_.take([&](const ReportMsg& msg) {
      if (msg.vehicle >= got.size() || msg.incarnation == 0) return;  // not a vehicle of this fleet's processes
      const std::size_t v = msg.vehicle;
      // A new process for a vehicle out of the lock-step (its hello, period 0): it joins again.
      if (msg.period == 0 && period > 0 && !members_[v] && !rejoined_[v]) {
        rejoined_[v] = 1;
        rejoined_incarnation_[v] = msg.incarnation;
        ++rejoin_count_;
        std::cerr << fmt::format("fleet: {} joined again; in service once it is clear to take off\n", id(v));
        return;
      }
      // Late or duplicated reports (another period's, or a member's second) are ignored.
      if (msg.period != period || !members_[v] || got[v]) return;
      if (period == 0) {
        incarnation_[v] = msg.incarnation;  // its hello
      } else if (msg.incarnation != incarnation_[v]) {
        return;  // not the member's process
      }
      got[v] = account_of(msg);
    });
    if (period == 0) continue;  // joining: every vehicle is waited for
    take_heartbeats();
    // A member whose report is due and whose heartbeats stopped: the period again, without it.
    bool lost = false;
    for (std::size_t v = 0; v < got.size(); ++v)
      if (members_[v] && !got[v] && SteadyClock::now() - heard_[v] > silence_limit(v)) {
        lose(v, now_time_);
        lost = true;
      }
    if (lost) {
      ++revision_;
      const TickOut again(period, revision_, now_time_, commands_, members_);
      tick_.write(again.msg);
    }
  }
  std::vector<sim::PeriodAccount> out(got.size());
  for (std::size_t v = 0; v < got.size(); ++v) {
    if (got[v]) {
      out[v] = std::move(*got[v]);
      continue;
    }
    // Out of the lock-step: down where it was last seen; with a new process waiting, its link is up.
    out[v].status = unreachable(mirror(v));
    out[v].status.link_up = rejoined_[v] != 0;
  }
  return out;
}

void RemoteFleet::restart(std::size_t v, double altitude_z) {
  if (!rejoined_[v]) {
    MirroredFleet::restart(v, altitude_z);
    return;
  }
  // The new process's vehicle is put hovering where the one before it was last seen, and takes part from
  // the next period on.
  rejoined_[v] = 0;
  members_[v] = 1;
  incarnation_[v] = rejoined_incarnation_[v];
  beating_[v] = 0;  // judged again from its first heartbeat
  heard_[v] = SteadyClock::now();
  Vec3 p = mirror(v).state.position;
  p.z() = altitude_z;
  Goal at;
  at.vehicle = static_cast<int>(v);
  at.position = p;
  queue(sim::VehicleCommand{sim::VehicleCommand::Kind::place, static_cast<int>(v), at, altitude_z, 0, true});
  auto s = mirror(v);  // until its first report: hovering there
  s.airborne = true;
  s.landing_or_landed = false;
  s.link_up = true;
  s.verdict = control::SupervisorVerdict::nominal;
  s.state.position = p;
  set_mirror(v, s);
}

std::vector<sim::PeriodAccount> RemoteFleet::exchange(double t, const std::vector<sim::VehicleCommand>& commands) {
  if (pace_ > 0.0) {
    const auto at = std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(t / pace_));
    if (!pace_origin_) pace_origin_ = SteadyClock::now() - at;
    std::this_thread::sleep_until(*pace_origin_ + at);
  }
  ++period_;
  revision_ = 0;
  now_time_ = t;
  commands_ = commands;
  const auto sent = SteadyClock::now();
  const TickOut tick(period_, revision_, t, commands, members_);
  tick_.write(tick.msg);
  ClockMsg clock{};
  clock.clock = ros_time(t);
  clock_.write(clock);
  auto accounts = collect(period_, kPeriodTimeout);
  if (stats_) {
    const double trip = std::chrono::duration<double>(SteadyClock::now() - sent).count();
    stats_->round_trip.push_back(trip);
    const bool dispatch = std::any_of(commands.begin(), commands.end(), [](const sim::VehicleCommand& c) {
      return c.kind == sim::VehicleCommand::Kind::goal && c.goal.kind == Goal::Kind::event;
    });
    if (dispatch) stats_->event_round_trip.push_back(trip);
    stats_->unreachable = unreachable_count_;
    stats_->rejoined = rejoin_count_;
  }
  for (auto& a : accounts)
    if (a.arrival) a.arrival->time = t;
  return accounts;
}

}  // namespace ef::bridge
