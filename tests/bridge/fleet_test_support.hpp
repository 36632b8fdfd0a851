// What the bridge's end-to-end tests share: the --json document without its timing keys, the missions'
// lengths (shorter under ASan), and the host-only DDS configuration of the fleet's processes.
#pragma once

#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

namespace ef::test {

// The Debug build under ASan flies many times slower: shorter missions there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
inline std::string seconds(int release, int sanitized) { return std::to_string(kSanitized ? sanitized : release); }

// The document without the keys that time the run (they differ from run to run of the same mission).
inline nlohmann::json without_timings(nlohmann::json j) {
  if (j.is_object()) {
    for (const char* key : {"seconds", "real_time_factor", "wall_seconds"}) j.erase(key);
    for (auto& [key, value] : j.items()) value = without_timings(value);
  } else if (j.is_array()) {
    for (auto& value : j) value = without_timings(value);
  }
  return j;
}

// This process's DDS: the same host-only configuration the fleet's processes take (app/fleet.cpp).
inline void keep_to_this_host() {
  ::setenv("CYCLONEDDS_URI",
           "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
           "<AllowMulticast>false</AllowMulticast></General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
           "<MaxAutoParticipantIndex>200</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/></Peers>"
           "</Discovery></Domain></CycloneDDS>",
           1);
}

}  // namespace ef::test
