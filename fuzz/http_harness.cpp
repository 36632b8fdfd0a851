// The HTTP fuzzer's path (harnesses.hpp): websocketpp's parser with the ground station's bounded body,
// then the API with the request it parsed, as web_server.cpp hands it over. C++17, as web_server.cpp.
#include <websocketpp/http/constants.hpp>

#include <string>

#include "harnesses.hpp"
#include "server/bounded_request.hpp"
#include "server/station.hpp"
#include "station_fixture.hpp"

namespace ef::fuzz {

void http_request(const std::uint8_t* data, std::size_t size) {
  server::BoundedRequest request;
  try {
    // In the pieces a socket might deliver them in: the parser keeps its state between reads.
    std::size_t at = 0;
    while (at < size && !request.ready()) {
      const std::size_t piece = std::min<std::size_t>(size - at, 1 + data[at] % 512);
      const std::size_t used = request.consume(reinterpret_cast<const char*>(data) + at, piece);
      if (used == 0) break;
      at += used;
    }
  } catch (const websocketpp::http::exception&) {
    return;  // answered 400 (or 431) by the HTTP layer
  }
  if (!request.ready()) return;
  std::string path = request.get_uri();
  if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
  if (path.rfind("/api/", 0) != 0 || request.oversized()) return;
  server::Station& station = fixture_station();
  const server::HttpReply reply = station.handle({request.get_method(), path, request.get_body(), "fuzz"});
  // Keep the station as it was: an accepted event or a control is undone.
  if (reply.status < 300 && request.get_method() == "POST")
    station.handle({"POST", "/api/control", R"({"action": "reset"})", "fuzz"});
}

}  // namespace ef::fuzz
