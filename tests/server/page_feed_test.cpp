// The page's coded live feed (issue 14) on real missions: a client that applies every message in order
// holds, at every tick, exactly the state and the regions that the whole documents give (/api/state's
// live_state_json, and the regions of the frame); a client that joins late or misses ticks is sent
// whole messages; and at 1000 UAVs every message after the first stays within 50 kB.
// The client here is written from the protocol's description in live_state_coding.hpp and
// regions_coding.hpp, not from the server's code.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "server/page_broadcast.hpp"
#include "server/state_json.hpp"
#include "server/station.hpp"

namespace ef::server {
namespace {

using json = nlohmann::json;

const std::filesystem::path kScenarios = std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "tests/server/scenarios";

struct Recorder final : Outbox {
  std::vector<std::string> texts;
  void text(const std::string& data) override { texts.push_back(data); }
  void binary(const std::string& data) override { texts.push_back(data); }
};

json metres(std::int64_t mm) { return json(static_cast<double>(mm) / 1000.0); }

// What a page holds, kept from the messages it is sent.
class PageModel {
 public:
  // Applies one message; false when it is a difference from something the page does not hold.
  bool apply(const json& msg) {
    const std::string type = msg["type"];
    if (type == "scenario") {
      has_state_ = false;
      has_regions_ = false;
      return true;
    }
    if (type == "regions") return apply_regions(msg);
    if (type == "regions_delta") return apply_regions_delta(msg);
    if (type == "live") return apply_live(msg);
    return false;
  }

  bool has_state() const { return has_state_; }
  bool has_regions() const { return has_regions_; }
  std::uint64_t regions_version() const { return regions_version_; }
  const std::vector<std::vector<std::int32_t>>& regions() const { return regions_; }

  // The state in /api/state's form, with the events the page draws.
  json state() const {
    json vehicles = json::array();
    for (std::size_t i = 0; i < ids_.size(); ++i) {
      json path = json::array();
      for (std::size_t k = 0; k + 2 < paths_[i].size(); k += 3)
        path.push_back({metres(paths_[i][k]), metres(paths_[i][k + 1]), metres(paths_[i][k + 2])});
      const std::map<char, std::string> names{{'f', "free"}, {'a', "assigned"}, {'s', "serving"}, {'x', "failed"}};
      vehicles.push_back({{"id", ids_[i]},
                          {"position", {metres(position_[3 * i]), metres(position_[3 * i + 1]), metres(position_[3 * i + 2])}},
                          {"status", names.at(status_[i])},
                          {"event", event_[i]},
                          {"path", std::move(path)},
                          {"distance_flown", metres(distance_[i])}});
    }
    json events = json::array();
    for (const auto& [id, item] : events_) events.push_back(item);
    json doc{{"type", "state"},         {"generation", head_["generation"]}, {"time", head_["time"]},
             {"paused", head_["paused"]}, {"speed", head_["speed"]},           {"finished", head_["finished"]},
             {"vehicles", vehicles},    {"events", events},                  {"metrics", head_["metrics"]},
             {"log", head_["log"]}};
    if (head_.contains("error")) doc["error"] = head_["error"];
    return doc;
  }

