// The page's live WebSocket protocol (see page_broadcast.hpp).
#include "server/page_broadcast.hpp"

#include <nlohmann/json.hpp>

namespace ef::server {

PageTick PageBroadcast::begin_tick(const Station& station, const Frame& frame, const Scenario& scenario) {
  live_.advance(frame, scenario);
  regions_.update(frame.regions(), scenario, frame.generation);
  return PageTick(station, frame, *this);
}

const std::string& PageTick::regions_text(const PageClient& client) {
  const RegionsCoder& regions = broadcast_.regions_;
  if (client.has_regions) {
    auto it = regions_delta_texts_.find(client.regions_version);
    if (it == regions_delta_texts_.end()) {
      const auto delta = regions.delta(client.regions_version);
      it = regions_delta_texts_.emplace(client.regions_version, delta ? delta->dump() : std::string()).first;
    }
    if (!it->second.empty()) return it->second;
  }
  if (regions_full_text_.empty()) regions_full_text_ = regions.full().dump();
  return regions_full_text_;
}

void PageTick::send(PageClient& client, Outbox& out) {
  if (client.generation != frame_.generation) {
    if (scenario_text_.empty()) scenario_text_ = station_.scenario_json().dump();
    out.text(scenario_text_);
    client.generation = frame_.generation;
    client.has_regions = false;
    client.live_seq = 0;
  }
  const RegionsCoder& regions = broadcast_.regions_;
  if (!client.has_regions || client.regions_version != regions.version()) {
    out.text(regions_text(client));
    client.regions_version = regions.version();
    client.has_regions = true;
  }
  const LiveStateCoder& live = broadcast_.live_;
  if (live.has_delta() && client.live_seq + 1 == live.seq()) {
    if (live_delta_text_.empty()) live_delta_text_ = live.delta().dump();
    out.text(live_delta_text_);
  } else {
    if (live_full_text_.empty()) live_full_text_ = live.full().dump();
    out.text(live_full_text_);
  }
  client.live_seq = live.seq();
}

}  // namespace ef::server
