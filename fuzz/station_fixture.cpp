// fixture_station(): one Station per process, on fuzz/station/tiny.yaml.
#include "station_fixture.hpp"

#include <filesystem>
#include <memory>

namespace ef::fuzz {

server::Station& fixture_station() {
  static const std::unique_ptr<server::Station> station = [] {
    server::StationOptions options;
    const std::filesystem::path dir = std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "fuzz/station";
    options.scenario_file = dir / "tiny.yaml";
    options.scenario_dir = dir;
    options.paused = true;
    return std::make_unique<server::Station>(options);
  }();
  return *station;
}

}  // namespace ef::fuzz
