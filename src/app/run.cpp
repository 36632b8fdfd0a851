// `eventfleet run [SCENARIO] [--json] [--out DIR] [--policy paper|lloyd|static] [--mcap FILE]` (cli.md,
// docs/mcap.md): the main job.
// The whole architecture serves the scenario's events with the full fleet simulation; without SCENARIO
// it runs the built-in reproduction of the paper's Fig. 8 (scenarios/paper-fig8.yaml, embedded at build time).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/builtin_scenarios.hpp"
#include "app/commands.hpp"
#include "app/run_args.hpp"
#include "core/error.hpp"
#include "scenario/load_scenario.hpp"
#include "commands/run_mission.hpp"

namespace ef::app {

namespace {

io::mcap::Compression compression_from_name(const std::string& name) {
  if (name == "lz4") return io::mcap::Compression::lz4;
  if (name == "none") return io::mcap::Compression::none;
  if (name == "zstd") return io::mcap::Compression::zstd;
  throw InputError(fmt::format("--mcap-compression: '{}' is not one of zstd, lz4, none", name));
}

}  // namespace

void run_and_print(const RunArgs& args, const commands::FleetFactory& fleet) {
  const bool builtin = args.scenario.empty();
  const Scenario scenario =
      builtin ? parse_scenario(builtin_scenario("paper-fig8"), "built-in:paper-fig8.yaml",
                               std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "scenarios")
              : load_scenario(args.scenario);
  if (args.duration && !(*args.duration > 0.0 && std::isfinite(*args.duration)))
    throw InputError(fmt::format("--duration: {} is not a positive number of seconds", *args.duration));
  std::filesystem::path out_dir = args.out;
  if (out_dir.empty() && builtin) out_dir = "out/run";
  if (!out_dir.empty()) prepare_out_dir(out_dir);  // before the mission runs, not after

  commands::RunRequest request;
  request.policy = args.policy;
  request.queue = args.queue;
  request.duration = args.duration;
  request.out = out_dir;
  request.mcap = args.mcap;
  request.mcap_compression = compression_from_name(args.mcap_compression);
  request.progress = args.quiet ? nullptr : &std::cerr;
  request.fleet = fleet;
  request.threads = args.threads;
  const commands::RunOutcome outcome = commands::run_mission(scenario, request);
  const auto& metrics = outcome.metrics;
  const auto& events = outcome.events;
  const bool figures = !out_dir.empty();
  const std::string text = outcome.document.dump(2) + "\n";

  if (args.json) {
    std::cout << text;
  } else {
    std::cout << fmt::format("{} ({} UAVs, policy {}, queue {}): {:.1f} s simulated in {:.1f} s ({:.1f}x real time)\n",
                             scenario.name.empty() ? scenario.source : scenario.name, scenario.vehicles.size(),
                             args.policy, args.queue, outcome.simulated, outcome.wall, metrics.real_time_factor);
    std::cout << fmt::format("  events: {} generated, {} served, {} unserved\n", metrics.generated, metrics.served,
                             metrics.unserved);
    std::cout << fmt::format("  waiting time: mean {:.2f} s, p95 {:.2f} s (coverage bound {:.2f} s)\n",
                             metrics.mean_waiting_time, metrics.p95_waiting_time, outcome.coverage_bound);
    std::cout << fmt::format("  separation: min {:.3f} m, {} samples below {} m; distance flown {:.1f} m\n",
                             metrics.min_separation, metrics.separation_violations, scenario.vehicle.separation,
                             metrics.distance_flown);
    std::map<std::string, int> reasons;
    for (const auto& e : events)
      if (!e.served) reasons[e.reason] += 1;
    for (const auto& [reason, count] : reasons) std::cout << fmt::format("  unserved ({}): {}\n", count, reason);
    const auto& t = outcome.times;
    std::cout << fmt::format(
        "  wall time by block: dynamics {:.2f} s, following {:.2f} s, avoidance {:.2f} s, planning {:.2f} s, "
        "coverage {:.2f} s ({} descent batches), dispatch {:.2f} s, metrics {:.2f} s\n",
        t.dynamics, t.following, t.avoidance, t.planning, t.coverage, t.recoverage_calls, t.dispatch, t.metrics);
    if (figures)
      std::cout << fmt::format("  wrote summary.json, trajectory.csv, events.csv, fig8.png/.svg, {} snapshots and "
                               "waiting_time_histogram.png/.svg to {}\n",
                               outcome.snapshots, out_dir.string());
    if (!args.mcap.empty())
      std::cout << fmt::format("  wrote {} messages ({:.2f} MB, {} chunks) to {} in {:.2f} s\n", outcome.mcap_messages,
                               static_cast<double>(outcome.mcap_bytes) / 1e6,
                               args.mcap_compression == "none" ? "uncompressed" : args.mcap_compression, args.mcap,
                               outcome.mcap_seconds);
  }
}

void add_run_options(CLI::App* sub, RunArgs& a) {
  auto* args = &a;
  sub->add_flag("--json", args->json, "print the result as one JSON document");
  sub->add_option("--out", args->out, "write summary.json, trajectory.csv, events.csv and the figures here");
  sub->add_option("--policy", args->policy, "coverage policy between events")
      ->check(CLI::IsMember({"paper", "lloyd", "static"}));
  sub->add_option("--queue", args->queue,
                  "an event short of free UAVs: wait until enough are free (default), or hold the free ones now")
      ->check(CLI::IsMember({"hold", "wait"}));
  sub->add_option("--duration", args->duration, "simulated seconds (overrides the scenario's duration)");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  sub->add_option("--mcap", args->mcap,
                  "write every pose, goal, event, assignment and the regions to an MCAP file (zstd chunks; docs/mcap.md)")
      ->type_name("FILE");
  sub->add_option("--mcap-compression", args->mcap_compression, "the MCAP file's chunk compression (default zstd)")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
  sub->add_option("--threads", args->threads,
                  "threads that step the flight stacks (0, the default: one per hardware thread for fleets of 400 "
                  "UAVs or more, else one; the result is the same for any)")
      ->check(CLI::NonNegativeNumber);
}

void add_run_command(CLI::App& root, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  auto* sub = root.add_subcommand("run", "the main job: serve the scenario's events with the whole fleet simulated "
                                         "(without SCENARIO: the paper's Fig. 8)");
  sub->add_option("scenario", args->scenario, "scenario file (default: the built-in paper-fig8)");
  add_run_options(sub, *args);
  sub->callback([args, &exit_code] {
    run_and_print(*args, nullptr);
    exit_code = 0;
  });
}

}  // namespace ef::app
