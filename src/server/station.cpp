// The ground station's state and JSON API (see station.hpp).
#include "server/station.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <iostream>
#include <set>

#include "core/error.hpp"
#include "scenario/load_scenario.hpp"
#include "server/state_json.hpp"

namespace ef::server {

namespace {

using json = nlohmann::json;

HttpReply error_reply(int status, const std::string& reason) { return {status, json{{"error", reason}}.dump()}; }

// How far the clock may fall behind (in wall seconds of simulated work) before it drops the rest:
// a fleet too large for real time then runs slower instead of stalling the server.
constexpr double kMaxLagWall = 0.25;
// Simulated seconds per step of the "as fast as possible" clock; the lock is released between steps.
constexpr double kFastChunk = 0.05;
// The longest the clock holds the lock at a time (wall), in steps of kHoldStep simulated seconds: the
// broadcaster takes its 10-20 frames a second in between, even from a fleet (1000 UAVs, say) that
// simulates slower than real time. Without it one hold lasted kMaxLagWall of work or more, and at 1000
// UAVs the page got 3.5 frames a second (5.3 with it, both on a loaded two-core machine).
constexpr auto kMaxHold = std::chrono::milliseconds(30);
constexpr double kHoldStep = 0.01;
// How often the clock publishes a frame for the broadcaster (station.hpp, frame()): the page's top rate
// is 20 Hz.
constexpr auto kPublishPeriod = std::chrono::milliseconds(40);
// The mission's duration in a live session (simulated seconds: about 30 years).
constexpr double kLiveDuration = 1e9;

std::vector<std::string> list_scenarios(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return names;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file(ec)) continue;
    const auto ext = entry.path().extension().string();
    if (ext == ".yaml" || ext == ".yml") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

bool is_offered_speed(double speed) {
  return speed == 0.0 || speed == 1.0 || speed == 2.0 || speed == 5.0 || speed == 10.0;
}

Station::Station(StationOptions options)
    : options_(std::move(options)), events_limit_(kEventsPerSecond, std::chrono::seconds(1)) {
  if (!is_offered_speed(options_.speed))
    throw InputError(fmt::format("--speed: {} is not one of 1, 2, 5, 10 or 0 (as fast as possible)", options_.speed));
  paused_ = options_.paused;
  speed_ = options_.speed;
  auto scenario = std::make_shared<const Scenario>(load_scenario(options_.scenario_file));
  std::lock_guard lock(mutex_);
  rebuild(std::move(scenario));
}

Station::~Station() { stop(); }

void Station::rebuild(std::shared_ptr<const Scenario> scenario) {
  sim::MissionOptions mission_options;
  mission_options.policy = options_.policy;
  mission_options.record_trajectory = false;  // a live session may run for hours
  // A live session runs until the operator stops it: without this the mission closes once its
  // scripted events are done (or at the scenario's duration), and the operator's events would wait
  // for ever. Scripted and Poisson events still come as the scenario says.
  mission_options.duration = kLiveDuration;
  mission_ = std::make_unique<sim::Mission>(*scenario, mission_options, options_.fleet ? options_.fleet(*scenario) : nullptr);
  scenario_ = std::move(scenario);
  ++generation_;
  {
    std::lock_guard published(published_mutex_);
    published_.reset();  // of the scenario before
  }
  error_.clear();
  logged_stage_.clear();
  log_.push_back(fmt::format("t=0.0 s: scenario '{}' loaded ({} UAVs)", scenario_->name.empty() ? scenario_->source : scenario_->name,
                             scenario_->vehicles.size()));
}

void Station::start() {
  if (running_.exchange(true)) return;
  clock_ = std::thread([this] { run_clock(); });
}

void Station::stop() {
  if (!running_.exchange(false)) return;
  if (clock_.joinable()) clock_.join();
}

void Station::run_clock() {
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  double debt = 0.0;  // simulated seconds the clock owes the mission
  while (running_) {
    bool fast = false;
    {
      std::lock_guard lock(mutex_);
      const auto now = Clock::now();
      const double wall = std::chrono::duration<double>(now - last).count();
      last = now;
      if (paused_ || !error_.empty()) {
        debt = 0.0;
      } else {
        try {
          if (speed_ > 0.0) {
            debt = std::min(debt + speed_ * wall, speed_ * kMaxLagWall);
            const auto hold_end = now + kMaxHold;
            while (debt > 0.0 && Clock::now() < hold_end) {
              const double before = mission_->time();
              mission_->advance(std::min(debt, kHoldStep));
              const double done = mission_->time() - before;
              debt -= done;
              if (!(done > 0.0)) break;  // less than one physics step owed, or the mission closed
            }
          } else {
            fast = true;
            mission_->advance(kFastChunk);
          }
        } catch (const std::exception& e) {
          error_ = e.what();
          paused_ = true;
          std::cerr << "serve: simulation stopped: " << error_ << "\n";
        }
      }
      if (Clock::now() - published_at_ >= kPublishPeriod) publish();
    }
    if (fast)
      std::this_thread::yield();
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Station::advance(double seconds) {
  std::lock_guard lock(mutex_);
  mission_->advance(seconds);
}

std::uint64_t Station::generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

std::shared_ptr<const Scenario> Station::scenario() const {
  std::lock_guard lock(mutex_);
  return scenario_;
}

std::vector<std::string> Station::scenario_files() const { return list_scenarios(options_.scenario_dir); }

Frame Station::snapshot() const {
  Frame frame;
  frame.generation = generation_;
  frame.time = mission_->time();
  frame.paused = paused_;
  frame.speed = speed_;
  frame.finished = mission_->finished();
  frame.error = error_;
  frame.vehicles = mission_->vehicles();
  frame.events = mission_->events();
  frame.metrics = mission_->metrics();
  frame.scenario = scenario_;
  return frame;
}

json Station::state_json() const {
  std::lock_guard lock(mutex_);
  return live_state_json(snapshot(), *scenario_);
}

json Station::scenario_json() const {
  std::shared_ptr<const Scenario> scenario;
  std::uint64_t generation = 0;
  {
    std::lock_guard lock(mutex_);
    scenario = scenario_;
    generation = generation_;
  }
  json doc = scenario_description_json(*scenario);
  doc["generation"] = generation;
  doc["scenarios"] = scenario_files();
  return doc;
}

void Station::collect_log() {
  // Stages of an event's life, each written once: 1 appeared, 2 assigned, 3 served, 4 done, 5 rejected.
  for (const auto& event : mission_->events()) {
    int& stage = logged_stage_[event.id];
    const auto where = fmt::format("({:.2f}, {:.2f})", event.position.x(), event.position.y());
    const double now = mission_->time();
    if (stage < 1) {
      log_.push_back(fmt::format("t={:.1f} s: event {} appeared at {}, needs {} UAV{} [{}]", event.time, event.id, where,
                                 event.uavs, event.uavs == 1 ? "" : "s", event.source));
      stage = 1;
    }
    if (event.rejected) {
      if (stage < 5) log_.push_back(fmt::format("t={:.1f} s: event {} rejected: {}", now, event.id, event.reason));
      stage = 5;
      continue;
    }
    if (stage < 2 && !event.vehicles.empty()) {
      std::string ids;
      for (const auto& id : event.vehicles) ids += (ids.empty() ? "" : ", ") + id;
      log_.push_back(fmt::format("t={:.1f} s: event {} assigned to {}", now, event.id, ids));
      stage = 2;
    }
    if (stage < 3 && event.served) {
      log_.push_back(fmt::format("t={:.1f} s: event {} served, waiting time {:.2f} s", now, event.id,
                                 event.waiting_time.value_or(0.0)));
      stage = 3;
    }
    if (stage < 4 && event.done) {
      log_.push_back(fmt::format("t={:.1f} s: event {} done", now, event.id));
      stage = 4;
    }
  }
}

Frame Station::take_frame() {
  collect_log();
  Frame frame = snapshot();
  // New regions when they changed; but at most as often as leaves the simulation four fifths of its
  // thread (at 1000 UAVs on 1000 x 1000 cells one computation takes about 0.1 s, and the descent
  // changes them a few times a second; at 100 UAVs it is a millisecond, and no change waits).
  const auto now = std::chrono::steady_clock::now();
  const bool fresh = !regions_ || regions_generation_ != generation_;
  if (fresh || (regions_->version != mission_->regions_version() && now - regions_taken_at_ >= 4 * regions_cost_)) {
    regions_ = mission_->shared_regions();
    regions_generation_ = generation_;
    regions_taken_at_ = std::chrono::steady_clock::now();
    regions_cost_ = regions_taken_at_ - now;
  }
  frame.shared_regions = regions_;
  frame.log.swap(log_);
  return frame;
}

void Station::publish() {
  Frame frame = take_frame();
  std::lock_guard lock(published_mutex_);
  published_log_.insert(published_log_.end(), std::make_move_iterator(frame.log.begin()),
                        std::make_move_iterator(frame.log.end()));
  frame.log.clear();
  published_ = std::move(frame);
  published_at_ = std::chrono::steady_clock::now();
}

Frame Station::frame() {
  if (running_) {
    std::lock_guard published(published_mutex_);
    if (published_) {
      Frame frame = *published_;
      frame.log.swap(published_log_);
      return frame;
    }
  }
  std::lock_guard lock(mutex_);
  Frame frame = take_frame();
  std::lock_guard published(published_mutex_);
  // Lines taken with published frames come first; a published frame older than this one is dropped.
  published_log_.insert(published_log_.end(), std::make_move_iterator(frame.log.begin()),
                        std::make_move_iterator(frame.log.end()));
  frame.log.swap(published_log_);
  published_log_.clear();
  published_.reset();
  return frame;
}

HttpReply Station::handle(const HttpRequest& request) {
  try {
    if (request.path == "/api/state") {
      if (request.method != "GET") return error_reply(405, "use GET for /api/state");
      return {200, state_json().dump()};
    }
    if (request.path == "/api/events") {
      if (request.method != "POST") return error_reply(405, "use POST for /api/events");
      return post_event(request);
    }
    if (request.path == "/api/scenario") {
      if (request.method != "GET") return error_reply(405, "use GET for /api/scenario");
      return {200, scenario_json().dump()};
    }
    if (request.path == "/api/scenarios") {
      if (request.method != "GET") return error_reply(405, "use GET for /api/scenarios");
      return {200, json{{"scenarios", scenario_files()}}.dump()};
    }
    if (request.path == "/api/control") {
      if (request.method != "POST") return error_reply(405, "use POST for /api/control");
      return post_control(request);
    }
    return error_reply(404, "no such endpoint");
  } catch (const std::exception& e) {
    // Every expected failure is answered above; this is an internal one, and the state is unchanged
    // because each handler validates before it writes.
    std::cerr << "serve: internal error on " << request.method << " " << request.path << ": " << e.what() << "\n";
    return error_reply(500, "internal error");
  }
}

namespace {

// Parses a JSON object body with exactly the allowed keys; returns the reason on failure.
std::optional<std::string> parse_object(const std::string& body, const std::set<std::string>& required,
                                        const std::set<std::string>& optional, json& out) {
  if (body.size() > kMaxBodyBytes) return fmt::format("request body over {} bytes", kMaxBodyBytes);
  out = json::parse(body, nullptr, /*allow_exceptions=*/false);
  if (out.is_discarded()) return std::string("malformed JSON");
  if (!out.is_object()) return std::string("the body must be a JSON object");
  for (const auto& [key, value] : out.items()) {
    if (!required.count(key) && !optional.count(key)) return fmt::format("unknown key '{}'", key);
  }
  for (const auto& key : required)
    if (!out.contains(key)) return fmt::format("missing key '{}'", key);
  return std::nullopt;
}

}  // namespace

HttpReply Station::post_event(const HttpRequest& request) {
  json body;
  if (auto reason = parse_object(request.body, {"position", "uavs"}, {}, body)) return error_reply(400, *reason);

  std::lock_guard lock(mutex_);
  const int dims = scenario_->domain.dims;
  const auto& position = body["position"];
  if (!position.is_array() || static_cast<int>(position.size()) != dims)
    return error_reply(400, fmt::format("position: expected an array of {} numbers", dims));
  Vec3 p = Vec3::Zero();
  for (int d = 0; d < dims; ++d) {
    if (!position[d].is_number()) return error_reply(400, fmt::format("position[{}]: expected a number", d));
    p[d] = position[d].get<double>();
    if (!std::isfinite(p[d])) return error_reply(400, fmt::format("position[{}]: not a finite number", d));
  }
  const auto& uavs_value = body["uavs"];
  if (!uavs_value.is_number_integer()) return error_reply(400, "uavs: expected an integer");
  const auto fleet = static_cast<std::int64_t>(scenario_->vehicles.size());
  const auto uavs = uavs_value.get<std::int64_t>();
  if (uavs < 1 || uavs > fleet) return error_reply(400, fmt::format("uavs: {} is not between 1 and the fleet size {}", uavs, fleet));
  if (!scenario_->grid.contains(p)) return error_reply(400, "position: outside the domain");
  if (!scenario_->is_free(p)) return error_reply(400, "position: in a blocked cell");
  // The limit counts the events a client would create: a bad request is refused first, and changes
  // nothing either way.
  if (!events_limit_.allow(request.client, std::chrono::steady_clock::now()))
    return error_reply(429, fmt::format("more than {} events per second from this client", kEventsPerSecond));
  try {
    const int id = mission_->submit_event(p, static_cast<int>(uavs));
    return {201, json{{"id", id}}.dump()};
  } catch (const InputError& e) {
    return error_reply(400, e.what());
  }
}

HttpReply Station::post_control(const HttpRequest& request) {
  json body;
  if (auto reason = parse_object(request.body, {"action"}, {"speed", "scenario", "vehicle", "failed"}, body))
    return error_reply(400, *reason);
  if (!body["action"].is_string()) return error_reply(400, "action: expected a string");
  const auto action = body["action"].get<std::string>();
  const auto only = [&](std::initializer_list<const char*> keys) -> std::optional<std::string> {
    for (const auto& item : body.items()) {
      const std::string& key = item.key();
      if (key == "action") continue;
      if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return key == k; }) == keys.end())
        return fmt::format("unknown key '{}' for action '{}'", key, action);
    }
    return std::nullopt;
  };

