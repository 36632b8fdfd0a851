// The page's live WebSocket protocol (see page_broadcast.hpp).
#include "server/page_broadcast.hpp"

#include <nlohmann/json.hpp>

namespace ef::server {

PageTick PageBroadcast::begin_tick(const Station& station, const Frame& frame, const Scenario& scenario) {
  live_.advance(frame, scenario);
  regions_.update(frame.regions(), scenario, frame.generation);
  return PageTick(station, frame, *this);
}

void PageTick::send(PageClient& client, Outbox& out) {
  if (client.generation != frame_.generation) {
    if (scenario_text_.empty()) scenario_text_ = station_.scenario_json().dump();
    out.text(scenario_text_);
    client.generation = frame_.generation;
    client.regions = RegionsHeld{};
    client.live_seq = 0;
  }
  if (auto regions = broadcast_.regions_.message(client.regions, regions_blocks_)) out.binary(*regions);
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
