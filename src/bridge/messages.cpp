// The bridge's messages to and from the blocks' value types (messages.hpp).
#include "bridge/messages.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace ef::bridge {

namespace {

geometry_msgs_msg_dds__Point_ point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
geometry_msgs_msg_dds__Vector3_ vector(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 vec(const geometry_msgs_msg_dds__Point_& p) { return {p.x, p.y, p.z}; }
Vec3 vec(const geometry_msgs_msg_dds__Vector3_& p) { return {p.x, p.y, p.z}; }

eventfleet_msgs_msg_dds__VehicleCommand_ command_msg(const sim::VehicleCommand& c) {
  eventfleet_msgs_msg_dds__VehicleCommand_ m{};
  m.vehicle = static_cast<std::uint32_t>(c.vehicle);
  m.kind = static_cast<std::uint8_t>(c.kind);
  m.goal_kind = static_cast<std::uint8_t>(c.goal.kind);
  m.event = c.goal.event;
  m.position = point(c.goal.position);
  m.has_hover = c.goal.hover.has_value();
  m.hover = point(c.goal.hover.value_or(Vec3::Zero()));
  m.value = c.value;
  m.rotor = c.rotor;
  m.up = c.up;
  return m;
}

sim::VehicleCommand command_of(const eventfleet_msgs_msg_dds__VehicleCommand_& m, std::size_t fleet_size) {
  if (m.vehicle >= fleet_size || m.kind > 5 || m.goal_kind > 2)
    throw BridgeError("a vehicle command names no vehicle of the fleet, or no kind");
  sim::VehicleCommand c;
  c.kind = static_cast<sim::VehicleCommand::Kind>(m.kind);
  c.vehicle = static_cast<int>(m.vehicle);
  c.goal.vehicle = c.vehicle;
  c.goal.kind = static_cast<Goal::Kind>(m.goal_kind);
  c.goal.event = m.event;
  c.goal.position = vec(m.position);
  if (m.has_hover) c.goal.hover = vec(m.hover);
  c.value = m.value;
  c.rotor = m.rotor;
  c.up = m.up;
  if (!c.goal.position.allFinite() || !std::isfinite(c.value) || (c.kind == sim::VehicleCommand::Kind::rotor && (c.rotor < 1 || c.rotor > 4)))
    throw BridgeError("a vehicle command holds a non-finite number or no rotor 1-4");
  return c;
}

eventfleet_msgs_msg_dds__FlightState_ state_msg(const VehicleState& s) {
  eventfleet_msgs_msg_dds__FlightState_ m{};
  m.time = s.time;
  m.position = point(s.position);
  m.velocity = vector(s.velocity);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m.attitude[3 * r + c] = s.attitude(r, c);
  m.body_rates = vector(s.body_rates);
  return m;
}

VehicleState state_of(const eventfleet_msgs_msg_dds__FlightState_& m, int vehicle) {
  VehicleState s;
  s.vehicle = vehicle;
  s.time = m.time;
  s.position = vec(m.position);
  s.velocity = vec(m.velocity);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s.attitude(r, c) = m.attitude[3 * r + c];
  s.body_rates = vec(m.body_rates);
  return s;
}

template <class Seq, class T>
void point_to(Seq& seq, std::vector<T>& storage) {
  seq._maximum = seq._length = static_cast<std::uint32_t>(storage.size());
  seq._buffer = storage.data();
  seq._release = false;
}

template <class Seq>
std::vector<Vec3> points_of(const Seq& seq) {
  std::vector<Vec3> out;
  out.reserve(seq._length);
  for (std::uint32_t k = 0; k < seq._length; ++k) out.push_back(vec(seq._buffer[k]));
  return out;
}

}  // namespace

TickOut::TickOut(std::uint64_t period, std::uint32_t revision, double time, const std::vector<sim::VehicleCommand>& cs,
                 const std::vector<std::uint8_t>& take_part) {
  for (const auto& c : cs) commands.push_back(command_msg(c));
  for (std::size_t v = 0; v < take_part.size(); ++v)
    if (take_part[v]) members.push_back(static_cast<std::uint32_t>(v));
  msg.period = period;
  msg.revision = revision;
  msg.time = time;
  point_to(msg.commands, commands);
  point_to(msg.members, members);
}

bool is_member(const TickMsg& msg, std::size_t vehicle) {
  for (std::uint32_t k = 0; k < msg.members._length; ++k)
    if (msg.members._buffer[k] == vehicle) return true;
  return false;
}

std::size_t member_count(const TickMsg& msg) { return msg.members._length; }

std::vector<sim::VehicleCommand> commands_of(const TickMsg& msg, int vehicle, std::size_t fleet_size) {
  std::vector<sim::VehicleCommand> out;
  for (std::uint32_t k = 0; k < msg.commands._length; ++k) {
    const auto& m = msg.commands._buffer[k];
    if (vehicle >= 0 && m.vehicle != static_cast<std::uint32_t>(vehicle)) continue;
    out.push_back(command_of(m, fleet_size));
  }
  return out;
}

NeighbourMsg neighbour_msg(std::uint64_t period, std::size_t vehicle, const std::optional<avoidance::NeighbourMessage>& m) {
  NeighbourMsg out{};
  out.period = period;
  out.vehicle = static_cast<std::uint32_t>(vehicle);
  out.flying = m.has_value();
  if (!m) return out;
  out.state = state_msg(m->state);
  out.reference.position = point(m->reference.position);
  out.reference.velocity = vector(m->reference.velocity);
  out.reference.acceleration = vector(m->reference.acceleration);
  out.reference.yaw = m->reference.yaw;
  out.reference.velocity_command = m->reference.velocity_command;
  out.passive = m->passive;
  out.has_command = m->command.has_value();
  out.command = vector(m->command.value_or(Vec3::Zero()));
  return out;
}

avoidance::NeighbourMessage neighbour_of(const NeighbourMsg& msg) {
  avoidance::NeighbourMessage m;
  m.id = static_cast<int>(msg.vehicle);
  m.state = state_of(msg.state, m.id);
  m.reference.position = vec(msg.reference.position);
  m.reference.velocity = vec(msg.reference.velocity);
  m.reference.acceleration = vec(msg.reference.acceleration);
  m.reference.yaw = msg.reference.yaw;
  m.reference.velocity_command = msg.reference.velocity_command;
  m.passive = msg.passive;
  if (msg.has_command) m.command = vec(msg.command);
  if (!m.state.position.allFinite() || !m.state.velocity.allFinite() || !m.reference.position.allFinite() ||
      !m.reference.velocity.allFinite() || !m.reference.acceleration.allFinite())
    throw BridgeError("a neighbour message holds a non-finite number");
  return m;
}

ReportOut::ReportOut(std::uint64_t period, std::size_t vehicle, const sim::PeriodAccount& a) {
  msg.period = period;
  msg.vehicle = static_cast<std::uint32_t>(vehicle);
  goal_paths.resize(a.goals.size());
  for (std::size_t k = 0; k < a.goals.size(); ++k) {
    const auto& g = a.goals[k];
    eventfleet_msgs_msg_dds__GoalOutcome_ m{};
    m.goal = command_msg(sim::VehicleCommand{sim::VehicleCommand::Kind::goal, g.goal.vehicle, g.goal, 0.0, 0, true});
    m.planned = g.planned;
    m.same_flight = g.same_flight;
    m.start = point(g.from);
    for (const Vec3& p : g.path) goal_paths[k].push_back(point(p));
    point_to(m.path, goal_paths[k]);
    goals.push_back(m);
  }
  point_to(msg.goals, goals);
  msg.flying = a.flying;
  msg.changed = a.changed;
  msg.arrived = a.arrival.has_value();
  msg.arrival_event = a.arrival ? a.arrival->event : -1;
  msg.arrival_position = point(a.arrival ? a.arrival->position : Vec3::Zero());
  for (const Vec3& p : a.steps) steps.push_back(point(p));
  point_to(msg.steps, steps);
  const auto& s = a.status;
  msg.status.state = state_msg(s.state);
  msg.status.airborne = s.airborne;
  msg.status.landing_or_landed = s.landing_or_landed;
  msg.status.link_up = s.link_up;
  msg.status.degraded = s.degraded;
  msg.status.verdict = static_cast<std::uint8_t>(s.verdict);
  msg.status.has_goal = s.has_goal;
  msg.status.goal = command_msg(sim::VehicleCommand{sim::VehicleCommand::Kind::goal, s.goal.vehicle < 0 ? static_cast<int>(vehicle) : s.goal.vehicle, s.goal, 0.0, 0, true});
  msg.status.distance_to_goal = s.distance_to_goal;
  msg.status.planning_failures = s.planning_failures;
  for (const Vec3& p : s.path) path.push_back(point(p));
  point_to(msg.status.path, path);
}

sim::PeriodAccount account_of(const ReportMsg& msg) {
  sim::PeriodAccount a;
  const auto vehicle = static_cast<int>(msg.vehicle);
  for (std::uint32_t k = 0; k < msg.goals._length; ++k) {
    const auto& m = msg.goals._buffer[k];
    sim::GoalOutcome g;
    g.goal = command_of(m.goal, msg.vehicle + 1u).goal;
    g.planned = m.planned;
    g.same_flight = m.same_flight;
    g.from = vec(m.start);
    g.path = points_of(m.path);
    a.goals.push_back(std::move(g));
  }
  a.flying = msg.flying;
  a.changed = msg.changed;
  if (msg.arrived) a.arrival = Arrival{vehicle, msg.arrival_event, 0.0, vec(msg.arrival_position)};
  a.steps = points_of(msg.steps);
  auto& s = a.status;
  s.state = state_of(msg.status.state, vehicle);
  s.airborne = msg.status.airborne;
  s.landing_or_landed = msg.status.landing_or_landed;
  s.link_up = msg.status.link_up;
  s.degraded = msg.status.degraded;
  if (msg.status.verdict > 3) throw BridgeError("a report holds no supervisor verdict");
  s.verdict = static_cast<control::SupervisorVerdict>(msg.status.verdict);
  s.has_goal = msg.status.has_goal;
  s.goal = command_of(msg.status.goal, msg.vehicle + 1u).goal;
  if (!s.has_goal) s.goal = Goal{};
  s.distance_to_goal = msg.status.distance_to_goal;
  s.planning_failures = msg.status.planning_failures;
  s.path = points_of(msg.status.path);
  return a;
}

builtin_interfaces_msg_dds__Time_ ros_time(double seconds) {
  const auto ns = static_cast<std::int64_t>(std::llround(seconds * 1e9));
  return {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
}

PoseStampedMsg pose_msg(const VehicleState& state, double time) {
  static char frame[] = "world";
  PoseStampedMsg m{};
  m.header.stamp = ros_time(time);
  m.header.frame_id = frame;
  m.pose.position = point(state.position);
  const Eigen::Quaterniond q(state.attitude);
  m.pose.orientation = {q.x(), q.y(), q.z(), q.w()};
  return m;
}

}  // namespace ef::bridge
