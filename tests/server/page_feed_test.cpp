// The page's coded live feed (issue 14) on real missions: a client that applies every message in order
// holds, at every tick, exactly the state and the regions that the whole documents give (/api/state's
// live_state_json, and the regions of the frame); a client that joins late or misses ticks is sent
// whole messages (the regions: the blocks it lacks); and at 1000 UAVs every message after the first
// stays within 50 kB.
// The client here is written from the protocol's description in live_state_coding.hpp and
// regions_coding.hpp, not from the server's code.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "server/bounded_deflate.hpp"
#include "server/foxglove_broadcast.hpp"
#include "server/page_broadcast.hpp"
#include "server/state_json.hpp"
#include "server/station.hpp"

namespace ef::server {
namespace {

using json = nlohmann::json;

const std::filesystem::path kScenarios = std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "tests/server/scenarios";

struct Recorder final : Outbox {
  std::vector<std::string> texts;
  std::vector<bool> is_binary;
  void text(const std::string& data) override { texts.push_back(data), is_binary.push_back(false); }
  void binary(const std::string& data) override { texts.push_back(data), is_binary.push_back(true); }
};

// A raw deflate stream unpacked with zlib's inflate.
std::string inflate_raw(std::string packed) {
  z_stream z{};
  if (inflateInit2(&z, -15) != Z_OK) throw std::runtime_error("inflateInit2");
  std::string text;
  z.next_in = reinterpret_cast<Bytef*>(packed.data());
  z.avail_in = static_cast<uInt>(packed.size());
  char chunk[65536];
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    text.append(chunk, sizeof chunk - z.avail_out);
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) throw std::runtime_error("not a whole deflate stream");
  return text;
}

// A binary regions message as the page reads it (regions_coding.hpp): the head's length (4 bytes, little
// endian), the head, then the blocks' JSON array packed with raw deflate, unpacked here with zlib's inflate.
json decode_regions(const std::string& bytes) {
  if (bytes.size() < 4) throw std::runtime_error("regions message shorter than its head's length");
  std::size_t n = 0;
  for (int k = 0; k < 4; ++k) n |= static_cast<std::size_t>(static_cast<unsigned char>(bytes[static_cast<std::size_t>(k)])) << (8 * k);
  if (4 + n > bytes.size()) throw std::runtime_error("regions head beyond the message");
  json msg = json::parse(bytes.substr(4, n));
  msg["blocks"] = json::parse(inflate_raw(bytes.substr(4 + n)));
  if (msg["blocks"].size() != msg["count"].get<std::size_t>()) throw std::runtime_error("regions: count differs from the blocks");
  return msg;
}
json decode(const Recorder& out, std::size_t k) { return out.is_binary[k] ? decode_regions(out.texts[k]) : json::parse(out.texts[k]); }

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
    if (type == "live") return apply_live(msg);
    return false;
  }

  bool has_state() const { return has_state_; }
  // Every block held as it is at the last message's change (its "pending" was 0).
  bool has_regions() const { return has_regions_; }
  std::uint64_t regions_version() const { return regions_version_; }
  std::uint64_t regions_seq() const { return regions_seq_; }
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
    const auto levels = msg["levels"].get<std::size_t>();
    const auto block = msg["block"].get<std::size_t>();
    if (regions_.size() != levels || (levels > 0 && regions_.front().size() != cells))
      regions_.assign(levels, std::vector<std::int32_t>(cells, -1));
    for (const auto& entry : msg["blocks"]) {
      const auto start = entry["s"].get<std::size_t>();
      const std::size_t end = std::min(cells, start + block);
      const bool whole = entry.contains("w");
      const json& runs_of_level = whole ? entry["w"] : entry["d"];
      if (runs_of_level.size() != levels || start >= cells) return false;
      for (std::size_t m = 0; m < levels; ++m) {
        const auto& runs = runs_of_level[m];
        std::size_t k = start;
        if (whole) {
          for (std::size_t r = 0; r + 1 < runs.size(); r += 2) {
            const auto count = runs[r + 1].get<std::size_t>();
            if (k + count > end) return false;
            std::fill_n(regions_[m].begin() + static_cast<std::ptrdiff_t>(k), count, runs[r].get<std::int32_t>());
            k += count;
          }
          if (k != end) return false;  // a whole block covers every cell of it
        } else {
          for (std::size_t r = 0; r + 2 < runs.size(); r += 3) {
            k += runs[r].get<std::size_t>();
            const auto count = runs[r + 1].get<std::size_t>();
            if (k + count > end) return false;
            // -2, -3: as the cell just before, just after the run (one of the block's).
            std::int32_t owner = runs[r + 2].get<std::int32_t>();
            if (owner == -2) {
              if (k == start) return false;
              owner = regions_[m][k - 1];
            } else if (owner == -3) {
              if (k + count >= end) return false;
              owner = regions_[m][k + count];
            }
            std::fill_n(regions_[m].begin() + static_cast<std::ptrdiff_t>(k), count, owner);
            k += count;
          }
        }
      }
    }
    regions_seq_ = msg["seq"];
    regions_version_ = msg["version"];
    has_regions_ = msg["pending"].get<std::size_t>() == 0;
    return true;
  }

  bool has_state_ = false, has_regions_ = false;
  std::uint64_t seq_ = 0, regions_version_ = 0, regions_seq_ = 0;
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
  for (std::size_t k = 0; k < out.texts.size(); ++k) {
    const std::string& text = out.texts[k];
    json msg = decode(out, k);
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
// A regions message with the changed cells of a block ("d"), not the whole block.
bool got_region_changes(const TestClient& client) {
  return std::any_of(client.last.begin(), client.last.end(), [](const json& m) {
    return m["type"] == "regions" && std::any_of(m["blocks"].begin(), m["blocks"].end(), [](const json& b) { return b.contains("d"); });
  });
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
  ASSERT_TRUE(client.page.has_regions()) << "tick " << tick << ": blocks of the regions still to come";
  if (got(client, "regions")) {
    EXPECT_EQ(client.page.regions_version(), frame.regions().version) << "tick " << tick;
  }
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
    region_deltas += got_region_changes(first) ? 1 : 0;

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

// The packer of the regions' messages: whatever text comes (random bytes that do not compress, runs that
// do, pieces larger than the budget), the finished stream is within its budget and unpacks to exactly
// the pieces it took, which fill most of it.
TEST(PageFeed, BoundedDeflateStaysWithinItsBudget) {
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    std::mt19937 rng(seed);
    const std::size_t budget = 2000 + rng() % 60000;
    BoundedDeflate packed(budget);
    std::string taken;
    int refused = 0;
    for (int k = 0; k < 400 && refused < 20; ++k) {
      std::string piece(1 + rng() % (k % 50 == 49 ? 2 * budget : 3000), ' ');
      const bool noise = rng() % 2 == 0;
      for (auto& c : piece) c = noise ? static_cast<char>(rng()) : "0123456789,"[rng() % 3];
      // Every third piece with a separator before it, taken with it or not at all.
      const std::string_view before = k % 3 == 1 ? std::string_view(",") : std::string_view();
      if (packed.add(piece, before))
        taken += std::string(before) + piece;
      else
        ++refused;
    }
    taken += "]";
    const std::string out = packed.finish("]");
    EXPECT_LE(out.size(), budget) << "seed " << seed;
    EXPECT_EQ(inflate_raw(out), taken) << "seed " << seed;
    EXPECT_GT(taken.size(), out.size() / 2) << "seed " << seed;
    std::printf("[ page feed ] seed %u: budget %zu B, %zu B of text in %zu B, %d pieces refused\n", seed, budget, taken.size(), out.size(), refused);
  }
}

// Random histories of regions, clients sent messages at random ticks (some missing many): after each
// message every block a client holds is the one of the change it holds it at, a client told "pending 0"
// holds the current regions, no message passes the budget, and a client that is sent every tick of a
// quiet spell catches up within one round. Owners up to 999 999 with runs of one cell are the largest
// blocks there are.
TEST(PageFeed, RegionsBlocksFromAnyHeldState) {
  const Scenario scenario = [] {
    StationOptions options;
    options.scenario_file = kScenarios / "field.yaml";
    return *Station(options).scenario();
  }();
  const std::size_t cells = static_cast<std::size_t>(scenario.grid.cells()[0]) * static_cast<std::size_t>(scenario.grid.cells()[1]);
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    std::mt19937 rng(seed);
    const int levels = 1 + static_cast<int>(seed % 3);
    RegionsCoder coder;
    std::map<std::uint64_t, std::vector<std::vector<std::int32_t>>> by_seq;  // the regions of each change
    std::vector<RegionsHeld> held(3);
    std::vector<PageModel> page(3);
    std::vector<std::vector<std::uint64_t>> block_seq(3);  // per client and block: the change it holds it at
    std::vector<std::vector<std::int32_t>> current(static_cast<std::size_t>(levels), std::vector<std::int32_t>(scenario.grid.size(), 0));
    for (std::uint64_t version = 1; version <= 60; ++version) {
      // A change: some stretches of cells get new owners (large ones, in runs of one, now and then).
      for (auto& level : current) {
        const int stretches = static_cast<int>(rng() % 6);
        for (int k = 0; k < stretches; ++k) {
          const std::size_t at = rng() % level.size(), length = 1 + rng() % (version % 7 == 0 ? level.size() : 300);
          const bool scattered = rng() % 3 == 0;
          for (std::size_t c = at; c < std::min(level.size(), at + length); ++c)
            level[c] = scattered ? static_cast<std::int32_t>(999999 - rng() % 1000) : static_cast<std::int32_t>(rng() % 5) - 1;
        }
      }
      sim::RegionsView view;
      view.version = version;
      view.levels = levels;
      view.owner = current;
      coder.update(view, scenario, 1);
      Frame frame;
      frame.shared_regions = std::make_shared<const sim::RegionsView>(view);
      by_seq[coder.seq()] = expected_regions(frame, scenario);
      for (std::size_t c = 0; c < held.size(); ++c) {
        if (c > 0 && rng() % (2 * c + 1) != 0) continue;  // clients 1 and 2 miss most ticks
        RegionsCoder::BlockCache cache;
        const auto text = coder.message(held[c], cache);
        if (!text) {
          ASSERT_TRUE(page[c].has_regions()) << "seed " << seed << " version " << version << ": nothing sent to a client short of blocks";
          continue;
        }
        ASSERT_LE(text->size(), 50u * 1000u) << "seed " << seed << " version " << version;
        const json msg = decode_regions(*text);
        ASSERT_TRUE(page[c].apply(msg)) << "seed " << seed << " version " << version << ": " << msg.dump().substr(0, 200);
        block_seq[c].resize(coder.blocks(), 0);
        for (const auto& b : msg["blocks"]) block_seq[c][b["s"].get<std::size_t>() / coder.block_cells()] = coder.seq();
        for (std::size_t b = 0; b < coder.blocks(); ++b) {
          if (block_seq[c][b] == 0) continue;
          const auto& then = by_seq.at(block_seq[c][b]);
          for (int m = 0; m < levels; ++m)
            for (std::size_t k = b * coder.block_cells(); k < std::min(cells, (b + 1) * coder.block_cells()); ++k)
              ASSERT_EQ(page[c].regions()[static_cast<std::size_t>(m)][k], then[static_cast<std::size_t>(m)][k])
                  << "seed " << seed << " version " << version << " client " << c << " level " << m << " cell " << k;
        }
        if (page[c].has_regions()) {
          EXPECT_TRUE(page[c].regions() == by_seq.at(coder.seq())) << "seed " << seed << " version " << version;
        }
      }
    }
    // A quiet spell: every client catches up within one round of the blocks.
    for (std::size_t c = 0; c < held.size(); ++c) {
      int messages = 0;
      RegionsCoder::BlockCache cache;
      while (auto text = coder.message(held[c], cache)) {
        ASSERT_TRUE(page[c].apply(decode_regions(*text)));
        ASSERT_LE(++messages, static_cast<int>(coder.blocks())) << "seed " << seed << " client " << c << " never catches up";
      }
      EXPECT_TRUE(page[c].has_regions()) << "seed " << seed << " client " << c;
      EXPECT_TRUE(page[c].regions() == by_seq.at(coder.seq())) << "seed " << seed << " client " << c;
    }
  }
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

// A paused station on the fleet1000 scenario (its file removed once read).
std::unique_ptr<Station> paused_fleet1000() {
  const auto file = write_fleet1000();
  StationOptions options;
  options.scenario_file = file;
  options.paused = true;
  auto station = std::make_unique<Station>(options);
  std::filesystem::remove(file);
  return station;
}

// Issue 14: at 1000 UAVs every message after the first live state and the scenario is at most 50 kB,
// the regions included (1.6 MB whole: they reach a new page over a few dozen ticks, then as changes);
// from the first tick the page holds them whole, it holds the frame's exactly at every tick it has
// every block. The mission runs long enough for events to come and be served and for the free UAVs
// to re-cover (EVENTFLEET_PAGE_FEED_SECONDS sets the simulated span, 6 s by default).
TEST(PageFeed, ThousandUavMessagesAfterTheFirstWithin50kB) {
  const double seconds = std::getenv("EVENTFLEET_PAGE_FEED_SECONDS") ? std::atof(std::getenv("EVENTFLEET_PAGE_FEED_SECONDS")) : 6.0;
  const auto held = paused_fleet1000();
  Station& station = *held;
  const auto scenario = station.scenario();
  PageBroadcast broadcast;
  TestClient client;
  std::vector<std::size_t> live_sizes, regions_sizes;
  std::size_t first_regions = 0, first_scenario = 0;
  int first_complete = 0, incomplete_ticks = 0;  // ticks the page lacked blocks after it first held them all
  double stale_sum = 0.0, stale_max = 0.0;       // then: the share of cells whose owner it had not yet got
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
    for (std::size_t k = 0; k < out.texts.size(); ++k) {
      const std::string& text = out.texts[k];
      const json msg = decode(out, k);
      ASSERT_TRUE(client.page.apply(msg));
      const std::string type = msg["type"];
      if (type == "live") live_sizes.push_back(text.size());
      if (type == "scenario") first_scenario = text.size();
      if (type == "regions") {
        regions_sizes.push_back(text.size());
        if (tick == 1) first_regions = text.size();
      }
      // Every message but the scenario (sent once to a client, with the map and the densities) and the
      // first whole live state.
      if (type != "scenario" && !(type == "live" && live_sizes.size() == 1)) {
        EXPECT_LE(text.size(), 50u * 1000u) << "tick " << tick << ": " << type;
      }
    }
    // The regions reach the page whole within a bounded number of ticks after they last changed.
    if (client.page.has_regions()) {
      if (first_complete == 0) first_complete = tick;
      expect_holds_frame(client, frame, *scenario, tick);
    } else if (first_complete > 0) {
      ++incomplete_ticks;
      // How far the page's picture is from the frame's while blocks are still coming.
      const auto want = expected_regions(frame, *scenario);
      const auto& have = client.page.regions();
      ASSERT_EQ(have.size(), want.size());
      std::size_t differ = 0, all = 0;
      for (std::size_t m = 0; m < want.size(); ++m)
        for (std::size_t c = 0; c < want[m].size(); ++c) differ += have[m][c] != want[m][c] ? 1 : 0, ++all;
      const double share = static_cast<double>(differ) / static_cast<double>(all);
      stale_sum += share;
      stale_max = std::max(stale_max, share);
    }
  }
  EXPECT_GT(first_complete, 0) << "the page never held the whole regions";
  ASSERT_FALSE(live_sizes.empty());
  std::vector<std::size_t> later(live_sizes.begin() + 1, live_sizes.end());
  std::sort(later.begin(), later.end());
  std::sort(regions_sizes.begin(), regions_sizes.end());
  std::printf("[ page feed ] 1000 UAVs, %d ticks: scenario %zu B, first regions %zu B, first live %zu B; "
              "live after the first: median %zu B, max %zu B; %zu regions messages, median %zu B, max %zu B; "
              "the whole regions held from tick %d, then %d ticks short of blocks (cells behind: mean %.2f %%, max %.2f %%); "
              "/api/state %zu B; per tick %.1f ms taking the frame, %.1f ms coding it\n",
              ticks, first_scenario, first_regions, live_sizes.front(), later.empty() ? 0 : later[later.size() / 2],
              later.empty() ? 0 : later.back(), regions_sizes.size(),
              regions_sizes.empty() ? 0 : regions_sizes[regions_sizes.size() / 2],
              regions_sizes.empty() ? 0 : regions_sizes.back(), first_complete, incomplete_ticks,
              100.0 * stale_sum / std::max(1, incomplete_ticks), 100.0 * stale_max,
              station.state_json().dump().size(), 1e3 * frame_seconds / (ticks - 1), 1e3 * coding_seconds / (ticks - 1));
}

