// `eventfleet fleet SCENARIO` (cli.md, normative), `eventfleet ground SCENARIO` and `eventfleet uav
// SCENARIO --id X`: the mission of `run` as a fleet of processes on DDS (bridge/). `ground` is the Group
// System's process; `uav` one UAV's (its Individual System and its simulated vehicle); `fleet` starts one
// `uav` process per vehicle on this host, is the ground process itself, waits for them, and prints what
// `run` prints. Lock-step on the simulated clock: the same seed flies the same mission as `run`.
//
// DDS stays on this host unless CYCLONEDDS_URI says otherwise: without it, the processes use loopback
// only, unicast discovery, and up to 200 participants per host (Cyclone's MaxAutoParticipantIndex).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "app/commands.hpp"
#include "app/run_args.hpp"
#include "bridge/dds.hpp"
#include "bridge/remote_fleet.hpp"
#include "bridge/uav_process.hpp"
#include "core/error.hpp"
#include "scenario/crazyflies_file.hpp"
#include "scenario/load_scenario.hpp"
#include "server/station.hpp"
#include "server/web_server.hpp"

extern char** environ;

namespace ef::app {

namespace {

// Loopback only, no multicast, unicast discovery of the participants on this host.
constexpr const char* kHostOnlyConfig =
    "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>200</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery></Domain></CycloneDDS>";

void keep_to_this_host() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (!uri || !*uri) setenv("CYCLONEDDS_URI", kHostOnlyConfig, 1);
}

std::string new_session() {
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  return fmt::format("{}_{}", static_cast<long>(getpid()), static_cast<long long>(now % 1000000007));
}

struct Children {
  std::vector<pid_t> pids;
  ~Children() {
    for (pid_t p : pids) kill(p, SIGTERM);
    for (pid_t p : pids) waitpid(p, nullptr, 0);
  }
  // Waits for every child; the names of those that failed.
  std::vector<std::string> wait_all(const std::vector<std::string>& names) {
    std::vector<std::string> failed;
    for (std::size_t k = 0; k < pids.size(); ++k) {
      int status = 0;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      pid_t done = 0;
      while ((done = waitpid(pids[k], &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      if (done == 0) {
        kill(pids[k], SIGKILL);
        waitpid(pids[k], &status, 0);
        failed.push_back(names[k] + " (did not end)");
      } else if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGKILL || WTERMSIG(status) == SIGTERM)) {
        // Killed from outside: the mission went on without it (and with its successor, if one joined).
        std::cerr << "fleet: the process of " << names[k] << " was killed\n";
      } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        failed.push_back(names[k]);
      }
    }
    pids.clear();
    return failed;
  }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) - (q > 0 ? 1 : 0))];
}

// The lock-step's wall-clock figures, on stderr (they depend on the machine: never in a result).
void print_stats(const bridge::FleetStats& s) {
  std::cerr << fmt::format("fleet: {} control periods, round trip p50 {:.3f} ms, p99 {:.3f} ms; event to assignment "
                           "({} dispatches) p50 {:.3f} ms, p99 {:.3f} ms; {} unreachable, {} joined again\n",
                           s.round_trip.size(), 1e3 * percentile(s.round_trip, 0.5), 1e3 * percentile(s.round_trip, 0.99),
                           s.event_round_trip.size(), 1e3 * percentile(s.event_round_trip, 0.5),
                           1e3 * percentile(s.event_round_trip, 0.99), s.unreachable, s.rejoined);
}

// `ground --port`: the ground station's API and page on the fleet of processes (serve.cpp's, live: the
// mission runs until the operator stops the process).
void serve_fleet(const RunArgs& args, const server::ServerOptions& server_options, double speed, std::uint32_t domain,
                 const std::string& session) {
  server::StationOptions options;
  options.scenario_file = args.scenario;
  options.scenario_dir = std::filesystem::absolute(options.scenario_file).parent_path();
  options.speed = speed;
  if (args.policy == "lloyd") options.policy = sim::CoveragePolicy::lloyd;
  if (args.policy == "static") options.policy = sim::CoveragePolicy::static_;
  if (!server::is_loopback_host(server_options.host) && server_options.token.empty())
    throw InputError("--host: binding to " + server_options.host + " (not loopback) needs --token");
  options.fleet = [domain, session](const Scenario& sc) { return std::make_unique<bridge::RemoteFleet>(sc, domain, session); };
  server::Station station(options);
  server::WebServer web(station, server_options);
  std::cerr << "eventfleet ground: http://" << server_options.host << ":" << web.port() << "/" << std::endl;
  station.start();
  web.run(/*handle_signals=*/true);
  station.stop();
}

