// Issue 6: "slow clients are dropped rather than buffered without bound". Against the real server on
// loopback, a WebSocket client that completes the handshake and then never reads (a small receive
// buffer, so that the kernel's buffers fill at once) must be closed by the server with 1008 once its
// unsent backlog passes ServerOptions::max_client_backlog, while a client that reads keeps receiving
// the live state and the HTTP API keeps answering. The WebSocket framing (RFC 6455, section 5.2) is
// decoded here by hand, so the client shares no code with the server.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <tuple>

#include "loopback.hpp"
#include "server/station.hpp"
#include "server/web_server.hpp"

namespace ef::server {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
const std::filesystem::path kScenarios = std::filesystem::path(EVENTFLEET_SOURCE_DIR) / "tests/server/scenarios";

using test::connect_to;
using test::send_all;

bool recv_exact(int fd, char* out, std::size_t size) {
  std::size_t got = 0;
  while (got < size) {
    const auto n = ::recv(fd, out + got, size - got, 0);
    if (n <= 0) return false;
    got += static_cast<std::size_t>(n);
  }
  return true;
}

// The page's WebSocket with a hand-written handshake; returns the socket and the HTTP status. The
// reply head is read byte by byte, so that no frame after it is consumed.
std::pair<int, int> open_websocket(int port, int receive_buffer = 0) {
  const int fd = connect_to(port, receive_buffer);
  if (fd < 0) return {-1, 0};
  send_all(fd, "GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
               "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
               "Sec-WebSocket-Protocol: eventfleet.v1\r\n\r\n");
  std::string head;
  char c;
  while (head.find("\r\n\r\n") == std::string::npos && ::recv(fd, &c, 1, 0) == 1) head += c;
  const int status = head.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(head.substr(9, 3)) : 0;
  return {fd, status};
}

struct Frame {
  int opcode = -1;
  std::string payload;
};

// One server-to-client frame (RFC 6455 section 5.2: unmasked, 7/16/64-bit length); nullopt on EOF,
// error or timeout.
std::optional<Frame> read_frame(int fd) {
  unsigned char head[2];
  if (!recv_exact(fd, reinterpret_cast<char*>(head), 2)) return std::nullopt;
  if (head[1] & 0x80u) return std::nullopt;  // a server must not mask
  std::uint64_t length = head[1] & 0x7fu;
  if (length >= 126) {
    unsigned char extended[8];
    const std::size_t bytes = length == 126 ? 2 : 8;
    if (!recv_exact(fd, reinterpret_cast<char*>(extended), bytes)) return std::nullopt;
    length = 0;
    for (std::size_t k = 0; k < bytes; ++k) length = (length << 8) | extended[k];
  }
  if (length > 64u * 1024 * 1024) return std::nullopt;
  Frame frame;
  frame.opcode = head[0] & 0x0f;
  frame.payload.resize(static_cast<std::size_t>(length));
  if (length > 0 && !recv_exact(fd, frame.payload.data(), frame.payload.size())) return std::nullopt;
  return frame;
}

// A client's close frame (masked, as section 5.3 requires of clients) carrying `code`.
std::string close_frame(std::uint16_t code) {
  const unsigned char mask[4] = {0x37, 0xfa, 0x21, 0x3d};
  const unsigned char body[2] = {static_cast<unsigned char>(code >> 8), static_cast<unsigned char>(code & 0xff)};
  std::string frame = {static_cast<char>(0x88), static_cast<char>(0x80 | 2)};
  for (unsigned char m : mask) frame += static_cast<char>(m);
  for (int k = 0; k < 2; ++k) frame += static_cast<char>(body[k] ^ mask[k]);
  return frame;
}

int get_status(int port, std::string* body) {
  const int fd = connect_to(port);
  if (fd < 0) return 0;
  send_all(fd, "GET /api/state HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  std::string data;
  char buffer[8192];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;) data.append(buffer, static_cast<std::size_t>(n));
  ::close(fd);
  if (data.rfind("HTTP/1.1 ", 0) != 0) return 0;
  const auto end = data.find("\r\n\r\n");
  if (body && end != std::string::npos) *body = data.substr(end + 4);
  return std::stoi(data.substr(9, 3));
}

struct Cleanup {
  std::function<void()> run;
  ~Cleanup() { run(); }
};

// Polls `done` every 20 ms until it holds or `seconds` pass.
template <typename F>
bool wait_for(F done, double seconds) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (!done()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

TEST(SlowClient, IsDroppedWhileOthersKeepReceiving) {
  // The hundred-UAV scenario at the highest rate: the whole live state is several KiB, each difference
  // after it (paused: nothing moves) one or two.
  StationOptions options;
  options.scenario_file = kScenarios / "fleet100.yaml";
  options.scenario_dir = kScenarios;
  options.paused = true;  // the state still goes out every tick
  Station station(options);
  ServerOptions server_options;
  server_options.port = 0;
  server_options.rate_hz = 20.0;
  // A lowered limit, so that the drop comes within a second or two instead of after 4 MiB.
  constexpr std::size_t kBacklog = 128 * 1024;
  server_options.max_client_backlog = kBacklog;
  // And a small kernel send buffer per connection: the kernel's autotuned one on loopback takes
  // megabytes (and a time that depends on the machine) before the server's own queue grows at all.
  server_options.socket_send_buffer = 32 * 1024;
  WebServer web(station, server_options);
  std::thread serving([&web] { web.run(); });
  const int port = web.port();
  // Sockets and threads are released however the test ends (an ASSERT returns early).
  int good = -1, slow = -1;
  std::thread reader;
  const Cleanup cleanup{[&] {
    if (good >= 0) ::shutdown(good, SHUT_RDWR);
    if (reader.joinable()) reader.join();
    if (good >= 0) ::close(good);
    if (slow >= 0) ::close(slow);
    web.stop();
    serving.join();
  }};

  // The well-behaved client reads every frame on a thread of its own.
  int good_status = 0;
  std::tie(good, good_status) = open_websocket(port);
  ASSERT_EQ(good_status, 101);
  std::atomic<int> good_texts{0};
  std::atomic<int> good_close_code{0};
  std::atomic<std::size_t> state_bytes{0}, other_bytes{0};  // the largest state message; scenario and regions
  reader = std::thread([fd = good, &good_texts, &good_close_code, &state_bytes, &other_bytes] {
    while (auto frame = read_frame(fd)) {
      if (frame->opcode == 0x1) {
        const json doc = json::parse(frame->payload, nullptr, false);
        if (doc.is_object() && doc.value("type", "") == "live")
          state_bytes = std::max(state_bytes.load(), frame->payload.size());
        else
          other_bytes += frame->payload.size();
        good_texts.fetch_add(1);
      }
      if (frame->opcode == 0x2) other_bytes += frame->payload.size();  // the regions (binary)
      if (frame->opcode == 0x8 && frame->payload.size() >= 2)
        good_close_code = (static_cast<unsigned char>(frame->payload[0]) << 8) | static_cast<unsigned char>(frame->payload[1]);
    }
  });
  ASSERT_TRUE(wait_for([&] { return good_texts.load() >= 3; }, 5.0)) << "the reading client got no live state";

  // The slow client: handshake, then silence.
  int slow_status = 0;
  std::tie(slow, slow_status) = open_websocket(port, /*receive_buffer=*/4096);
  ASSERT_EQ(slow_status, 101);
  EXPECT_EQ(web.dropped_clients(), 0u);
  ASSERT_TRUE(wait_for([&] { return web.dropped_clients() >= 1; }, 15.0)) << "the slow client was never dropped";
  EXPECT_EQ(web.dropped_clients(), 1u) << "only the slow client may be dropped";

  // The server stays responsive: the reading client keeps receiving, the API answers.
  const int texts_at_drop = good_texts.load();
  EXPECT_TRUE(wait_for([&] { return good_texts.load() >= texts_at_drop + 10; }, 5.0))
      << "the reading client stopped receiving after the drop: " << good_texts.load() - texts_at_drop;
  std::string body;
  EXPECT_EQ(get_status(port, &body), 200);
  const json state = json::parse(body, nullptr, false);
  ASSERT_TRUE(state.is_object()) << body.substr(0, 200);
  EXPECT_EQ(state["vehicles"].size(), 100u);

  // The slow client now reads what was still on its way: live state, then a close frame with 1008
  // (policy violation), and nothing after it but the end of the stream once it answers the close.
  std::size_t received = 0;
  int close_code = 0;
  while (auto frame = read_frame(slow)) {
    received += frame->payload.size();
    if (frame->opcode == 0x8) {
      ASSERT_GE(frame->payload.size(), 2u);
      close_code = (static_cast<unsigned char>(frame->payload[0]) << 8) | static_cast<unsigned char>(frame->payload[1]);
      EXPECT_NE(frame->payload.find("too slow"), std::string::npos) << frame->payload;
      break;
    }
    ASSERT_TRUE(frame->opcode == 0x1 || frame->opcode == 0x2) << "the page's feed is text and binary regions, not " << frame->opcode;
  }
  EXPECT_EQ(close_code, 1008) << "no close frame from the server after " << received << " bytes";
  // Bounded: what reached the client is at most the backlog, the write in flight (the scenario, the
  // regions and a state message at most), one tick's state and the two kernel buffers (each at most
  // twice what was set, socket(7)), plus slack; without the drop it would have grown by 20 state
  // messages a second until now.
  const std::size_t bound = kBacklog + other_bytes.load() + 2 * state_bytes.load() + 2 * 32 * 1024 + 2 * 4096 + 64 * 1024;
  EXPECT_LT(received, bound) << "state message " << state_bytes.load() << " bytes, scenario and regions " << other_bytes.load();
  send_all(slow, close_frame(1008));
  char byte;
  const auto end = ::recv(slow, &byte, 1, 0);
  EXPECT_EQ(end, 0) << "the server did not close the TCP connection after the close handshake";

  // Still one drop, and the reading client was never closed.
  EXPECT_EQ(web.dropped_clients(), 1u);
  EXPECT_EQ(good_close_code.load(), 0);
}

}  // namespace
}  // namespace ef::server
