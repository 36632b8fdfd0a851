// The JSON API of cli.md against the real server on loopback: state, valid and invalid events (a
// scripted barrage of malformed requests that must change nothing), the token, the rate limit, the
// body limit, the WebSocket client limit and the controls. HTTP is spoken over plain sockets here, so
// the client shares no code with the server.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "core/error.hpp"
#include "http_client.hpp"
#include "loopback.hpp"
#include "server/station.hpp"
#include "server/web_server.hpp"

namespace ef::server {
namespace {

using namespace test;

TEST(Api, StateHasTheNormativeKeys) {
  LiveServer server;
  const Reply reply = request(server.port(), "GET", "/api/state");
  ASSERT_EQ(reply.status, 200) << reply.body;
  const json doc = reply.doc();
  ASSERT_TRUE(doc.is_object());
  EXPECT_TRUE(doc["time"].is_number());
  ASSERT_EQ(doc["vehicles"].size(), 4u);
  for (const auto& v : doc["vehicles"]) {
    EXPECT_TRUE(v["id"].is_string());
    ASSERT_EQ(v["position"].size(), 3u);
    const std::string status = v["status"];
    EXPECT_TRUE(status == "free" || status == "assigned" || status == "serving" || status == "failed") << status;
  }
  EXPECT_EQ(doc["vehicles"][0]["id"], "uav1");
  EXPECT_TRUE(doc["events"].is_array());
  EXPECT_NE(reply.head.find("application/json"), std::string::npos);
}

TEST(Api, ValidEventIsCreatedAndServed) {
  LiveServer server;
  // A live session outlasts the scenario's own events: idle first, long enough for a batch mission
  // without events to have closed.
  server.station().advance(15.0);
  const Reply created = request(server.port(), "POST", "/api/events", R"({"position": [0.8, 3.0], "uavs": 2})");
  ASSERT_EQ(created.status, 201) << created.body;
  const int id = created.doc()["id"];
  const json state = request(server.port(), "GET", "/api/state").doc();
  ASSERT_EQ(state["events"].size(), 1u);
  EXPECT_EQ(state["events"][0]["id"], id);
  EXPECT_EQ(state["events"][0]["uavs"], 2);
  EXPECT_NEAR(state["events"][0]["position"][0].get<double>(), 0.8, 1e-9);
  EXPECT_NEAR(state["events"][0]["position"][1].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(state["events"][0]["served"], false);
  // The simulation serves it: two UAVs become assigned, then the event is served.
  bool assigned = false, served = false;
  for (int k = 0; k < 300 && !served; ++k) {
    server.station().advance(0.1);
    const json now = request(server.port(), "GET", "/api/state").doc();
    int busy = 0;
    for (const auto& v : now["vehicles"]) busy += v["status"] != "free" ? 1 : 0;
    assigned = assigned || busy == 2;
    served = now["events"][0]["served"].get<bool>();
  }
  EXPECT_TRUE(assigned);
  EXPECT_TRUE(served);
}

TEST(Api, MalformedBarrageChangesNothing) {
  LiveServer server;
  const int port = server.port();
  const std::string before = request(port, "GET", "/api/state").body;
  const std::vector<std::string> bodies = {
      "",
      "{",
      "null",
      "[]",
      "\"text\"",
      "{\"position\": [1, 1]}",
      "{\"uavs\": 1}",
      "{\"position\": [1, 1], \"uavs\": 1, \"extra\": 0}",
      "{\"position\": [1], \"uavs\": 1}",
      "{\"position\": [1, 1, 1], \"uavs\": 1}",
      "{\"position\": \"1,1\", \"uavs\": 1}",
      "{\"position\": [\"1\", 1], \"uavs\": 1}",
      "{\"position\": [1, null], \"uavs\": 1}",
      "{\"position\": [1, 1], \"uavs\": 0}",
      "{\"position\": [1, 1], \"uavs\": -3}",
      "{\"position\": [1, 1], \"uavs\": 5}",
      "{\"position\": [1, 1], \"uavs\": 1.5}",
      "{\"position\": [1, 1], \"uavs\": \"2\"}",
      "{\"position\": [1, 1], \"uavs\": 99999999999999999999}",
      "{\"position\": [-0.1, 1], \"uavs\": 1}",
      "{\"position\": [1, 4.01], \"uavs\": 1}",
      "{\"position\": [2.0, 2.0], \"uavs\": 1}",  // the obstacle
      "{\"position\": [1e400, 1], \"uavs\": 1}",
      "{\"position\": [NaN, 1], \"uavs\": 1}",
      "{\"position\": [1, 1], \"uavs\": 1}}",
      "{\"position\": [1, 1], \"position\": [1, 1] \"uavs\": 1}",
      std::string(20000, '['),
      std::string("\xff\xfe\x00\x01", 4),
  };
  int refused = 0;
  for (const auto& body : bodies) {
    const Reply reply = request(port, "POST", "/api/events", body);
    EXPECT_EQ(reply.status, 400) << "body: " << body.substr(0, 80) << " -> " << reply.body;
    EXPECT_TRUE(reply.doc().contains("error")) << reply.body;
    refused += reply.status == 400;
  }
  EXPECT_EQ(refused, static_cast<int>(bodies.size()));
  // Bodies over 64 KiB, whatever their size: 400 with a reason (cli.md), never websocketpp's 413.
  for (const std::size_t size : {std::size_t{64 * 1024 + 1}, std::size_t{70000}, std::size_t{3 * 1024 * 1024}}) {
    std::string body = "{\"position\": [1, 1], \"uavs\": 1, \"pad\": \"";
    body += std::string(size - body.size() - 2, 'x') + "\"}";
    ASSERT_EQ(body.size(), size);
    const Reply reply = request(port, "POST", "/api/events", body);
    EXPECT_EQ(reply.status, 400) << size << " bytes: " << reply.body;
    EXPECT_NE(reply.body.find("request body over 65536 bytes"), std::string::npos) << size << " bytes: " << reply.body;
  }
  // Exactly 64 KiB is read whole (and refused for its content, not its size).
  {
    std::string body = "{\"position\": [1, 1], \"uavs\": 1, \"pad\": \"";
    body += std::string(64 * 1024 - body.size() - 2, 'x') + "\"}";
    const Reply reply = request(port, "POST", "/api/events", body);
    EXPECT_EQ(reply.status, 400);
    EXPECT_EQ(reply.body.find("request body over"), std::string::npos) << reply.body;
  }
  // A declared length far beyond what is sent is answered at once, not after a timeout.
  {
    const int fd = connect_to(port);
    ASSERT_GE(fd, 0);
    send_all(fd, "POST /api/events HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999999\r\n\r\n{}");
    const auto start = std::chrono::steady_clock::now();
    const Reply answer = read_reply(fd);
    ::close(fd);
    EXPECT_EQ(answer.status, 400) << answer.head;
    EXPECT_TRUE(answer.doc().contains("error")) << answer.body;
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
  }
  // A body beyond what the server drains (8 MiB) ends early: the sender may see its connection reset,
  // but an answer, if one arrives, is the 400, and the server keeps serving.
  {
    const Reply reply = request(port, "POST", "/api/events", std::string(12 * 1024 * 1024, ' '));
    EXPECT_TRUE(reply.status == 400 || reply.status == 0) << reply.head;
    EXPECT_EQ(request(port, "GET", "/api/state").status, 200);
  }
  // Wrong methods and paths, raw garbage on the socket.
  EXPECT_EQ(request(port, "GET", "/api/events").status, 405);
  EXPECT_EQ(request(port, "DELETE", "/api/state").status, 405);
  EXPECT_EQ(request(port, "GET", "/api/nothing").status, 404);
  EXPECT_EQ(request(port, "GET", "/../../etc/passwd").status, 404);
  for (const std::string& garbage : std::vector<std::string>{"\r\n\r\n", "GET\r\n\r\n", "POST /api/events HTTP/1.1\r\nContent-Length: -1\r\n\r\n",
                                    "POST /api/events HTTP/1.1\r\nContent-Length: 99999999999999\r\n\r\n{}",
                                    std::string(10000, 'A') + "\r\n\r\n"}) {
    const int fd = connect_to(port);
    ASSERT_GE(fd, 0);
    send_all(fd, garbage);
    read_reply(fd);
    ::close(fd);
  }
  // Bad controls change nothing either.
  for (const std::string body : {"{}", "{\"action\": 3}", "{\"action\": \"fly\"}", "{\"action\": \"speed\", \"speed\": 3}",
                                 "{\"action\": \"load\", \"scenario\": \"../field.yaml\"}",
                                 "{\"action\": \"load\", \"scenario\": \"/etc/passwd\"}",
                                 "{\"action\": \"fail\", \"vehicle\": \"uav9\"}", "{\"action\": \"pause\", \"speed\": 1}"}) {
    EXPECT_EQ(request(port, "POST", "/api/control", body).status, 400) << body;
  }
  // Still alive, and nothing changed.
  EXPECT_EQ(request(port, "GET", "/api/state").body, before);
}

TEST(Api, EventRateLimitPerClient) {
  LiveServer server;
  int created = 0, limited = 0, first_limit_after = -1;
  for (int k = 0; k < 200 && limited < 5; ++k) {
    const Reply reply = request(server.port(), "POST", "/api/events", R"({"position": [0.5, 1.5], "uavs": 1})");
    if (reply.status == 201) ++created;
    if (reply.status == 429) {
      if (first_limit_after < 0) first_limit_after = created;
      ++limited;
    }
    ASSERT_TRUE(reply.status == 201 || reply.status == 429) << reply.status << " " << reply.body;
  }
  EXPECT_GT(limited, 0);
  // A sliding window that starts empty lets the first 20 through.
  EXPECT_GE(first_limit_after, kEventsPerSecond);
  // Refused events were not added.
  EXPECT_EQ(static_cast<int>(request(server.port(), "GET", "/api/state").doc()["events"].size()), created);
}

TEST(Api, TokenIsRequiredWhenSet) {
  LiveServer server("s3cret-token");
  const int port = server.port();
  EXPECT_EQ(request(port, "GET", "/api/state").status, 401);
  EXPECT_EQ(request(port, "GET", "/").status, 401);
  EXPECT_EQ(request(port, "GET", "/api/state?token=wrong").status, 401);
  EXPECT_EQ(request(port, "GET", "/api/state", "", "Authorization: Bearer s3cret-tokeX\r\n").status, 401);
  EXPECT_EQ(request(port, "POST", "/api/events", R"({"position": [1, 1], "uavs": 1})").status, 401);
  EXPECT_EQ(request(port, "GET", "/api/state?token=s3cret-token").status, 200);
  EXPECT_EQ(request(port, "GET", "/api/state", "", "Authorization: Bearer s3cret-token\r\n").status, 200);
  EXPECT_EQ(request(port, "POST", "/api/events?token=s3cret-token", R"({"position": [1, 1], "uavs": 1})").status, 201);
  // The refused event did not land; the accepted one did.
  EXPECT_EQ(request(port, "GET", "/api/state?token=s3cret-token").doc()["events"].size(), 1u);
}

TEST(Api, NonLoopbackNeedsToken) {
  StationOptions options;
  options.scenario_file = kScenarios / "field.yaml";
  Station station(options);
  ServerOptions open;
  open.host = "0.0.0.0";
  open.port = 0;
  EXPECT_THROW(WebServer(station, open), InputError);
  EXPECT_TRUE(is_loopback_host("127.0.0.1"));
  EXPECT_TRUE(is_loopback_host("::1"));
  EXPECT_TRUE(is_loopback_host("localhost"));
  EXPECT_FALSE(is_loopback_host("0.0.0.0"));
  EXPECT_THROW(is_loopback_host("not-an-address"), InputError);
}

TEST(Api, ServesTheEmbeddedPage) {
  LiveServer server;
  const Reply page = request(server.port(), "GET", "/");
  ASSERT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<canvas id=\"map\""), std::string::npos);
  EXPECT_NE(page.body.find("app.js"), std::string::npos);
  const Reply script = request(server.port(), "GET", "/app.js");
  ASSERT_EQ(script.status, 200);
  EXPECT_GT(script.body.size(), 1000u);
  EXPECT_NE(script.head.find("javascript"), std::string::npos) << script.head;
}

TEST(Api, ControlsPauseSpeedResetLoadFail) {
  LiveServer server;
  const int port = server.port();
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "speed", "speed": 10})").status, 200);
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "resume"})").status, 200);
  EXPECT_EQ(request(port, "GET", "/api/state").doc()["speed"], 10.0);
  // The clock thread belongs to Station::start(), which LiveServer leaves stopped: advance by hand.
  server.station().advance(0.5);
  EXPECT_GT(request(port, "GET", "/api/state").doc()["time"].get<double>(), 0.0);
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "pause"})").doc()["paused"], true);
  // Failure toggle.
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "fail", "vehicle": "uav2"})").status, 200);
  EXPECT_EQ(request(port, "GET", "/api/state").doc()["vehicles"][1]["status"], "failed");
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "fail", "vehicle": "uav2"})").status, 200);
  EXPECT_NE(request(port, "GET", "/api/state").doc()["vehicles"][1]["status"], "failed");
  // Reset puts the clock back to zero and forgets events.
  ASSERT_EQ(request(port, "POST", "/api/events", R"({"position": [1, 1], "uavs": 1})").status, 201);
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "reset"})").status, 200);
  json state = request(port, "GET", "/api/state").doc();
  EXPECT_EQ(state["time"], 0.0);
  EXPECT_TRUE(state["events"].empty());
  // Load another scenario of the folder.
  const json listing = request(port, "GET", "/api/scenarios").doc();
  EXPECT_NE(std::find(listing["scenarios"].begin(), listing["scenarios"].end(), "pair.yaml"), listing["scenarios"].end());
  EXPECT_EQ(request(port, "POST", "/api/control", R"({"action": "load", "scenario": "pair.yaml"})").status, 200);
  state = request(port, "GET", "/api/state").doc();
  ASSERT_EQ(state["vehicles"].size(), 2u);
  EXPECT_EQ(state["vehicles"][0]["id"], "alpha");
  // The fleet is now 2: three UAVs are too many.
  EXPECT_EQ(request(port, "POST", "/api/events", R"({"position": [1, 1], "uavs": 3})").status, 400);
}

TEST(Api, AtMost64WebSocketClients) {
  LiveServer server;
  std::vector<int> sockets;
  for (int k = 0; k < kMaxWebSocketClients; ++k) {
    const auto [fd, status] = open_websocket(server.port(), k % 2 ? "foxglove.websocket.v1" : "eventfleet.v1");
    EXPECT_EQ(status, 101) << "client " << k;
    sockets.push_back(fd);
  }
  const auto [extra, status] = open_websocket(server.port(), "eventfleet.v1");
  EXPECT_EQ(status, 503);
  ::close(extra);
  // HTTP still works while the WebSocket slots are full.
  EXPECT_EQ(request(server.port(), "GET", "/api/state").status, 200);
  for (int fd : sockets) ::close(fd);
}

}  // namespace
}  // namespace ef::server