 private:
  bool apply_live(const json& msg) {
    if (msg.value("full", false)) {
      ids_ = msg["ids"].get<std::vector<std::string>>();
      position_ = msg["position"].get<std::vector<std::int64_t>>();
      distance_ = msg["distance"].get<std::vector<std::int64_t>>();
      status_ = msg["status"].get<std::string>();
      event_ = msg["event"].get<std::vector<int>>();
      paths_ = msg["paths"].get<std::vector<std::vector<std::int64_t>>>();
      events_.clear();
      for (const auto& e : msg["events"]) events_[e["id"].get<int>()] = e;
    } else {
      if (!has_state_ || msg["base"].get<std::uint64_t>() != seq_) return false;
      const auto dp = msg["position"].get<std::vector<std::int64_t>>();
      const auto dd = msg["distance"].get<std::vector<std::int64_t>>();
      if (dp.size() != position_.size() || dd.size() != distance_.size()) return false;
      for (std::size_t k = 0; k < dp.size(); ++k) position_[k] += dp[k];
      for (std::size_t k = 0; k < dd.size(); ++k) distance_[k] += dd[k];
      const auto& status = msg["status"];
      for (std::size_t k = 0; k + 1 < status.size(); k += 2) status_.at(status[k].get<std::size_t>()) = status[k + 1].get<std::string>().at(0);
      const auto& event = msg["event"];
      for (std::size_t k = 0; k + 1 < event.size(); k += 2) event_.at(event[k].get<std::size_t>()) = event[k + 1].get<int>();
      const auto& paths = msg["paths"];
      for (std::size_t k = 0; k + 1 < paths.size(); k += 2)
        paths_.at(paths[k].get<std::size_t>()) = paths[k + 1].get<std::vector<std::int64_t>>();
      const auto& left = msg["path_left"];
      for (std::size_t k = 0; k + 1 < left.size(); k += 2) {
        auto& path = paths_.at(left[k].get<std::size_t>());
        const std::size_t keep = 3 * left[k + 1].get<std::size_t>();
        if (keep > path.size()) return false;
        path.erase(path.begin(), path.end() - static_cast<std::ptrdiff_t>(keep));
      }
      for (const auto& e : msg["events"]) {
        if (e["done"].get<bool>() && !e["rejected"].get<bool>())
          events_.erase(e["id"].get<int>());
        else
          events_[e["id"].get<int>()] = e;
      }
    }
    seq_ = msg["seq"].get<std::uint64_t>();
    head_ = msg;
    has_state_ = true;
    return true;
  }

  bool apply_regions(const json& msg) {
    const auto cells = msg["cells"][0].get<std::size_t>() * msg["cells"][1].get<std::size_t>();
    regions_.clear();
    for (const auto& runs : msg["owners"]) {
      std::vector<std::int32_t> level;
      for (std::size_t r = 0; r + 1 < runs.size(); r += 2) level.insert(level.end(), runs[r + 1].get<std::size_t>(), runs[r].get<std::int32_t>());
      if (level.size() != cells) return false;
      regions_.push_back(std::move(level));
    }
    regions_version_ = msg["version"];
    has_regions_ = true;
    return true;
  }

  bool apply_regions_delta(const json& msg) {
    if (!has_regions_ || msg["from"].get<std::uint64_t>() != regions_version_) return false;
    if (msg["changes"].size() != regions_.size()) return false;
    for (std::size_t m = 0; m < regions_.size(); ++m) {
      const auto& runs = msg["changes"][m];
      std::size_t k = 0;
      for (std::size_t r = 0; r + 2 < runs.size(); r += 3) {
        k += runs[r].get<std::size_t>();
        const auto count = runs[r + 1].get<std::size_t>();
        if (k + count > regions_[m].size()) return false;
        std::fill_n(regions_[m].begin() + static_cast<std::ptrdiff_t>(k), count, runs[r + 2].get<std::int32_t>());
        k += count;
      }
    }
    regions_version_ = msg["version"];
    return true;
  }

