// The page's live WebSocket protocol (see page_broadcast.hpp).
#include "server/page_broadcast.hpp"

#include <nlohmann/json.hpp>

#include "server/state_json.hpp"

namespace ef::server {

void PageTick::send(PageClient& client, Outbox& out) {
  if (client.generation != frame_.generation) {
    if (scenario_text_.empty()) scenario_text_ = station_.scenario_json().dump();
    out.text(scenario_text_);
    client.generation = frame_.generation;
    client.has_regions = false;
  }
  if (!client.has_regions || client.regions_version != frame_.regions.version) {
    if (regions_text_.empty()) regions_text_ = regions_json(frame_.regions, scenario_).dump();
    out.text(regions_text_);
    client.regions_version = frame_.regions.version;
    client.has_regions = true;
  }
  if (state_text_.empty()) {
    nlohmann::json state = live_state_json(frame_, scenario_);
    state["log"] = frame_.log;
    state_text_ = state.dump();
  }
  out.text(state_text_);
}

}  // namespace ef::server