// The Foxglove feed's regions (foxglove_broadcast.hpp): on a small map every change goes out at once; at
// 1000 UAVs (a scene with the regions of about 7 MB) they go out within their share of the feed, and the
// latest version still goes out once the budget allows.
std::vector<std::pair<int, std::size_t>> foxglove_region_scenes(Station& station, int ticks, int* changes) {
  const auto scenario = station.scenario();
  FoxgloveBroadcast broadcast;
  broadcast.refresh_channels(station);
  Recorder greeting;
  broadcast.greet(greeting);
  std::uint32_t scene = 0;
  for (const auto& text : greeting.texts) {
    const json msg = json::parse(text, nullptr, false);
    if (msg.is_object() && msg.value("op", "") == "advertise")
      for (const auto& c : msg["channels"])
        if (c["topic"] == "/scene") scene = c["id"].get<std::uint32_t>();
  }
  EXPECT_NE(scene, 0u) << "no /scene channel advertised";
  FoxgloveClient client;
  broadcast.request(client, json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", scene}}}}}.dump());
  std::vector<std::pair<int, std::size_t>> out;  // (tick, bytes) of each scene with the regions
  std::uint64_t version = 0;
  *changes = 0;
  for (int tick = 1; tick <= ticks; ++tick) {
    if (tick % 30 == 5) {  // events, so that UAVs leave and rejoin the free set and the regions change
      const double x = 3.0 + (tick * 7) % 14, y = 3.0 + (tick * 11) % 14;
      EXPECT_EQ(post(station, "/api/events", {{"position", {x, y}}, {"uavs", 1 + (tick / 30) % 2}}, fmt::format("f{}", tick)).status, 201);
    }
    station.advance(0.1);
    const Frame frame = station.frame();
    if (tick > 1 && frame.regions().version != version) ++*changes;
    version = frame.regions().version;
    FoxgloveTick fox = broadcast.begin_tick(frame, *scenario, static_cast<std::uint64_t>(tick), 10.0);
    Recorder sent;
    fox.send(client, sent);
    for (const auto& bytes : sent.texts)
      if (bytes.find("\"id\":\"regions\"") != std::string::npos) out.emplace_back(tick, bytes.size());
  }
  return out;
}

// Each scene with the regions after the first waits until the one before, spread over the ticks between
// (0.1 s each), is within the share; `what` names the fleet in a failure.
void expect_within_the_share(const std::vector<std::pair<int, std::size_t>>& scenes, const char* what) {
  for (std::size_t k = 1; k < scenes.size(); ++k) {
    const double seconds = 0.1 * (scenes[k].first - scenes[k - 1].first);
    EXPECT_LE(static_cast<double>(scenes[k - 1].second), kFoxgloveRegionsBytesPerSecond * seconds + 1.0)
        << what << ": scene " << k << " at tick " << scenes[k].first;
  }
}

TEST(FoxgloveFeed, RegionsWithinTheirShareOfTheFeed) {
  {
    StationOptions options;
    options.scenario_file = kScenarios / "fleet100.yaml";
    options.paused = true;
    Station station(options);
    int changes = 0;
    const auto scenes = foxglove_region_scenes(station, 150, &changes);
    ASSERT_GT(changes, 3);
    // The scene with the regions is about 0.2 MB here (a tenth of a second of the share): a change
    // waits a tick at most, behind one in the tick before.
    EXPECT_GE(2 * static_cast<int>(scenes.size()), 1 + changes) << "100 UAVs: changes held back";
    expect_within_the_share(scenes, "100 UAVs");
    std::printf("[ foxglove feed ] 100 UAVs, 150 ticks: %d changes of the regions, %zu scenes with them, %zu B the first\n",
                changes, scenes.size(), scenes.front().second);
  }
  const auto held = paused_fleet1000();
  Station& station = *held;
  int changes = 0;
  const auto scenes = foxglove_region_scenes(station, 100, &changes);
  ASSERT_FALSE(scenes.empty());
  EXPECT_EQ(scenes.front().first, 1) << "the first scene carries the regions";
  expect_within_the_share(scenes, "1000 UAVs");
  EXPECT_LT(static_cast<int>(scenes.size()), 1 + changes) << "1000 UAVs: no change was held back";
  EXPECT_GE(scenes.size(), 2u) << "the regions never went out again";
  std::printf("[ foxglove feed ] 1000 UAVs, 100 ticks: %d changes of the regions, %zu scenes with them, %zu B the first\n",
              changes, scenes.size(), scenes.front().second);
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
