// The server under abuse on loopback (issue 12): slow and incomplete requests, lying lengths, malformed
// requests, many connections at once, path traversal, bad WebSocket frames and floods. After each, the
// state is byte-identical and the server answers within 1 s.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "http_client.hpp"

namespace ef::server {
namespace {

using namespace test;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// The server still answers, within 1 s, with the state it had.
void expect_unchanged(int port, const std::string& before) {
  const auto start = Clock::now();
  const Reply reply = request(port, "GET", "/api/state");
  EXPECT_LT(seconds_since(start), 1.0);
  EXPECT_EQ(reply.status, 200);
  EXPECT_EQ(reply.body, before);
}

void expect_error_document(const Reply& reply, int status) {
  EXPECT_EQ(reply.status, status) << reply.head;
  EXPECT_TRUE(reply.doc().is_object() && reply.doc().contains("error")) << reply.head << "\n" << reply.body;
  EXPECT_NE(reply.head.find("application/json"), std::string::npos) << reply.head;
}

Reply raw_exchange(int port, const std::string& bytes) {
  const int fd = connect_to(port);
  send_all(fd, bytes);
  Reply reply = read_reply(fd);
  ::close(fd);
  return reply;
}

TEST(Abuse, MalformedRequestsGetTheApiErrorDocument) {
  LiveServer server;
  const int port = server.port();
  const std::string before = request(port, "GET", "/api/state").body;
  // A header line without a colon, a broken request line, an HTTP/1.0 POST without Content-Length, a
  // bad WebSocket version; a header too long (431, RFC 6585).
  expect_error_document(raw_exchange(port, "GET /api/state HTTP/1.1\r\nHost: x\r\nno colon here\r\n\r\n"), 400);
  expect_error_document(raw_exchange(port, "GET /api/state HTTX\r\n\r\n"), 400);
  expect_error_document(raw_exchange(port, "POST /api/events HTTP/1.0\r\nHost: x\r\n\r\n{\"position\": [1, 1], \"uavs\": 1}"), 400);
  expect_error_document(raw_exchange(port, "GET /ws HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                           "Sec-WebSocket-Version: 99\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n"),
                        400);
  expect_error_document(raw_exchange(port, "GET /api/state HTTP/1.1\r\nHost: x\r\nX: " + std::string(40000, 'a') + "\r\n\r\n"), 431);
  expect_unchanged(port, before);
}

TEST(Abuse, IncompleteRequestsAreAnswered408InBoundedTime) {
  LiveServer server;
  const int port = server.port();
  const std::string before = request(port, "GET", "/api/state").body;
  const double limit = std::chrono::duration<double>(kRequestTimeout).count();
  // A lying Content-Length, headers that never end, and a slowloris trickle of one byte per 100 ms.
  const std::vector<std::string> starts = {"POST /api/events HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\n{}",
                                           "GET /api/state HTTP/1.1\r\nHost: x\r\n"};
  std::vector<int> held;
  for (int k = 0; k < 20; ++k) {
    held.push_back(connect_to(port));
    send_all(held.back(), starts[static_cast<std::size_t>(k) % starts.size()]);
  }
  const auto start = Clock::now();
  std::thread trickle([&] {
    const int fd = connect_to(port);
    const std::string text = "GET /api/state HTTP/1.1\r\nHost: x\r\nX-Slow: " + std::string(200, 'z');
    for (char c : text) {
      if (!send_all(fd, std::string(1, c))) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::close(fd);
  });
  const int slow = connect_to(port);
  send_all(slow, "GET /api/state HTTP/1.1\r\nHost: x\r\nX-Slow: ");
  // Meanwhile the server answers others at once.
  for (int k = 0; k < 5; ++k) expect_unchanged(port, before);
  for (int fd : held) {
    const Reply reply = read_reply(fd);
    expect_error_document(reply, 408);
    ::close(fd);
  }
  const double took = seconds_since(start);
  EXPECT_LT(took, limit + 1.0);
  EXPECT_GT(took, limit - 1.0);
  // A slow sender that keeps sending is timed out all the same: the deadline runs from the accept.
  for (int k = 0; k < 10; ++k) send_all(slow, "a");
  expect_error_document(read_reply(slow), 408);
  ::close(slow);
  trickle.join();
  expect_unchanged(port, before);
}

TEST(Abuse, ManyConcurrentConnectionsAreAllAnswered) {
  LiveServer server;
  const int port = server.port();
  const std::string before = request(port, "GET", "/api/state").body;
  constexpr int kConnections = 150;
  std::vector<int> fds;
  for (int k = 0; k < kConnections; ++k) fds.push_back(connect_to(port));
  for (int fd : fds) ASSERT_GE(fd, 0);
  for (int fd : fds) send_all(fd, "GET /api/state HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  int answered = 0;
  for (int fd : fds) {
    const Reply reply = read_reply(fd);
    answered += reply.status == 200 && reply.body == before;
    ::close(fd);
  }
  EXPECT_EQ(answered, kConnections);
  expect_unchanged(port, before);
}

TEST(Abuse, PathTraversalFindsNothingOutsideTheEmbeddedPage) {
  LiveServer server;
  const int port = server.port();
  const std::string before = request(port, "GET", "/api/state").body;
  for (const std::string path : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd", "//etc/passwd", "/app.js/../../../etc/passwd",
                                 "/..%2f..%2fetc%2fpasswd", "/index.html%00.txt", "/./index.html", "/api/../../etc/passwd",
                                 "/api/state/../../x", "/C:/Windows/win.ini", "/\\..\\..\\etc\\passwd"}) {
    const Reply reply = request(port, "GET", path);
    EXPECT_TRUE(reply.status == 404 || reply.status == 400 || reply.status == 405) << path << " -> " << reply.status;
    EXPECT_EQ(reply.body.find("root:"), std::string::npos) << path;
    EXPECT_TRUE(reply.doc().contains("error")) << path << " -> " << reply.body;
  }
  expect_unchanged(port, before);
}

// A client frame, masked as RFC 6455 section 5.3 requires of clients.
std::string client_frame(int opcode, const std::string& payload, bool fin = true) {
  std::string f;
  f += static_cast<char>((fin ? 0x80 : 0x00) | opcode);
  const std::size_t n = payload.size();
  if (n < 126) {
    f += static_cast<char>(0x80 | n);
  } else if (n < 65536) {
    f += static_cast<char>(0x80 | 126);
    f += static_cast<char>(n >> 8);
    f += static_cast<char>(n & 0xff);
  } else {
    f += static_cast<char>(0x80 | 127);
    for (int i = 7; i >= 0; --i) f += static_cast<char>((n >> (8 * i)) & 0xff);
  }
  const std::array<unsigned char, 4> mask{0x12, 0x34, 0x56, 0x78};
  for (unsigned char m : mask) f += static_cast<char>(m);
  for (std::size_t i = 0; i < n; ++i) f += static_cast<char>(static_cast<unsigned char>(payload[i]) ^ mask[i % 4]);
  return f;
}

// Reads server frames until a close frame (its status code) or the end of the connection (0) or 5 s of
// silence (-1).
int close_code(int fd) {
  std::string data;
  char buffer[65536];
  while (true) {
    // Parse whole frames off the front.
    while (data.size() >= 2) {
      const int opcode = static_cast<unsigned char>(data[0]) & 0x0f;
      std::size_t len = static_cast<unsigned char>(data[1]) & 0x7f, head = 2;
      if (len == 126) {
        if (data.size() < 4) break;
        len = (static_cast<std::size_t>(static_cast<unsigned char>(data[2])) << 8) | static_cast<unsigned char>(data[3]);
        head = 4;
      } else if (len == 127) {
        if (data.size() < 10) break;
        len = 0;
        for (int i = 0; i < 8; ++i) len = (len << 8) | static_cast<unsigned char>(data[2 + static_cast<std::size_t>(i)]);
        head = 10;
      }
      if (data.size() < head + len) break;
      if (opcode == 0x8) {
        if (len < 2) return 1005;
        return (static_cast<unsigned char>(data[head]) << 8) | static_cast<unsigned char>(data[head + 1]);
      }
      data.erase(0, head + len);
    }
    const auto n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n == 0) return 0;
    if (n < 0) return -1;
    data.append(buffer, static_cast<std::size_t>(n));
  }
}

TEST(Abuse, BadWebSocketFramesCloseOnlyTheirOwnConnection) {
  LiveServer server;
  const int port = server.port();
  const std::string before = request(port, "GET", "/api/state").body;
  // A bystander on the page's protocol, open all along.
  auto [bystander, bystander_status] = open_websocket(port, "eventfleet.v1");
  ASSERT_EQ(bystander_status, 101);
  struct Case {
    const char* what;
    std::vector<std::string> frames;
    int code;  // the close code RFC 6455 section 7.4.1 gives for it
  };
  const std::string subscribe = R"({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 1}]})";
  const std::vector<Case> cases = {
      {"an oversized text frame", {client_frame(0x1, std::string(70000, ' '))}, 1009},
      {"a message oversized in fragments",
       {client_frame(0x1, std::string(40000, ' '), false), client_frame(0x0, std::string(40000, ' '), true)}, 1009},
      {"bad UTF-8 in a text frame", {client_frame(0x1, std::string("{\"op\": \"\xff\xfe\"}"))}, 1007},
      {"a continuation with nothing to continue", {client_frame(0x0, "abc")}, 1002},
      {"a reserved opcode", {client_frame(0x3, "abc")}, 1002},
      {"an unmasked frame", {std::string("\x81\x03" "abc", 5)}, 1002},
  };
  for (const std::string protocol : {"foxglove.websocket.v1", "eventfleet.v1"}) {
    for (const Case& c : cases) {
      auto [fd, status] = open_websocket(port, protocol);
      ASSERT_EQ(status, 101) << c.what;
      for (const auto& frame : c.frames) send_all(fd, frame);
      EXPECT_EQ(close_code(fd), c.code) << protocol << ": " << c.what;
      ::close(fd);
      expect_unchanged(port, before);
    }
    // A valid message in fragments is taken whole, and the connection stays open.
    auto [fd, status] = open_websocket(port, protocol);
    ASSERT_EQ(status, 101);
    send_all(fd, client_frame(0x1, subscribe.substr(0, 10), false));
    send_all(fd, client_frame(0x0, subscribe.substr(10, 20), false));
    send_all(fd, client_frame(0x0, subscribe.substr(30), true));
    send_all(fd, client_frame(0x8, std::string("\x03\xe8", 2)));  // then a normal close (1000)
    EXPECT_EQ(close_code(fd), 1000) << protocol;
    ::close(fd);
  }
  // The bystander still receives its live state.
  char byte;
  EXPECT_EQ(::recv(bystander, &byte, 1, 0), 1);
  ::close(bystander);
  expect_unchanged(port, before);
}

TEST(Abuse, AFloodBeyondTheRateLimitIsRefusedAndTheServerStaysResponsive) {
  LiveServer server;
  const int port = server.port();
  int created = 0, limited = 0;
  for (int k = 0; k < 300; ++k) {
    const Reply reply = request(port, "POST", "/api/events", R"({"position": [0.5, 1.5], "uavs": 1})");
    created += reply.status == 201;
    if (reply.status == 429) {
      ++limited;
      EXPECT_TRUE(reply.doc().contains("error")) << reply.body;
    }
  }
  EXPECT_GT(limited, 200);
  const std::string state = request(port, "GET", "/api/state").body;
  EXPECT_EQ(static_cast<int>(nlohmann::json::parse(state)["events"].size()), created);
  expect_unchanged(port, state);
}

TEST(Abuse, ServingOffLoopbackWithoutATokenIsRefusedWithExitCode2) {
  const std::string command = std::string(EVENTFLEET_BINARY) + " serve " + (kScenarios / "field.yaml").string() +
                              " --host 0.0.0.0 --port 0 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string output;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = ::pclose(pipe);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2) << output;
  EXPECT_NE(output.find("needs --token"), std::string::npos) << output;
}

}  // namespace
}  // namespace ef::server
