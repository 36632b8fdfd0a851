// The ground station the server fuzzers talk to: fuzz/station/tiny.yaml, paused, built once.
#pragma once

#include "server/station.hpp"

namespace ef::fuzz {

server::Station& fixture_station();

}  // namespace ef::fuzz
