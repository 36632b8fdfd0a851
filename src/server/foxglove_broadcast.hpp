// The Foxglove WebSocket protocol's side of the server (subprotocol foxglove.websocket.v1): channels
// that follow the loaded scenario, each client's subscriptions, and each tick's messages on them. The
// payloads are foxglove.hpp's.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "core/scenario.hpp"
#include "server/foxglove.hpp"
#include "server/outbox.hpp"
#include "server/station.hpp"

namespace ef::server {

// What one Foxglove client has asked for.
struct FoxgloveClient {
  std::map<std::uint32_t, std::uint32_t> subscriptions;  // subscription id -> channel id
  std::set<std::uint32_t> scene_subscriptions_fresh;      // subscriptions that still need the regions
};

class FoxgloveTick;

class FoxgloveBroadcast {
 public:
  // The scenario generation the channels were made for.
  std::uint64_t generation() const { return generation_; }
  // The channels follow the loaded scenario: after a reset or a load they are made anew (numbered on
  // from the last ones). True when they were; then every client needs readvertise().
  bool refresh_channels(const Station& station);
  // Withdraws the previous channels (if there were any), forgets the client's subscriptions, and
  // advertises the current channels.
  void readvertise(FoxgloveClient& client, Outbox& out) const;
  // A new client: the server info and the channels.
  void greet(Outbox& out) const;
  // A request of the client (a text frame): subscribe or unsubscribe; anything else is ignored.
  void request(FoxgloveClient& client, const std::string& text) const;

  // The tick-th broadcast (counted from 1, clients or not): tracks whether the regions changed.
  FoxgloveTick begin_tick(const Frame& frame, const Scenario& scenario, std::uint64_t tick, double rate_hz);

 private:
  std::uint64_t generation_ = 0;
  std::vector<FoxgloveChannel> channels_, previous_;
  std::uint32_t next_channel_id_ = 1;
  std::uint64_t regions_version_ = 0;
  bool has_regions_ = false;
  std::uint64_t regions_tick_ = 0;        // the tick the regions last went out in
  mutable std::size_t regions_bytes_ = 0;  // the size of the last scene with the regions
  friend class FoxgloveTick;
};

// The regions' share of a Foxglove client's feed: a changed Z goes out when the last scene with the
// regions, spread over the time since, is within this many bytes a second (at 1000 UAVs on 1000 x 1000
// cells that scene is about 7.4 MB, one cube per run of cells: every 3.7 s; on small maps every change).
inline constexpr double kFoxgloveRegionsBytesPerSecond = 2e6;

// One tick of the Foxglove protocol: every subscription gets its channel's message. The scene goes out
// at half the rate (and with the regions when the subscription is new, or when they changed and the
// budget above allows); each scene text is made once, for the first client that needs it.
class FoxgloveTick {
 public:
  void send(FoxgloveClient& client, Outbox& out);

 private:
  friend class FoxgloveBroadcast;
  FoxgloveTick(const FoxgloveBroadcast& broadcast, const Frame& frame, const Scenario& scenario,
               bool regions_changed, bool scene_tick)
      : broadcast_(broadcast), frame_(frame), scenario_(scenario), regions_changed_(regions_changed),
        scene_tick_(scene_tick) {}
  const FoxgloveBroadcast& broadcast_;
  const Frame& frame_;
  const Scenario& scenario_;
  bool regions_changed_, scene_tick_;
  std::string scene_text_, scene_regions_text_;
};

}  // namespace ef::server
