// An Individual System whose vehicle flies elsewhere (individual/external_vehicle.hpp, the Crazyswarm2
// backend): what it measures of the vehicle, what it sends it, and its landing, against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "individual/external_vehicle.hpp"
#include "individual/individual_system.hpp"
#include "sim/local_fleet.hpp"
#include "sim/vehicle_node.hpp"
#include "scenario/load_scenario.hpp"

using namespace ef;
using individual::ExternalVehicle;

TEST(ExternalVehicle, VelocityIsTheLowPassOfThePoseDifferences) {
  // Poses along p(t) = p0 + v t every 10 ms: each difference is v exactly, and the low-pass with
  // alpha = dt / (tau + dt) leaves (1 - alpha)^k of v after k of them.
  const Vec3 p0(1.0, 2.0, 1.0), v(0.5, -0.25, 0.125);
  ExternalVehicle x(p0);
  const double dt = 0.01, alpha = dt / (ExternalVehicle::velocity_time_constant + dt);
  for (int k = 0; k <= 20; ++k) {
    x.observe(p0 + v * (k * dt), Eigen::Matrix3d::Identity(), 100.0 + k * dt);
    const Vec3 expected = v * (1.0 - std::pow(1.0 - alpha, k));
    EXPECT_LT((x.state(0, 0.0).velocity - expected).norm(), 1e-12) << "after " << k << " differences";
  }
  EXPECT_EQ(x.state(3, 7.5).position, p0 + v * 0.2);
  EXPECT_EQ(x.state(3, 7.5).time, 7.5);
  EXPECT_EQ(x.state(3, 7.5).vehicle, 3);
  // A pose not newer than the last: its position is taken, the velocity is not touched.
  const Vec3 before = x.state(0, 0.0).velocity;
  x.observe(Vec3(1.5, 2.0, 1.0), Eigen::Matrix3d::Identity(), 100.0);
  EXPECT_EQ(x.state(0, 0.0).velocity, before);
  EXPECT_EQ(x.state(0, 0.0).position, Vec3(1.5, 2.0, 1.0));
}

TEST(ExternalVehicle, LandsStraightDownAndThenSendsNothing) {
  ExternalVehicle x(Vec3(1.0, 1.0, 1.2));
  Setpoint flying;
  flying.position = {2.0, 2.0, 1.0};
  EXPECT_EQ(x.command(flying, 0.0)->position, flying.position);
  x.land(10.0);
  EXPECT_EQ(x.mode(), ExternalVehicle::Mode::landing);
  const auto at11 = x.command(flying, 11.0);
  ASSERT_TRUE(at11);
  EXPECT_EQ(at11->position, Vec3(1.0, 1.0, 1.2 - 0.3));
  EXPECT_EQ(at11->velocity, Vec3(0.0, 0.0, -0.3));
  const auto at15 = x.command(flying, 15.0);  // 1.2 m at 0.3 m/s: down at 14 s
  EXPECT_EQ(at15->position, Vec3(1.0, 1.0, 0.0));
  EXPECT_EQ(at15->velocity, Vec3::Zero());
  x.observe(Vec3(1.0, 1.0, 0.05), Eigen::Matrix3d::Identity(), 1.0);
  EXPECT_EQ(x.mode(), ExternalVehicle::Mode::landing);
  x.observe(Vec3(1.0, 1.0, 0.02), Eigen::Matrix3d::Identity(), 1.1);
  EXPECT_EQ(x.mode(), ExternalVehicle::Mode::landed);
  EXPECT_FALSE(x.command(flying, 16.0));
  EXPECT_EQ(x.state(0, 16.0).velocity, Vec3::Zero());
  x.take_off();
  EXPECT_EQ(x.command(flying, 17.0)->position, flying.position);
}

namespace {
const char* const kPair = R"(version: 1
domain: {bounds: [[0, 5], [0, 5]], cells: [50, 50], altitude: 1.0}
demand: [{uavs: 1, rate: 0.02, density: uniform}]
fleet: {vehicles: [{id: uav1, start: [1, 1]}, {id: uav2, start: [3, 1]}]}
)";
}  // namespace

TEST(ExternalVehicle, TheNodeFliesOnWhatItMeasuresAndHandsItsSetPointOn) {
  const Scenario sc = parse_scenario(kPair, "pair.yaml", ".");
  sim::VehicleNode node(sc, 0, sim::mission_space(sc), sim::mission_avoidance(sc), /*external=*/true);
  const Goal g{0, Vec3(1.0, 4.0, 1.0), Goal::Kind::coverage, -1, std::nullopt};
  node.apply(sim::VehicleCommand{sim::VehicleCommand::Kind::goal, 0, g, 0.0, 0, true});
  // Measured 0.1 m further along y than the start, 10 ms later.
  node.observe(Vec3(1.0, 1.0, 1.0), Eigen::Matrix3d::Identity(), 50.0, 0.0);
  node.observe(Vec3(1.0, 1.1, 1.0), Eigen::Matrix3d::Identity(), 50.01, 0.01);
  const auto mine = node.begin_period();
  ASSERT_TRUE(mine);
  EXPECT_EQ(mine->state.position, Vec3(1.0, 1.1, 1.0));
  const auto account = node.finish_period(0.01, std::vector<avoidance::NeighbourMessage>{*mine}, 10);
  // Nothing simulated: the steps go from the last measurement to this one in ten equal parts.
  ASSERT_EQ(account.steps.size(), 10u);
  for (int s = 1; s <= 10; ++s) EXPECT_LT((account.steps[s - 1] - Vec3(1.0, 1.0 + 0.01 * s, 1.0)).norm(), 1e-15) << s;
  EXPECT_EQ(account.status.state.position, Vec3(1.0, 1.1, 1.0));
  // The set-point sent: towards the goal (+y), in the frame of the measurement.
  ASSERT_TRUE(node.external_command());
  EXPECT_GE(node.external_command()->position.y(), 1.1 - 1e-9);
  // Half a second on, flying as measured along the path: the set-point leads it towards the goal.
  for (int k = 2; k <= 50; ++k) {
    const double t = 0.01 * k;
    node.observe(Vec3(1.0, 1.0 + 0.1 * k * k * 0.01, 1.0), Eigen::Matrix3d::Identity(), 50.0 + t, t);
    const auto m = node.begin_period();
    (void)node.finish_period(t, std::vector<avoidance::NeighbourMessage>{*m}, 10);
  }
  const auto& sent = node.external_command();
  ASSERT_TRUE(sent);
  EXPECT_GT(sent->velocity.y(), 0.1);
  EXPECT_LT(std::abs(sent->velocity.x()), 1e-9);
  // Its link down (a fault): nothing goes out.
  node.apply(sim::VehicleCommand{sim::VehicleCommand::Kind::link, 0, Goal{}, 0.0, 0, false});
  const auto again = node.begin_period();
  (void)node.finish_period(0.51, std::vector<avoidance::NeighbourMessage>{*again}, 10);
  EXPECT_FALSE(node.external_command());
}
