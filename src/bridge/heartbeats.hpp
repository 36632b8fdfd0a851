// Heartbeats on wall time (topics.hpp, rt/eventfleet/heartbeats): a thread of its own publishes one every
// heartbeat period, whatever the lock-step is doing, until the object is destroyed. The UAV processes send
// theirs (the ground judges them unreachable by their absence), and so does the ground (a UAV that hears
// neither a Tick nor the ground holds, then lands: uav_process.hpp).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "bridge/dds.hpp"
#include "bridge/messages.hpp"

namespace ef::bridge {

// The sender id of the ground's heartbeats.
inline constexpr std::uint32_t kGroundSender = 0xFFFFFFFFu;

class Heartbeats {
 public:
  // `incarnation`: the process's (its hello and its reports carry the same).
  Heartbeats(Writer<HeartbeatMsg>& writer, std::uint32_t sender, std::uint64_t incarnation, std::chrono::nanoseconds period);
  ~Heartbeats();
  Heartbeats(const Heartbeats&) = delete;
  Heartbeats& operator=(const Heartbeats&) = delete;
  // The last control period finished (carried by the next heartbeats).
  void finished(std::uint64_t period) { finished_ = period; }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> finished_{0};
  std::thread thread_;
};

}  // namespace ef::bridge