  if ((action == "reset" || action == "load") && options_.fleet)
    return error_reply(409, action + ": not on a fleet of processes (its UAV processes end with their mission)");
  if (action == "pause" || action == "resume" || action == "reset") {
    if (auto reason = only({})) return error_reply(400, *reason);
    if (action == "reset") {
      std::shared_ptr<const Scenario> scenario = this->scenario();
      std::lock_guard lock(mutex_);
      rebuild(std::move(scenario));
      return {200, json{{"ok", true}, {"generation", generation_}}.dump()};
    }
    std::lock_guard lock(mutex_);
    paused_ = action == "pause";
    if (!paused_) error_.clear();
    return {200, json{{"ok", true}, {"paused", paused_}}.dump()};
  }
  if (action == "speed") {
    if (auto reason = only({"speed"})) return error_reply(400, *reason);
    if (!body.contains("speed") || !body["speed"].is_number()) return error_reply(400, "speed: expected a number");
    const double speed = body["speed"].get<double>();
    if (!is_offered_speed(speed)) return error_reply(400, "speed: one of 1, 2, 5, 10, or 0 for as fast as possible");
    std::lock_guard lock(mutex_);
    speed_ = speed;
    return {200, json{{"ok", true}, {"speed", speed_}}.dump()};
  }
  if (action == "load") {
    if (auto reason = only({"scenario"})) return error_reply(400, *reason);
    if (!body.contains("scenario") || !body["scenario"].is_string()) return error_reply(400, "scenario: expected a file name");
    const auto name = body["scenario"].get<std::string>();
    const auto files = scenario_files();
    // Only a name listed from the scenario folder: no paths, so nothing outside it can be read.
    if (std::find(files.begin(), files.end(), name) == files.end())
      return error_reply(400, fmt::format("scenario: '{}' is not a scenario file of the server's folder", name));
    std::shared_ptr<const Scenario> scenario;
    try {
      scenario = std::make_shared<const Scenario>(load_scenario(options_.scenario_dir / name));
    } catch (const InputError& e) {
      return error_reply(400, e.what());
    }
    std::lock_guard lock(mutex_);
    rebuild(std::move(scenario));
    return {200, json{{"ok", true}, {"generation", generation_}}.dump()};
  }
  if (action == "fail") {
    if (auto reason = only({"vehicle", "failed"})) return error_reply(400, *reason);
    if (!body.contains("vehicle") || !body["vehicle"].is_string()) return error_reply(400, "vehicle: expected a vehicle id");
    if (body.contains("failed") && !body["failed"].is_boolean()) return error_reply(400, "failed: expected true or false");
    std::lock_guard lock(mutex_);
    const int index = scenario_->vehicle_index(body["vehicle"].get<std::string>());
    if (index < 0) return error_reply(400, "vehicle: no such vehicle in the fleet");
    const auto vehicles = mission_->vehicles();
    const bool now_failed = vehicles[static_cast<std::size_t>(index)].status == sim::VehicleStatus::failed;
    const bool failed = body.contains("failed") ? body["failed"].get<bool>() : !now_failed;
    mission_->set_failed(index, failed);
    log_.push_back(fmt::format("t={:.1f} s: {} {}", mission_->time(), scenario_->vehicles[static_cast<std::size_t>(index)].id,
                               failed ? "failed (operator)" : "restored (operator)"));
    return {200, json{{"ok", true}, {"failed", failed}}.dump()};
  }
  return error_reply(400, fmt::format("action: unknown action '{}'", action));
}

}  // namespace ef::server