// The vehicle backend of `fleet` and `uav` (docs/fleet.md): the simulated vehicle, or Crazyflies behind
// Crazyswarm2's server, named in its crazyflies.yaml.
struct BackendArgs {
  std::string backend = "sim";
  std::string crazyflies;
  bool crazyswarm2() const { return backend == "crazyswarm2"; }
};

void add_backend_options(CLI::App* sub, BackendArgs& b) {
  sub->add_option("--backend", b.backend,
                  "the vehicles: sim (simulated, the default) or crazyswarm2 (Crazyflies through Crazyswarm2's server)")
      ->check(CLI::IsMember({"sim", "crazyswarm2"}));
  sub->add_option("--crazyflies", b.crazyflies, "with --backend crazyswarm2: Crazyswarm2's crazyflies.yaml (which Crazyflie flies which vehicle)");
}

// The Crazyflies file read and checked against the fleet (every vehicle has one), or none for `sim`.
std::optional<CrazyfliesFile> crazyflies_for(const BackendArgs& b, const Scenario& sc) {
  if (!b.crazyswarm2()) {
    if (!b.crazyflies.empty()) throw InputError("--crazyflies: only with --backend crazyswarm2");
    return std::nullopt;
  }
  if (b.crazyflies.empty()) throw InputError("--backend crazyswarm2: needs --crazyflies FILE (Crazyswarm2's crazyflies.yaml)");
  CrazyfliesFile file = load_crazyflies(b.crazyflies);
  for (std::size_t v = 0; v < sc.vehicles.size(); ++v) (void)file.for_vehicle(sc, v);
  if (file.pose_frequency && *file.pose_frequency < 50.0)
    std::cerr << fmt::format("{}: /<cf>/pose at {} Hz: the avoidance flies on poses that old; 100 Hz is best "
                             "(all.firmware_logging.default_topics.pose.frequency)\n", b.crazyflies, *file.pose_frequency);
  return file;
}

void fly_fleet(const RunArgs& args, bool spawn, const server::ServerOptions* serve = nullptr, double speed = 0.0,
               const BackendArgs& backend = {}) {
  if (args.scenario.empty()) throw InputError("SCENARIO: `fleet` and `ground` need a scenario file");
  const Scenario scenario = load_scenario(args.scenario);
  (void)crazyflies_for(backend, scenario);
  keep_to_this_host();
  const std::uint32_t domain = bridge::ros_domain_id();
  // The fleet's session (its DDS partition): EVENTFLEET_SESSION, or a new one for `fleet`, none for `ground`.
  std::string session = spawn ? new_session() : std::string();
  if (const char* s = std::getenv("EVENTFLEET_SESSION"); s && *s) session = s;
  Children children;
  std::vector<std::string> names;
  if (spawn) {
    const std::string self = "/proc/self/exe";
    for (const auto& v : scenario.vehicles) {
      std::vector<std::string> argv{"eventfleet", "uav", args.scenario, "--id", v.id, "--session", session};
      if (backend.crazyswarm2()) argv.insert(argv.end(), {"--backend", "crazyswarm2", "--crazyflies", backend.crazyflies});
      std::vector<char*> cargv;
      for (auto& a : argv) cargv.push_back(a.data());
      cargv.push_back(nullptr);
      pid_t pid = 0;
      if (posix_spawn(&pid, self.c_str(), nullptr, nullptr, cargv.data(), environ) != 0)
        throw bridge::BridgeError("cannot start the UAV process for " + v.id);
      children.pids.push_back(pid);
      names.push_back(v.id);
    }
  }
  if (serve) {
    serve_fleet(args, *serve, speed, domain, session);
    return;
  }
  auto stats = std::make_shared<bridge::FleetStats>();
  run_and_print(args, [&](const Scenario& sc) {
    auto remote = std::make_unique<bridge::RemoteFleet>(sc, domain, session, stats);
    remote->pace(speed);
    return remote;
  });
  if (!args.quiet) print_stats(*stats);
  if (spawn) {
    const auto failed = children.wait_all(names);
    if (!failed.empty()) {
      std::string list;
      for (const auto& f : failed) list += (list.empty() ? "" : ", ") + f;
      throw bridge::BridgeError("UAV processes that failed: " + list);
    }
  }
}

}  // namespace

