// Commands and reports carry their control period (and a Tick its revision), so duplicated, late and
// reordered messages are harmless (issue: "Commands carry sequence numbers"). A fault-injecting relay in
// this test sits on the fleet's lock-step topics: it sends every Tick, Neighbour and Report it hears again
// at once (a duplicate), and again later, out of order, after a few others (a late one). The mission must
// still be `run`'s to the last digit.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <deque>
#include <memory>
#include <string>
#include <thread>
#include <variant>

#include <nlohmann/json.hpp>

#include "../cli/run_binary.hpp"
#include "fleet_test_support.hpp"
#include "bridge/dds.hpp"
#include "bridge/messages.hpp"
#include "bridge/topics.hpp"

using namespace ef;

namespace {

const std::string kSource = EVENTFLEET_SOURCE_DIR;




// A copy of a message, to send again later (the loaned sample is gone by then).
struct Copy {
  enum class Kind { tick, neighbour, report } kind = Kind::tick;
  std::uint64_t period = 0;
  std::uint32_t revision = 0;
  double time = 0.0;
  std::vector<sim::VehicleCommand> commands;
  std::vector<std::uint8_t> members;
  bridge::NeighbourMsg neighbour{};
  std::size_t vehicle = 0;
  std::uint64_t incarnation = 0;
  sim::PeriodAccount account;
};

}  // namespace

TEST(ChaosRelay, DuplicatedAndLateMessagesLeaveTheMissionUnchanged) {
  const std::string session = "chaos_" + std::to_string(::getpid());
  const std::string domain = std::to_string(100 + (::getpid() + 75) % 100);
  ::setenv("ROS_DOMAIN_ID", domain.c_str(), 1);
  test::keep_to_this_host();
  const std::string partition = bridge::session_partition(session);
  const std::size_t fleet_size = 8;
  bridge::Participant participant(bridge::ros_domain_id());
  using namespace bridge;
  Reader<TickMsg> tick_in(participant, &eventfleet_msgs_msg_dds__Tick__desc, kTickTopic, QosProfile::lock_step, partition);
  Writer<TickMsg> tick_out(participant, &eventfleet_msgs_msg_dds__Tick__desc, kTickTopic, QosProfile::lock_step, partition);
  Reader<NeighbourMsg> neighbour_in(participant, &eventfleet_msgs_msg_dds__Neighbour__desc, kNeighbourTopic,
                                    QosProfile::lock_step, partition);
  Writer<NeighbourMsg> neighbour_out(participant, &eventfleet_msgs_msg_dds__Neighbour__desc, kNeighbourTopic,
                                     QosProfile::lock_step, partition);
  Reader<ReportMsg> report_in(participant, &eventfleet_msgs_msg_dds__Report__desc, kReportTopic, QosProfile::lock_step, partition);
  Writer<ReportMsg> report_out(participant, &eventfleet_msgs_msg_dds__Report__desc, kReportTopic, QosProfile::lock_step, partition);

  std::atomic<bool> done{false};
  std::atomic<long> duplicated{0}, late{0}, ticks{0}, neighbours{0}, reports{0};
  std::deque<Copy> held;
  const auto send = [&](const Copy& c) {
    switch (c.kind) {
      case Copy::Kind::tick: {
        const TickOut t(c.period, c.revision, c.time, c.commands, c.members);
        tick_out.write(t.msg);
        break;
      }
      case Copy::Kind::neighbour: neighbour_out.write(c.neighbour); break;
      case Copy::Kind::report: {
        ReportOut r(c.period, c.vehicle, c.account);
        r.msg.incarnation = c.incarnation;  // a true copy, from the same process
        report_out.write(r.msg);
        break;
      }
    }
  };
  const auto relay = [&](Copy c) {
    send(c);  // a duplicate, at once
    ++duplicated;
    held.push_back(std::move(c));
    if (held.size() > 7) {  // a late one, after seven others
      send(held.front());
      held.pop_front();
      ++late;
    }
  };
  std::thread chaos([&] {
    const auto tick_self = tick_out.publication_handle(), neighbour_self = neighbour_out.publication_handle(),
               report_self = report_out.publication_handle();
    while (!done.load()) {
      report_in.wait(std::chrono::milliseconds(5));
      tick_in.take_with_info([&](const TickMsg& m, const dds_sample_info_t& info) {
        if (info.publication_handle == tick_self || m.period == kEndPeriod) return;
        Copy c;
        c.kind = Copy::Kind::tick;
        c.period = m.period;
        c.revision = m.revision;
        c.time = m.time;
        ++ticks;
        c.commands = commands_of(m, -1, fleet_size);
        c.members.assign(fleet_size, 0);
        for (std::size_t v = 0; v < fleet_size; ++v) c.members[v] = is_member(m, v) ? 1 : 0;
        relay(std::move(c));
      });
      neighbour_in.take_with_info([&](const NeighbourMsg& m, const dds_sample_info_t& info) {
        if (info.publication_handle == neighbour_self) return;
        Copy c;
        c.kind = Copy::Kind::neighbour;
        ++neighbours;
        c.neighbour = m;
        relay(std::move(c));
      });
      report_in.take_with_info([&](const ReportMsg& m, const dds_sample_info_t& info) {
        if (info.publication_handle == report_self) return;
        Copy c;
        c.kind = Copy::Kind::report;
        c.period = m.period;
        c.vehicle = m.vehicle;
        c.incarnation = m.incarnation;
        ++reports;
        c.account = account_of(m);
        relay(std::move(c));
      });
    }
  });

  const std::string sc = kSource + "/scenarios/multi-uav.yaml";
  const auto run = test::run_eventfleet("run " + sc + " --json --quiet --duration " + test::seconds(40, 15));
  const auto fleet = test::run_command("EVENTFLEET_SESSION=" + session + " EVENTFLEET_HEARTBEAT_PERIOD=2 " +
                                       EVENTFLEET_BINARY + " fleet " + sc + " --json --quiet --duration " + test::seconds(40, 15));
  done = true;
  chaos.join();
  ASSERT_EQ(run.status, 0) << run.err;
  ASSERT_EQ(fleet.status, 0) << fleet.err;
  // The relay heard the fleet: every period's Tick, eight Neighbours and eight Reports, and sent them again.
  // (The relay's readers may match the fleet's writers seconds into the mission on a loaded machine, so
  // it may hear only the later periods: a few hundred of each kind is plenty.)
  std::cerr << "relayed: " << ticks.load() << " Ticks, " << neighbours.load() << " Neighbours, " << reports.load()
            << " Reports; " << late.load() << " sent again late\n";
  EXPECT_GT(ticks.load(), 100);
  EXPECT_GT(neighbours.load(), 800);
  EXPECT_GT(reports.load(), 800);
  EXPECT_EQ(duplicated.load(), ticks.load() + neighbours.load() + reports.load());
  EXPECT_GT(late.load(), duplicated.load() - 10);
  EXPECT_EQ(test::without_timings(nlohmann::json::parse(run.out)).dump(), test::without_timings(nlohmann::json::parse(fleet.out)).dump());
}
