// The Foxglove WebSocket protocol's side of the server (see foxglove_broadcast.hpp).
#include "server/foxglove_broadcast.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "server/codec.hpp"

namespace ef::server {

using json = nlohmann::json;

bool FoxgloveBroadcast::refresh_channels(const Station& station) {
  const std::uint64_t current = station.generation();
  if (current == generation_ && !channels_.empty()) return false;
  previous_ = channels_;
  channels_ = foxglove_channels(*station.scenario(), next_channel_id_);
  next_channel_id_ += static_cast<std::uint32_t>(channels_.size());
  generation_ = current;
  return true;
}

void FoxgloveBroadcast::readvertise(FoxgloveClient& client, Outbox& out) const {
  if (!previous_.empty()) out.text(foxglove_unadvertise(previous_).dump());
  client.subscriptions.clear();
  client.scene_subscriptions_fresh.clear();
  out.text(foxglove_advertise(channels_).dump());
}

void FoxgloveBroadcast::greet(Outbox& out) const {
  out.text(foxglove_server_info(fmt::format("eventfleet-{}", generation_)).dump());
  out.text(foxglove_advertise(channels_).dump());
}

void FoxgloveBroadcast::request(FoxgloveClient& client, const std::string& text) const {
  const json request = json::parse(text, nullptr, false);
  if (!request.is_object() || !request.contains("op") || !request["op"].is_string()) return;
  const std::string op = request["op"].get<std::string>();
  if (op == "subscribe" && request.contains("subscriptions") && request["subscriptions"].is_array()) {
    for (const auto& s : request["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
          !s["channelId"].is_number_unsigned())
        continue;
      const auto sub = s["id"].get<std::uint32_t>();
      const auto channel = s["channelId"].get<std::uint32_t>();
      const bool known = std::any_of(channels_.begin(), channels_.end(), [&](const auto& c) { return c.id == channel; });
      if (!known || client.subscriptions.size() >= 4096) continue;
      client.subscriptions[sub] = channel;
      client.scene_subscriptions_fresh.insert(sub);
    }
  } else if (op == "unsubscribe" && request.contains("subscriptionIds") && request["subscriptionIds"].is_array()) {
    for (const auto& id : request["subscriptionIds"]) {
      if (!id.is_number_unsigned()) continue;
      client.subscriptions.erase(id.get<std::uint32_t>());
      client.scene_subscriptions_fresh.erase(id.get<std::uint32_t>());
    }
  }
}

FoxgloveTick FoxgloveBroadcast::begin_tick(const Frame& frame, const Scenario& scenario, std::uint64_t tick,
                                           double rate_hz) {
  const double rate = std::max(rate_hz, 1e-3);
  const bool due = static_cast<double>(tick - regions_tick_) >= static_cast<double>(regions_bytes_) / kFoxgloveRegionsBytesPerSecond * rate;
  const bool regions_changed = !has_regions_ || (frame.regions().version != regions_version_ && due);
  if (regions_changed) {
    regions_version_ = frame.regions().version;
    regions_tick_ = tick;
    has_regions_ = true;
  }
  const bool scene_tick = tick % std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::lround(rate_hz / 2))) == 0;
  return FoxgloveTick(*this, frame, scenario, regions_changed, scene_tick);
}

void FoxgloveTick::send(FoxgloveClient& client, Outbox& out) {
  const auto& channels = broadcast_.channels_;
  const std::uint64_t stamp = foxglove_time_ns(frame_.time);
  for (const auto& [sub, id] : client.subscriptions) {
    const std::uint32_t channel_id = id;  // a structured binding cannot be captured before clang 16
    const auto channel = std::find_if(channels.begin(), channels.end(), [&](const auto& c) { return c.id == channel_id; });
    if (channel == channels.end()) continue;
    switch (channel->kind) {
      case FoxgloveChannel::Kind::pose:
        if (channel->vehicle >= 0 && channel->vehicle < static_cast<int>(frame_.vehicles.size()))
          out.binary(foxglove_message_frame(
              sub, stamp, foxglove_pose(frame_.vehicles[static_cast<std::size_t>(channel->vehicle)], frame_.time)));
        break;
      case FoxgloveChannel::Kind::scene: {
        const bool fresh = client.scene_subscriptions_fresh.erase(sub) > 0;
        if (!(scene_tick_ || fresh || regions_changed_)) break;
        const bool with_regions = fresh || regions_changed_;
        std::string& text = with_regions ? scene_regions_text_ : scene_text_;
        if (text.empty()) {
          text = foxglove_scene(frame_, scenario_, with_regions);
          if (with_regions) broadcast_.regions_bytes_ = text.size();
        }
        out.binary(foxglove_message_frame(sub, stamp, text));
        break;
      }
      case FoxgloveChannel::Kind::log:
        for (const auto& line : frame_.log) out.binary(foxglove_message_frame(sub, stamp, foxglove_log(line, frame_.time)));
        break;
    }
  }
}

}  // namespace ef::server
