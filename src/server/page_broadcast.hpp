// The page's own live WebSocket (subprotocol "eventfleet.v1", or none): at each tick a client gets the
// scenario when it lacks the loaded one, the regions when they changed, then the live state (state_json.hpp).
// The page only listens.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/scenario.hpp"
#include "server/outbox.hpp"
#include "server/station.hpp"

namespace ef::server {

inline constexpr std::string_view kPageSubprotocol = "eventfleet.v1";

// What one page client has been sent.
struct PageClient {
  std::uint64_t generation = 0;       // the scenario message this client has
  std::uint64_t regions_version = 0;  // the regions it has
  bool has_regions = false;
};

// One tick of the page's protocol. Each document is made once, for the first client that needs it.
class PageTick {
 public:
  PageTick(const Station& station, const Frame& frame, const Scenario& scenario)
      : station_(station), frame_(frame), scenario_(scenario) {}
  // Sends `client` what it lacks, in order: the scenario, the regions, the live state.
  void send(PageClient& client, Outbox& out);

 private:
  const Station& station_;
  const Frame& frame_;
  const Scenario& scenario_;
  std::string state_text_, regions_text_, scenario_text_;
};

}  // namespace ef::server
