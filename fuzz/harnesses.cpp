// The fuzzed input paths (harnesses.hpp), except the HTTP parser (http_harness.cpp, C++17).
#include "harnesses.hpp"

#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/movingai.hpp"
#include "scenario/load_scenario.hpp"
#include "server/foxglove_broadcast.hpp"
#include "server/outbox.hpp"
#include "server/station.hpp"
#include "station_fixture.hpp"

namespace ef::fuzz {

namespace {

// A folder with nothing in it: a fuzzed `domain.map` resolves against it and finds no file.
std::filesystem::path empty_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / "eventfleet-fuzz-empty";
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

struct NullOutbox final : server::Outbox {
  void text(const std::string&) override {}
  void binary(const std::string&) override {}
};

}  // namespace

void scenario(const std::uint8_t* data, std::size_t size) {
  try {
    parse_scenario(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.yaml", empty_dir());
  } catch (const InputError&) {
  }
}

void movingai_map(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    parse_movingai_map(in, "fuzz.map");
  } catch (const InputError&) {
  }
}

void movingai_scen(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    parse_movingai_scen(in, "fuzz.scen");
  } catch (const InputError&) {
  }
}

void foxglove_message(const std::uint8_t* data, std::size_t size) {
  server::Station& station = fixture_station();
  static server::FoxgloveBroadcast broadcast = [&] {
    server::FoxgloveBroadcast b;
    b.refresh_channels(station);
    return b;
  }();
  static std::uint64_t tick = 0;
  server::FoxgloveClient client;
  NullOutbox out;
  broadcast.greet(out);
  broadcast.request(client, std::string(reinterpret_cast<const char*>(data), size));
  // What the client asked for is what the next broadcast sends it.
  const auto frame = station.frame();
  const auto scenario = station.scenario();
  auto fox = broadcast.begin_tick(frame, *scenario, ++tick, 10.0);
  fox.send(client, out);
}

}  // namespace ef::fuzz
