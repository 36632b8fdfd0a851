// The fleet's topics: the heartbeat period (topics.hpp).
#include "bridge/topics.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "core/error.hpp"

namespace ef::bridge {

std::chrono::nanoseconds heartbeat_period() {
  const char* text = std::getenv("EVENTFLEET_HEARTBEAT_PERIOD");
  if (!text || !*text) return std::chrono::milliseconds(250);
  char* end = nullptr;
  errno = 0;
  const double seconds = std::strtod(text, &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(seconds) || seconds < 0.001 || seconds > 60.0)
    throw InputError(std::string("EVENTFLEET_HEARTBEAT_PERIOD: '") + text + "' is not a number of seconds in [0.001, 60]");
  return std::chrono::nanoseconds(static_cast<std::int64_t>(seconds * 1e9));
}

}  // namespace ef::bridge
