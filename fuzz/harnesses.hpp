// One function per input path the fuzzers drive (fuzz/README.md): the bytes in, every error the path may
// throw for bad input caught, anything else (a crash, a foreign exception, a sanitizer report) left to
// the caller. libFuzzer's entry points (fuzz_*.cpp) and the ordinary suite's replay of the regressions
// (tests/fuzz/) call the same functions.
#pragma once

#include <cstddef>
#include <cstdint>

namespace ef::fuzz {

// YAML text to a validated scenario (scenario/load_scenario.hpp).
void scenario(const std::uint8_t* data, std::size_t size);
// A Moving AI `.map` and a `.scen` file (core/movingai.hpp).
void movingai_map(const std::uint8_t* data, std::size_t size);
void movingai_scen(const std::uint8_t* data, std::size_t size);
// Raw bytes on the ground station's socket: the HTTP request parser (server/bounded_request.hpp), then
// the API (`POST /api/events` and every other route) with what it parsed.
void http_request(const std::uint8_t* data, std::size_t size);
// A Foxglove WebSocket client's text message (server/foxglove_broadcast.hpp), then a broadcast tick.
void foxglove_message(const std::uint8_t* data, std::size_t size);

}  // namespace ef::fuzz
