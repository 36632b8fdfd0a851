// One port for everything the ground station serves: the embedded page, the JSON API (cli.md), the
// page's live WebSocket, and the Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1).
// websocketpp lives in web_server.cpp alone: it is slow to compile.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "server/station.hpp"

namespace ef::server {

// Limits of the issue.
inline constexpr int kMaxWebSocketClients = 64;
// A connection that has not delivered its whole request within this is answered 408 and closed, so
// that slow or incomplete requests cannot hold sockets without bound.
inline constexpr std::chrono::milliseconds kRequestTimeout{3000};
// A client whose unsent data passes this is dropped rather than buffered without bound.
inline constexpr std::size_t kMaxBufferedBytes = 4 * 1024 * 1024;

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;        // 0: any free port (see WebServer::port())
  std::string token;      // required unless host is a loopback address; then every request needs it
  double rate_hz = 10.0;  // the live state goes out at 10..20 Hz
  // A WebSocket client with more than this many bytes queued and unsent is dropped (closed with
  // 1008 "client too slow"). Not a command-line option: tests lower it to see the drop quickly.
  std::size_t max_client_backlog = kMaxBufferedBytes;
  // SO_SNDBUF of each accepted connection in bytes; 0 leaves the kernel's own (autotuned, on loopback
  // up to megabytes, which a slow client fills before any backlog builds up). Tests set it.
  int socket_send_buffer = 0;
};

// True for 127.0.0.0/8, ::1 and "localhost". Throws InputError for a host that is not an address.
bool is_loopback_host(const std::string& host);

class WebServer {
 public:
  // Validates the options (InputError: --host, --port, --token, --rate) and binds the port.
  WebServer(Station& station, ServerOptions options);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  int port() const;  // the bound port
  // WebSocket clients dropped so far for passing max_client_backlog (safe from any thread).
  std::uint64_t dropped_clients() const;
  // Serves until stop() (from any thread) or, with handle_signals, SIGINT/SIGTERM.
  void run(bool handle_signals = false);
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ef::server