void add_fleet_commands(CLI::App& root, int& exit_code) {
  auto fleet_args = std::make_shared<RunArgs>();
  auto fleet_backend = std::make_shared<BackendArgs>();
  auto* fleet = root.add_subcommand(
      "fleet", "the mission of `run` as processes on DDS: this one the Group System, one per UAV (started here)");
  fleet->add_option("scenario", fleet_args->scenario, "scenario file")->required();
  add_run_options(fleet, *fleet_args);
  add_backend_options(fleet, *fleet_backend);
  fleet->callback([fleet_args, fleet_backend, &exit_code] {
    // Real vehicles fly on wall time: the lock-step is paced at one simulated second a second.
    fly_fleet(*fleet_args, true, nullptr, fleet_backend->crazyswarm2() ? 1.0 : 0.0, *fleet_backend);
    exit_code = 0;
  });

  auto ground_args = std::make_shared<RunArgs>();
  struct GroundServe {
    std::optional<int> port;
    server::ServerOptions server;
    std::optional<double> speed;
  };
  auto serve = std::make_shared<GroundServe>();
  auto* ground = root.add_subcommand(
      "ground", "the Group System's process of a fleet on DDS: waits for one `eventfleet uav` per vehicle");
  ground->add_option("scenario", ground_args->scenario, "scenario file")->required();
  add_run_options(ground, *ground_args);
  ground->add_option("--port", serve->port, "serve the ground station's API and page on this port (as `serve`), live");
  ground->add_option("--host", serve->server.host, "with --port: the address to bind (non-loopback needs --token)");
  ground->add_option("--token", serve->server.token, "with --port: the secret every request must carry");
  ground->add_option("--speed", serve->speed,
                     "simulated seconds per wall second: with --port 1, 2, 5 or 10 (default 1); without, any (default 0: as "
                     "fast as the UAVs answer; 1: wall time, for real vehicles)");
  ground->callback([ground_args, serve, &exit_code] {
    if (serve->port) {
      if (*serve->port < 0 || *serve->port > 65535) throw InputError("--port: not a TCP port (0-65535)");
      serve->server.port = *serve->port;
    }
    const double speed = serve->speed.value_or(serve->port ? 1.0 : 0.0);
    if (!std::isfinite(speed) || speed < 0.0) throw InputError("--speed: must be a finite number >= 0");
    fly_fleet(*ground_args, false, serve->port ? &serve->server : nullptr, speed);
    exit_code = 0;
  });

  struct UavArgs {
    std::string scenario, id, session;
    BackendArgs backend;
  };
  auto uav_args = std::make_shared<UavArgs>();
  auto* uav = root.add_subcommand("uav", "one UAV's process of a fleet on DDS: its Individual System and vehicle");
  uav->add_option("scenario", uav_args->scenario, "scenario file")->required();
  uav->add_option("--id", uav_args->id, "the vehicle's id in the scenario's fleet")->required();
  uav->add_option("--session", uav_args->session, "the fleet's session (its DDS partition; `fleet` sets it)");
  add_backend_options(uav, uav_args->backend);
  uav->callback([uav_args, &exit_code] {
    const Scenario scenario = load_scenario(uav_args->scenario);
    const int index = scenario.vehicle_index(uav_args->id);
    if (index < 0) throw InputError(fmt::format("--id: no vehicle '{}' in the scenario's fleet", uav_args->id));
    const auto crazyflies = crazyflies_for(uav_args->backend, scenario);
    keep_to_this_host();
    bridge::UavProcessOptions options;
    if (crazyflies) options.crazyflie = crazyflies->for_vehicle(scenario, static_cast<std::size_t>(index)).name;
    options.domain = bridge::ros_domain_id();
    options.session = uav_args->session;
    const auto periods = bridge::run_uav_process(scenario, uav_args->id, options);
    std::cerr << "uav " << uav_args->id << ": " << periods << " control periods flown\n";
    exit_code = 0;
  });
}

}  // namespace ef::app
