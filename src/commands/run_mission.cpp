// `eventfleet run` (cli.md) without its printing: the mission to its end, with the Fig. 8 snapshots,
// and the document; --out's files (summary.json, trajectory.csv, events.csv, the snapshots, fig8 and the
// waiting-time histogram); --mcap's log. See run_mission.hpp.
#include "commands/run_mission.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <system_error>

#include <fmt/format.h>

#include "commands/mcap_log.hpp"
#include "core/error.hpp"
#include "io/mission_figure.hpp"
#include "sim/run_document.hpp"

namespace ef::commands {

namespace {

io::SnapshotUav::Status snapshot_status(sim::VehicleStatus s) {
  switch (s) {
    case sim::VehicleStatus::free: return io::SnapshotUav::Status::free;
    case sim::VehicleStatus::assigned: return io::SnapshotUav::Status::assigned;
    case sim::VehicleStatus::serving: return io::SnapshotUav::Status::serving;
    case sim::VehicleStatus::failed: return io::SnapshotUav::Status::failed;
  }
  return io::SnapshotUav::Status::free;
}

// An MCAP failure as the command line names it.
[[noreturn]] void mcap_failed(const io::mcap::McapError& e) { throw io::mcap::McapError(fmt::format("--mcap: {}", e.what())); }

}  // namespace

RunOutcome run_mission(const Scenario& scenario, const RunRequest& request) {
  constexpr int kMcapSteps = 5;  // records per 0.1 s step (50 Hz)
  if (request.duration && !(*request.duration > 0.0 && std::isfinite(*request.duration)))
    throw InputError(fmt::format("--duration: {} is not a positive number of seconds", *request.duration));
  sim::MissionOptions options;
  const auto policy = group::policy_from_name(request.policy);
  if (!policy) throw InputError(fmt::format("--policy: '{}' is not one of paper, lloyd, static", request.policy));
  if (request.queue != "wait" && request.queue != "hold")
    throw InputError(fmt::format("--queue: '{}' is not one of wait, hold", request.queue));
  options.policy = *policy;
  options.hold_partial = request.queue == "hold";
  options.record_trajectory = !request.out.empty();
  options.record_flights = true;  // for the summary's wait_breakdown
  options.duration = request.duration;
  if (request.threads < 0) throw InputError("--threads: must be a whole number >= 0 (0: automatic)");
  options.threads = request.threads;
  sim::Mission mission(scenario, options, request.fleet ? request.fleet(scenario) : nullptr);
  const int dims = scenario.domain.dims;

  // The MCAP log, opened before the mission flies so that a bad path fails at once. It records at
  // 50 Hz: the 0.1 s steps below are flown as five of 0.02 s, the same physics steps (advance() runs
  // whole 1 ms steps and stops at the mission's end either way), so the results do not change.
  std::optional<McapLog> log;
  auto record = [&] {
    try {
      log->record(mission);
    } catch (const io::mcap::McapError& e) {
      mcap_failed(e);
    }
  };
  if (!request.mcap.empty()) {
    std::error_code ec;
    if (std::filesystem::is_directory(request.mcap, ec))
      throw io::mcap::McapError(fmt::format("--mcap: '{}' is a directory", request.mcap.string()));
    try {
      log.emplace(request.mcap, mission, request.mcap_compression);
    } catch (const io::mcap::McapError& e) {
      mcap_failed(e);
    }
    record();
  }

  // The Fig. 8 snapshots: one whenever the fleet's assignment changes (a dispatch, an arrival, a
  // re-coverage) and one when the free UAVs have settled on their targets; at most kMaxSnapshots.
  constexpr std::size_t kMaxSnapshots = 24;
  std::vector<io::MissionSnapshot> snapshots;
  std::string last_signature;
  bool settled_shot = false;
  auto take_snapshot = [&](const std::string& caption) {
    io::MissionSnapshot s;
    s.time = mission.time();
    s.caption = caption;
    const auto regions = mission.regions();
    if (!regions.owner.empty()) s.owner = regions.owner[0];
    for (const auto& v : mission.vehicles()) s.uavs.push_back({v.id, v.position, v.path, snapshot_status(v.status)});
    for (const auto& e : mission.events())
      if (!e.done || (e.served && e.waiting_time && mission.time() - (e.time + *e.waiting_time) < 0.15))
        s.events.push_back({e.position, e.uavs, e.served});
    snapshots.push_back(std::move(s));
  };
  auto signature = [&] {
    std::string sig;
    for (const auto& v : mission.vehicles())
      sig += fmt::format("{}:{:.3f},{:.3f};", static_cast<int>(v.status), v.goal[0], v.goal[1]);
    return sig;
  };

  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  bool progress_shown = false;
  const bool figures = !request.out.empty();
  while (!mission.finished()) {
    if (figures && snapshots.size() < kMaxSnapshots) {
      const std::string sig = signature();
      if (sig != last_signature) {
        take_snapshot(fmt::format("t = {:.1f} s", mission.time()));
        last_signature = sig;
        settled_shot = false;
      } else if (!settled_shot) {
        bool settled = true;
        for (const auto& v : mission.vehicles())
          if (v.status == sim::VehicleStatus::free && (v.position - v.goal).norm() > scenario.vehicle.arrival_radius)
            settled = false;
        if (settled) {
          take_snapshot(fmt::format("t = {:.1f} s, settled", mission.time()));
          settled_shot = true;
        }
      }
    }
    if (log) {
      static_assert(kMcapSteps * McapLog::kPosePeriod > 0.0999 && kMcapSteps * McapLog::kPosePeriod < 0.1001);
      for (int k = 0; k < kMcapSteps && !mission.finished(); ++k) {
        mission.advance(McapLog::kPosePeriod);
        record();
      }
    } else {
      mission.advance(0.1);
    }
    const auto now = std::chrono::steady_clock::now();
    if (request.progress && std::chrono::duration<double>(now - last_progress).count() >= 2.0) {
      const auto m = mission.metrics();
      *request.progress << fmt::format("\rrun: t = {:.0f} s, events served {}/{}, queued {}, {:.1f}x real time   ",
                                       mission.time(), m.served, m.generated, m.queued, m.real_time_factor)
                        << std::flush;
      last_progress = now;
      progress_shown = true;
    }
  }
  if (progress_shown) *request.progress << "\n";
  if (figures && snapshots.size() < kMaxSnapshots) take_snapshot(fmt::format("t = {:.1f} s, end", mission.time()));
  if (log) {
    try {
      log->close();
    } catch (const io::mcap::McapError& e) {
      mcap_failed(e);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  RunOutcome outcome;
  outcome.document = sim::run_document(mission, request.policy, request.queue);
  outcome.metrics = mission.metrics();
  outcome.events = mission.events();
  outcome.times = mission.block_times();
  outcome.coverage_bound = mission.coverage_bound();
  outcome.simulated = mission.time();
  outcome.wall = wall;
  outcome.snapshots = snapshots.size();
  if (log) {
    outcome.mcap_messages = log->messages();
    outcome.mcap_bytes = log->bytes();
    outcome.mcap_seconds = log->seconds();
  }
  const auto& events = outcome.events;
  const std::string text = outcome.document.dump(2) + "\n";

  if (figures) {
    std::ofstream(request.out / "summary.json") << text;
    {
      std::ofstream csv(request.out / "trajectory.csv");
      csv << "t,id,x,y,z\n";
      for (const auto& s : mission.trajectory())
        csv << fmt::format("{:.3f},{},{:.6f},{:.6f},{:.6f}\n", s.time, scenario.vehicles[static_cast<std::size_t>(s.vehicle)].id,
                           s.position[0], s.position[1], s.position[2]);
    }
    {
      std::ofstream csv(request.out / "events.csv");
      csv << "id,time,x,y,z,uavs,source,vehicles,served,waiting_time,reason\n";
      for (const auto& e : events) {
        std::string vehicles;
        for (const auto& v : e.vehicles) vehicles += (vehicles.empty() ? "" : " ") + v;
        std::string reason = e.reason;
        std::replace(reason.begin(), reason.end(), '"', '\'');
        csv << fmt::format("{},{:.3f},{:.6f},{:.6f},{:.6f},{},{},{},{},{},\"{}\"\n", e.id, e.time, e.position[0],
                           e.position[1], e.position[2], e.uavs, e.source, vehicles, e.served ? "true" : "false",
                           e.waiting_time ? fmt::format("{:.3f}", *e.waiting_time) : std::string(), reason);
      }
    }
    if (dims >= 2) {
      for (std::size_t k = 0; k < snapshots.size(); ++k)
        io::write_snapshot(request.out / fmt::format("snapshot_{:02d}", k + 1), scenario.grid, snapshots[k]);
      // The sheet: six panels like the paper's Fig. 8 (evenly chosen when there are more).
      std::vector<io::MissionSnapshot> sheet;
      const std::size_t n = snapshots.size();
      if (n <= 6) {
        sheet = snapshots;
      } else {
        for (std::size_t k = 0; k < 6; ++k) sheet.push_back(snapshots[k * (n - 1) / 5]);
      }
      io::write_snapshot_sheet(request.out / "fig8", scenario.grid, sheet, 3);
    }
    std::vector<double> waits;
    for (const auto& e : events)
      if (e.waiting_time) waits.push_back(*e.waiting_time);
    io::write_histogram(request.out / "waiting_time_histogram", waits,
                        fmt::format("{}: waiting time of {} served events ({})", scenario.name, waits.size(), request.policy),
                        "waiting time (s)");
  }
  return outcome;
}

}  // namespace ef::commands
