// An HTTP and WebSocket client over plain loopback sockets for the server tests, sharing no code with
// the server, and a live server on a free port.
#pragma once

#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "loopback.hpp"
#include "server/station.hpp"
#include "server/web_server.hpp"

namespace ef::server::test {

using json = nlohmann::json;
inline const std::filesystem::path kScenarios = std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "tests/server/scenarios";

struct Reply {
  int status = 0;
  std::string head, body;
  json doc() const { return json::parse(body, nullptr, false); }
};


// Reads an HTTP response: the head, then Content-Length bytes of body (or up to EOF).
inline Reply read_reply(int fd) {
  std::string data;
  char buffer[8192];
  std::size_t head_end = std::string::npos;
  std::optional<std::size_t> length;
  while (true) {
    if (head_end == std::string::npos) {
      head_end = data.find("\r\n\r\n");
      if (head_end != std::string::npos) {
        std::string lower = data.substr(0, head_end);
        for (auto& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        const auto at = lower.find("content-length:");
        if (at != std::string::npos) length = std::stoul(lower.substr(at + 15));
      }
    }
    if (head_end != std::string::npos && length && data.size() >= head_end + 4 + *length) break;
    const auto n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    data.append(buffer, static_cast<std::size_t>(n));
  }
  Reply reply;
  if (data.rfind("HTTP/1.1 ", 0) == 0) reply.status = std::stoi(data.substr(9, 3));
  if (head_end != std::string::npos) {
    reply.head = data.substr(0, head_end);
    reply.body = data.substr(head_end + 4);
  }
  return reply;
}

inline Reply request(int port, const std::string& method, const std::string& target, const std::string& body = "",
              const std::string& extra_headers = "") {
  const int fd = connect_to(port);
  if (fd < 0) return {};
  std::string text = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + extra_headers;
  if (!body.empty() || method == "POST") text += "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  text += "Connection: close\r\n\r\n" + body;
  send_all(fd, text);
  Reply reply = read_reply(fd);
  ::close(fd);
  return reply;
}

// A server on a free loopback port, its clock paused unless a test advances it.
class LiveServer {
 public:
  explicit LiveServer(std::string token = {}) {
    StationOptions options;
    options.scenario_file = kScenarios / "field.yaml";
    options.scenario_dir = kScenarios;
    options.paused = true;
    station_ = std::make_unique<Station>(options);
    ServerOptions server;
    server.port = 0;
    server.token = std::move(token);
    web_ = std::make_unique<WebServer>(*station_, server);
    thread_ = std::thread([this] { web_->run(); });
  }
  ~LiveServer() {
    web_->stop();
    thread_.join();
  }
  int port() const { return web_->port(); }
  Station& station() { return *station_; }

 private:
  std::unique_ptr<Station> station_;
  std::unique_ptr<WebServer> web_;
  std::thread thread_;
};

// Opens a WebSocket with a hand-written handshake; returns the socket and the status code.
inline std::pair<int, int> open_websocket(int port, const std::string& protocol) {
  const int fd = connect_to(port);
  send_all(fd, "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
               "Sec-WebSocket-Protocol: " + protocol + "\r\n\r\n");
  std::string head;
  char c;
  while (head.find("\r\n\r\n") == std::string::npos && ::recv(fd, &c, 1, 0) == 1) head += c;
  const int status = head.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(head.substr(9, 3)) : 0;
  return {fd, status};
}

}  // namespace ef::server::test
