// The page's own live WebSocket (subprotocol "eventfleet.v1", or none): at each tick a client gets the
// scenario when it lacks the loaded one, the blocks of the regions it lacks, within a message budget
// (regions_coding.hpp), then the live state (whole, or what changed since the previous tick:
// live_state_coding.hpp). The page only listens.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "core/scenario.hpp"
#include "server/live_state_coding.hpp"
#include "server/outbox.hpp"
#include "server/regions_coding.hpp"
#include "server/station.hpp"

namespace ef::server {

inline constexpr std::string_view kPageSubprotocol = "eventfleet.v1";

// What one page client has been sent.
struct PageClient {
  std::uint64_t generation = 0;       // the scenario message this client has
  RegionsHeld regions;                // the blocks of the regions it has
  std::uint64_t live_seq = 0;         // the tick of the last live state it was sent (0: none)
};

class PageTick;

// What the page's protocol keeps from tick to tick: the previous live state and when each cell of the
// regions last changed, so that a client gets only what changed since what it has.
class PageBroadcast {
 public:
  // The next tick, for the clients that are sent it (a client skipped in a tick gets everything next).
  PageTick begin_tick(const Station& station, const Frame& frame, const Scenario& scenario);

 private:
  LiveStateCoder live_;
  RegionsCoder regions_;
  friend class PageTick;
};

// One tick of the page's protocol. Each document is made once, for the first client that needs it.
class PageTick {
 public:
  // Sends `client` what it lacks, in order: the scenario, the regions, the live state.
  void send(PageClient& client, Outbox& out);

 private:
  friend class PageBroadcast;
  PageTick(const Station& station, const Frame& frame, const PageBroadcast& broadcast)
      : station_(station), frame_(frame), broadcast_(broadcast) {}

  const Station& station_;
  const Frame& frame_;
  const PageBroadcast& broadcast_;
  std::string scenario_text_, live_full_text_, live_delta_text_;
  RegionsCoder::BlockCache regions_blocks_;
};

}  // namespace ef::server