  bool has_state_ = false, has_regions_ = false;
  std::uint64_t seq_ = 0, regions_version_ = 0;
  json head_;
  std::vector<std::string> ids_;
  std::vector<std::int64_t> position_, distance_;
  std::string status_;
  std::vector<int> event_;
  std::vector<std::vector<std::int64_t>> paths_;
  std::map<int, json> events_;
  std::vector<std::vector<std::int32_t>> regions_;
};

// The whole state of a frame as the page shows it: /api/state's document, with the page's log lines,
// and the events that the page draws (not ended, or rejected).
json expected_state(const Frame& frame, const Scenario& scenario) {
  json doc = live_state_json(frame, scenario);
  json shown = json::array();
  for (const auto& e : doc["events"])
    if (!e["done"].get<bool>() || e["rejected"].get<bool>()) shown.push_back(e);
  std::sort(shown.begin(), shown.end(), [](const json& a, const json& b) { return a["id"] < b["id"]; });
  doc["events"] = shown;
  doc["log"] = frame.log;
  return doc;
}

// The frame's regions on the map slice: the owner of cell (i, j) at the flight layer, x fastest.
std::vector<std::vector<std::int32_t>> expected_regions(const Frame& frame, const Scenario& scenario) {
  const Grid& grid = scenario.grid;
  int k = 0;
  if (grid.dims() == 3) k = std::clamp(static_cast<int>((scenario.domain.altitude - grid.lo()[2]) / grid.cell_size(2)), 0, grid.cells()[2] - 1);
  std::vector<std::vector<std::int32_t>> out;
  for (const auto& level : frame.regions().owner) {
    std::vector<std::int32_t> cells;
    for (int j = 0; j < grid.cells()[1]; ++j)
      for (int i = 0; i < grid.cells()[0]; ++i) cells.push_back(level.empty() ? -1 : level[grid.index(i, j, k)]);
    out.push_back(std::move(cells));
  }
  return out;
}

// One page client: its protocol state on the server's side and what it holds on its side.
struct TestClient {
  PageClient server_side;
  PageModel page;
  std::vector<json> last;  // the messages of its latest tick
  std::size_t last_live_bytes = 0;
};

void deliver(PageTick& tick, TestClient& client) {
  Recorder out;
  tick.send(client.server_side, out);
  client.last.clear();
  for (const auto& text : out.texts) {
    json msg = json::parse(text);
    ASSERT_TRUE(client.page.apply(msg)) << "a message the client cannot apply: " << text.substr(0, 200);
    if (msg["type"] == "live") client.last_live_bytes = text.size();
    client.last.push_back(std::move(msg));
  }
}

bool got_whole_state(const TestClient& client) {
  return std::any_of(client.last.begin(), client.last.end(), [](const json& m) { return m["type"] == "live" && m.value("full", false); });
}
bool got(const TestClient& client, const std::string& type) {
  return std::any_of(client.last.begin(), client.last.end(), [&](const json& m) { return m["type"] == type; });
}

void expect_holds_frame(const TestClient& client, const Frame& frame, const Scenario& scenario, int tick) {
  ASSERT_TRUE(client.page.has_state());
  const json want = expected_state(frame, scenario);
  const json have = client.page.state();
  if (have != want) {
    // Name the first key that differs rather than print two documents of kilobytes.
    for (const auto& d : json::diff(want, have)) {
      ADD_FAILURE() << "tick " << tick << ": " << d.dump().substr(0, 400);
      break;
    }
  }
  ASSERT_TRUE(client.page.has_regions());
  EXPECT_EQ(client.page.regions_version(), frame.regions().version) << "tick " << tick;
  EXPECT_TRUE(client.page.regions() == expected_regions(frame, scenario)) << "tick " << tick << ": regions differ";
}

HttpReply post(Station& station, const std::string& path, const json& body, const std::string& who) {
  return station.handle({"POST", path, body.dump(), who});
}

// A mission of 100 UAVs for 30 s at 10 ticks a second, with events placed, a UAV failed and restored:
// one client from the start, one that joins late and one that misses ticks.
TEST(PageFeed, ClientsHoldTheWholeStateAtEveryTick) {
  StationOptions options;
  options.scenario_file = kScenarios / "fleet100.yaml";
  options.paused = true;
  Station station(options);
  const auto scenario = station.scenario();
  PageBroadcast broadcast;
  TestClient first, late, behind;
  int deltas = 0, region_deltas = 0, path_changes = 0, ended = 0;
  const std::vector<std::pair<double, double>> places{{3, 3}, {16, 4}, {14, 6}, {5, 15}, {10, 10}, {17, 17}, {2, 18}, {12, 2}};
  for (int tick = 1; tick <= 300; ++tick) {
    if (tick % 30 == 5) {
      const auto& [x, y] = places[static_cast<std::size_t>(tick / 30) % places.size()];
      const auto reply = post(station, "/api/events", {{"position", {x, y}}, {"uavs", 1 + (tick / 30) % 3}}, fmt::format("c{}", tick));
      ASSERT_EQ(reply.status, 201) << reply.body;
    }
    if (tick == 120 || tick == 200) {
      ASSERT_EQ(post(station, "/api/control", {{"action", "fail"}, {"vehicle", "uav7"}}, "c").status, 200);
    }
    station.advance(0.1);
    const Frame frame = station.frame();
    PageTick page = broadcast.begin_tick(station, frame, *scenario);

    deliver(page, first);
    EXPECT_EQ(got_whole_state(first), tick == 1) << "tick " << tick;
    expect_holds_frame(first, frame, *scenario, tick);
    if (!got_whole_state(first)) {
      ++deltas;
      const json& live = first.last.back();
      path_changes += static_cast<int>(live["paths"].size() / 2 + live["path_left"].size() / 2);
      for (const auto& e : live["events"]) ended += e["done"].get<bool>() ? 1 : 0;
    }
    region_deltas += got(first, "regions_delta") ? 1 : 0;

    if (tick >= 100) {
      deliver(page, late);
      EXPECT_EQ(got_whole_state(late), tick == 100) << "tick " << tick;
      if (tick == 100) {
        EXPECT_TRUE(got(late, "scenario") && got(late, "regions"));
      }
      expect_holds_frame(late, frame, *scenario, tick);
    }
    // Misses ticks 150 to 152 (a client the broadcast skipped): the whole state again, and the regions
    // that changed since the version it holds.
    if (tick < 150 || tick > 152) {
      deliver(page, behind);
      EXPECT_EQ(got_whole_state(behind), tick == 1 || tick == 153) << "tick " << tick;
      expect_holds_frame(behind, frame, *scenario, tick);
    }
    if (HasFatalFailure() || HasFailure()) return;
  }
  // The mission did what the feed must carry: differences, new and shortened paths, regions that
  // changed, events that ended.
  EXPECT_EQ(deltas, 299);
  EXPECT_GT(path_changes, 0);
  EXPECT_GT(region_deltas, 0);
  EXPECT_GT(ended, 0);
  std::printf("[ page feed ] 300 ticks at 100 UAVs: %d path changes, %d regions differences, %d events ended\n",
              path_changes, region_deltas, ended);
}

// A regions client behind by more than one change gets the changes composed; one further behind than
// the changes kept (or from another version) gets the whole.
TEST(PageFeed, RegionsDifferenceFromOlderVersions) {
  const Scenario scenario = [] {
    StationOptions options;
    options.scenario_file = kScenarios / "field.yaml";
    return *Station(options).scenario();
  }();
  const std::size_t cells = static_cast<std::size_t>(scenario.grid.cells()[0]) * static_cast<std::size_t>(scenario.grid.cells()[1]);
  RegionsCoder coder;
  std::vector<std::vector<std::vector<std::int32_t>>> history;
  for (std::uint64_t version = 1; version <= kRegionsChangesKept + 4; ++version) {
    sim::RegionsView view;
    view.version = version;
    view.levels = 2;
    for (int m = 0; m < 2; ++m) {
      std::vector<std::int32_t> owner(scenario.grid.size());
      for (std::size_t c = 0; c < owner.size(); ++c)
        owner[c] = static_cast<std::int32_t>((c / (7 + version + static_cast<std::uint64_t>(m))) % 4) - (c % 11 == 0 ? 5 : 0);
      for (auto& o : owner) o = std::max(o, -1);
      view.owner.push_back(std::move(owner));
    }
    coder.update(view, scenario, 1);
    Frame frame;
    frame.shared_regions = std::make_shared<const sim::RegionsView>(view);
    history.push_back(expected_regions(frame, scenario));
  }
  const std::uint64_t now = kRegionsChangesKept + 4;
  for (std::uint64_t from = 1; from < now; ++from) {
    const auto delta = coder.delta(from);
    ASSERT_EQ(delta.has_value(), now - from <= kRegionsChangesKept) << "from " << from;
    if (!delta) continue;
    PageModel page;
    json whole{{"type", "regions"}, {"version", from}, {"cells", {scenario.grid.cells()[0], scenario.grid.cells()[1]}}, {"owners", json::array()}};
    for (const auto& level : history[from - 1]) {
      json runs = json::array();
      for (const auto o : level) runs.push_back(o), runs.push_back(1);
      whole["owners"].push_back(runs);
    }
    ASSERT_TRUE(page.apply(whole));
    ASSERT_EQ(page.regions().front().size(), cells);
    ASSERT_TRUE(page.apply(*delta)) << "from " << from;
    EXPECT_TRUE(page.regions() == history.back()) << "from " << from;
  }
  EXPECT_FALSE(coder.delta(now + 1).has_value());
  EXPECT_FALSE(coder.delta(now).has_value());  // nothing changed since: the page is never sent this
}

// The bench's fleet1000 scenario (bench/mission.cpp): 1000 UAVs on 1000 x 1000 cells of 0.25 m, three
// levels, Poisson events.
std::filesystem::path write_fleet1000() {
  std::string text = R"(version: 1
name: fleet1000
seed: 7
domain: {bounds: [[0, 250], [0, 250]], cells: [1000, 1000]}
demand:
  - {uavs: 1, rate: 0.6, density: uniform}
  - {uavs: 2, rate: 0.3, density: {gaussians: [{mean: [75, 175], sigma: [40, 40], weight: 1.0}]}}
  - {uavs: 3, rate: 0.1, density: {gaussians: [{mean: [175, 75], sigma: [40, 40], weight: 1.0}]}}
service_time: 20
events: {poisson: {until: 3600}}
fleet:
  vehicles:
)";
  for (int i = 0; i < 1000; ++i)
    text += fmt::format("    - {{id: uav{}, start: [{:.2f}, {:.2f}]}}\n", i + 1, 4 + (i % 32) * 7.7, 4 + (i / 32) * 7.7);
  const auto path = std::filesystem::temp_directory_path() / fmt::format("eventfleet-page-feed-{}.yaml", ::getpid());
  std::ofstream(path) << text;
  return path;
}

// Issue 14: at 1000 UAVs every live state message after the first is at most 50 kB, and the regions go
// as differences. The mission runs long enough for events to come and be served and for the free UAVs
// to re-cover (EVENTFLEET_PAGE_FEED_SECONDS sets the simulated span, 6 s by default).
TEST(PageFeed, ThousandUavMessagesAfterTheFirstWithin50kB) {
  const double seconds = std::getenv("EVENTFLEET_PAGE_FEED_SECONDS") ? std::atof(std::getenv("EVENTFLEET_PAGE_FEED_SECONDS")) : 6.0;
  const auto file = write_fleet1000();
  StationOptions options;
  options.scenario_file = file;
  options.paused = true;
  Station station(options);
  std::filesystem::remove(file);
  const auto scenario = station.scenario();
  PageBroadcast broadcast;
  TestClient client;
  std::vector<std::size_t> live_sizes, regions_sizes;
  std::size_t first_regions = 0, first_scenario = 0;
  double frame_seconds = 0.0, coding_seconds = 0.0;  // wall time per tick after the first, for the notes
  const int ticks = static_cast<int>(seconds * 10.0);
  for (int tick = 1; tick <= ticks; ++tick) {
    station.advance(0.1);
    const auto t0 = std::chrono::steady_clock::now();
    const Frame frame = station.frame();
    const auto t1 = std::chrono::steady_clock::now();
    PageTick page = broadcast.begin_tick(station, frame, *scenario);
    Recorder out;
    page.send(client.server_side, out);
    const auto t2 = std::chrono::steady_clock::now();
    if (tick > 1) {
      frame_seconds += std::chrono::duration<double>(t1 - t0).count();
      coding_seconds += std::chrono::duration<double>(t2 - t1).count();
    }
    for (const auto& text : out.texts) {
      const json msg = json::parse(text);
      ASSERT_TRUE(client.page.apply(msg));
      const std::string type = msg["type"];
      if (type == "live") live_sizes.push_back(text.size());
      if (type == "scenario") first_scenario = text.size();
      if (type == "regions" && tick == 1) first_regions = text.size();
      if (type == "regions_delta" || (type == "regions" && tick > 1)) regions_sizes.push_back(text.size());
      if (type == "live" && tick > 1) {
        EXPECT_LE(text.size(), 50u * 1000u) << "tick " << tick;
      }
      // The regions change about once a second, not at every tick: a difference is a fraction of the
      // whole (measured in README.md), never the whole again.
      if (type == "regions" && tick > 1) ADD_FAILURE() << "tick " << tick << ": the whole regions again";
    }
    if (tick == ticks) expect_holds_frame(client, frame, *scenario, tick);
  }
  ASSERT_FALSE(live_sizes.empty());
  std::vector<std::size_t> later(live_sizes.begin() + 1, live_sizes.end());
  std::sort(later.begin(), later.end());
  std::sort(regions_sizes.begin(), regions_sizes.end());
  std::printf("[ page feed ] 1000 UAVs, %d ticks: scenario %zu B, first regions %zu B, first live %zu B; "
              "live after the first: median %zu B, max %zu B; %zu regions differences, median %zu B, max %zu B; "
              "/api/state %zu B; per tick %.1f ms taking the frame, %.1f ms coding it\n",
              ticks, first_scenario, first_regions, live_sizes.front(), later.empty() ? 0 : later[later.size() / 2],
              later.empty() ? 0 : later.back(), regions_sizes.size(),
              regions_sizes.empty() ? 0 : regions_sizes[regions_sizes.size() / 2],
              regions_sizes.empty() ? 0 : regions_sizes.back(),
              station.state_json().dump().size(), 1e3 * frame_seconds / (ticks - 1), 1e3 * coding_seconds / (ticks - 1));
}

// While the clock runs, frames are the ones it published (station.hpp, frame()): their times never go
// back, and the event log they carry loses, repeats and reorders nothing, against the final state.
TEST(PageFeed, PublishedFramesKeepTheClockAndTheWholeLog) {
  StationOptions options;
  options.scenario_file = kScenarios / "fleet100.yaml";
  options.speed = 10.0;  // the clock holds the lock most of the time (30 ms holds, 5 ms apart)
  Station station(options);
  station.start();
  std::vector<std::string> log;
  double last_time = -1.0;
  int frames = 0;
  const std::vector<std::pair<double, double>> places{{3, 3}, {16, 4}, {14, 6}, {5, 15}, {10, 10}, {17, 17}};
  // Until every event is posted and one is served, over at least 100 frames (a minute at most: the
  // sanitized builds simulate slowly).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::size_t posted = 0;
  bool any_served = false;
  while (std::chrono::steady_clock::now() < until && !(posted == places.size() && any_served && frames >= 100)) {
    if (posted < places.size() && frames % 5 == 2) {
      const auto& [x, y] = places[posted];
      const auto reply = post(station, "/api/events", {{"position", {x, y}}, {"uavs", 1 + static_cast<int>(posted % 3)}}, "c");
      ASSERT_EQ(reply.status, 201) << reply.body;
      ++posted;
    }
    const Frame frame = station.frame();
    ASSERT_TRUE(frame.scenario);
    EXPECT_GE(frame.time, last_time) << "frame " << frames;
    last_time = frame.time;
    log.insert(log.end(), frame.log.begin(), frame.log.end());
    for (const auto& event : frame.events) any_served = any_served || event.served;
    ++frames;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  station.stop();
  const Frame final_frame = station.frame();  // taken now: the lines since the last published frame
  log.insert(log.end(), final_frame.log.begin(), final_frame.log.end());
  EXPECT_EQ(posted, places.size());
  EXPECT_GT(final_frame.time, 0.0);
  // Each event's stages, in order, each at most once; every event that the final state shows served
  // has its "served" line.
  std::map<int, std::vector<std::string>> stages;
  for (const auto& line : log) {
    int id = -1;
    char word[16] = {0};
    const auto at = line.find(": event ");
    if (at == std::string::npos) continue;
    if (std::sscanf(line.c_str() + at, ": event %d %15s", &id, word) == 2) stages[id].push_back(word);
  }
  const std::vector<std::string> order{"appeared", "assigned", "served,", "done", "rejected:"};
  for (const auto& [id, words] : stages) {
    std::size_t previous = 0;
    for (std::size_t k = 0; k < words.size(); ++k) {
      const auto it = std::find(order.begin(), order.end(), words[k]);
      ASSERT_NE(it, order.end()) << "event " << id << ": " << words[k];
      const auto rank = static_cast<std::size_t>(it - order.begin()) + 1;
      EXPECT_GT(rank, previous) << "event " << id << ": " << words[k] << " out of order or repeated";
      previous = rank;
    }
  }
  int served = 0;
  for (const auto& event : final_frame.events) {
    ASSERT_TRUE(stages.count(event.id)) << "event " << event.id << " has no log line";
    EXPECT_EQ(stages[event.id].front(), "appeared") << "event " << event.id;
    if (event.served) {
      ++served;
      EXPECT_NE(std::find(stages[event.id].begin(), stages[event.id].end(), "served,"), stages[event.id].end())
          << "event " << event.id;
    }
  }
  EXPECT_GT(served, 0);
  EXPECT_GE(frames, 100);
}

}  // namespace
}  // namespace ef::server
