// The ground station's state: one live ef::sim::Mission, the clock that drives it (paused, x1 ... x10,
// as fast as possible), the operator's controls, and the JSON API of cli.md (`GET /api/state`,
// `POST /api/events`). No networking here: the web server (web_server.cpp) hands requests in and
// takes frames out, so everything in this file is testable on its own.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario.hpp"
#include "server/codec.hpp"
#include "sim/mission.hpp"

namespace ef::server {

// Limits of the issue: request bodies up to 64 KiB, 20 events per second per client.
inline constexpr std::size_t kMaxBodyBytes = 64 * 1024;
inline constexpr int kEventsPerSecond = 20;

struct StationOptions {
  std::filesystem::path scenario_file;
  std::filesystem::path scenario_dir;  // `load` picks files from here only
  double speed = 1.0;                  // simulated seconds per wall second; 0 = as fast as possible
  bool paused = false;
  sim::CoveragePolicy policy = sim::CoveragePolicy::paper;
  // Where the Individual Systems are (`eventfleet ground --port`: one process per UAV over DDS); null:
  // in this process. A fleet of processes flies one mission: reset and load are refused (409).
  std::function<std::unique_ptr<sim::FleetLink>(const Scenario&)> fleet;
};

struct HttpRequest {
  std::string method;
  std::string path;    // without the query string
  std::string body;
  std::string client;  // the remote address: the key of the rate limit
};

struct HttpReply {
  int status = 200;
  std::string body;  // JSON
};

// What the broadcaster sends, taken in one piece under the station's lock.
struct Frame {
  std::uint64_t generation = 0;  // changes on reset and load: clients then need a new scenario message
  double time = 0.0;
  bool paused = false;
  double speed = 1.0;
  bool finished = false;
  std::string error;  // the last simulation failure, if any (the clock is paused then)
  std::vector<sim::VehicleView> vehicles;
  std::vector<sim::EventView> events;
  sim::MissionMetrics metrics;
  // The regions, shared with the station until they change: a frame takes them without a copy (at 1000 x
  // 1000 cells and M = 3 a copy is 12 MB, and was most of a frame's cost under the lock).
  std::shared_ptr<const sim::RegionsView> shared_regions;
  std::vector<std::string> log;  // event-log lines since the previous frame
  std::shared_ptr<const Scenario> scenario;  // the scenario of `generation`

  const sim::RegionsView& regions() const {
    static const sim::RegionsView none{};
    return shared_regions ? *shared_regions : none;
  }
};

// The speeds the page offers (issue 6): x1, x2, x5, x10 and as fast as possible (0).
bool is_offered_speed(double speed);

class Station {
 public:
  // Loads the scenario (throws InputError) and builds the mission. The clock does not run until start().
  explicit Station(StationOptions options);
  ~Station();
  Station(const Station&) = delete;
  Station& operator=(const Station&) = delete;

  void start();  // the simulation thread
  void stop();

  // /api/* requests. Never throws: bad requests get 4xx and change nothing.
  HttpReply handle(const HttpRequest& request);

  // The normative `GET /api/state` document plus the product's extra keys.
  nlohmann::json state_json() const;
  // Everything static about the loaded scenario that the page draws: grid, obstacles, density.
  nlohmann::json scenario_json() const;
  // The frame for the broadcasters; moves the pending event-log lines into it. While the clock runs, this
  // is the frame it published last (at most kPublishPeriod plus one hold old, regions included), so that
  // the broadcaster never waits for a simulation step nor computes the regions under the lock (at 1000
  // UAVs a group tick with its re-coverage, or the regions, can take a few hundred milliseconds);
  // without the clock (tests), it is taken now.
  Frame frame();

  std::uint64_t generation() const;
  std::shared_ptr<const Scenario> scenario() const;
  // Sorted names of the scenario files `load` accepts.
  std::vector<std::string> scenario_files() const;

  // Test hook: advances the simulation by `seconds` now, whatever the clock says.
  void advance(double seconds);

 private:
  HttpReply post_event(const HttpRequest& request);
  HttpReply post_control(const HttpRequest& request);
  void rebuild(std::shared_ptr<const Scenario> scenario);  // under mutex_
  void collect_log();                                      // under mutex_
  Frame snapshot() const;                                  // under mutex_: clock, vehicles, events, metrics
  Frame take_frame();                                      // under mutex_: snapshot, regions, log lines
  void publish();                                          // under mutex_: take_frame() for frame()
  void run_clock();

  StationOptions options_;
  mutable std::mutex mutex_;
  std::shared_ptr<const Scenario> scenario_;
  std::unique_ptr<sim::Mission> mission_;
  std::uint64_t generation_ = 1;
  // The mission's regions as last taken, and the generation and version they are of.
  std::shared_ptr<const sim::RegionsView> regions_;
  std::uint64_t regions_generation_ = 0;
  // When they were taken last, and what computing them cost then (take_frame rations them by it).
  std::chrono::steady_clock::time_point regions_taken_at_{};
  std::chrono::steady_clock::duration regions_cost_{};
  bool paused_ = false;
  double speed_ = 1.0;
  std::string error_;
  RateLimiter events_limit_;
  std::map<int, int> logged_stage_;  // event id -> the last stage written to the log
  std::vector<std::string> log_;
  // The frame the clock published last, and the log lines taken with frames that no one took yet.
  mutable std::mutex published_mutex_;  // after mutex_ where both are held
  std::optional<Frame> published_;
  std::vector<std::string> published_log_;
  std::chrono::steady_clock::time_point published_at_{};

  std::atomic<bool> running_{false};
  std::thread clock_;
};

}  // namespace ef::server
