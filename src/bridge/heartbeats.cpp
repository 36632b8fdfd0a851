// Heartbeats on wall time (heartbeats.hpp).
#include "bridge/heartbeats.hpp"

#include <algorithm>

namespace ef::bridge {

Heartbeats::Heartbeats(Writer<HeartbeatMsg>& writer, std::uint32_t sender, std::uint64_t incarnation,
                       std::chrono::nanoseconds period)
    : thread_([this, &writer, sender, incarnation, period] {
        HeartbeatMsg msg{};
        msg.vehicle = sender;
        msg.incarnation = incarnation;
        while (!stop_.load()) {
          msg.period = finished_.load();
          try {
            writer.write(msg);
          } catch (const BridgeError&) {
            // The next one may pass; the peers judge by their absence.
          }
          // Sleep in short slices, so that the destructor does not wait a long period out.
          const auto until = std::chrono::steady_clock::now() + period;
          while (!stop_.load() && std::chrono::steady_clock::now() < until)
            std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(period, std::chrono::milliseconds(20)));
        }
      }) {}

Heartbeats::~Heartbeats() {
  stop_ = true;
  thread_.join();
}

}  // namespace ef::bridge
