// `eventfleet run` (cli.md) without its printing: flies the scenario's mission to its end and returns the
// --json document; with `out`, writes what `run --out` writes (summary.json, trajectory.csv at 50 Hz,
// events.csv, the Fig. 8 snapshots and sheet, the waiting-time histogram); with `mcap`, records the
// mission into an MCAP file while it flies (commands/mcap_log.hpp, docs/mcap.md). The command line and
// the Python module both call it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "io/mcap/mcap_writer.hpp"
#include "sim/mission.hpp"

namespace ef::commands {

// Where the mission's Individual Systems are (sim/fleet_link.hpp); null: in this process.
using FleetFactory = std::function<std::unique_ptr<sim::FleetLink>(const Scenario&)>;

struct RunRequest {
  std::string policy = "paper";  // paper, lloyd or static
  std::string queue = "wait";    // wait or hold
  std::optional<double> duration;
  std::filesystem::path out;     // empty: no files; otherwise an existing folder (prepare_out_dir)
  std::filesystem::path mcap;    // empty: none; otherwise the MCAP file to write (replaced if it exists)
  io::mcap::Compression mcap_compression = io::mcap::Compression::zstd;
  std::ostream* progress = nullptr;  // a progress line every 2 s of wall time
  FleetFactory fleet;                // `eventfleet fleet`: one process per UAV
  int threads = 0;                   // the in-process fleet's (MissionOptions::threads); 0: every hardware thread
};

struct RunOutcome {
  nlohmann::json document;
  sim::MissionMetrics metrics;
  std::vector<sim::EventView> events;
  sim::BlockTimes times;
  double coverage_bound = 0.0;
  double simulated = 0.0;    // s
  double wall = 0.0;         // s
  std::size_t snapshots = 0; // written with `out`
  std::uint64_t mcap_messages = 0, mcap_bytes = 0;  // written with `mcap`
  double mcap_seconds = 0.0;  // wall time spent writing the MCAP file
};

// Throws InputError for a bad policy, queue or duration (naming --policy, --queue, --duration), and
// io::mcap::McapError naming --mcap when the MCAP file cannot be written (then none is left).
RunOutcome run_mission(const Scenario& scenario, const RunRequest& request);

}  // namespace ef::commands
