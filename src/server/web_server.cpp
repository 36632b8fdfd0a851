// The ground station's network side on one port (see web_server.hpp): websocketpp over standalone asio,
// HTTP and the WebSocket connections; what goes out on them is page_broadcast's and foxglove_broadcast's.
#include "server/web_server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <atomic>
#include <charconv>
#include <limits>
#include <cassert>
#include <fmt/format.h>
#include <iostream>
#include <map>

#include "core/error.hpp"
#include "server/assets.hpp"
#include "server/bounded_request.hpp"
#include "server/codec.hpp"
#include "server/foxglove_broadcast.hpp"
#include "server/outbox.hpp"
#include "server/page_broadcast.hpp"

namespace ef::server {

namespace {

// websocketpp's response, with the API's error document on every error it would send without a body
// (its own refusals of a request it cannot parse: a header line without a colon, a bad method line, an
// unsupported WebSocket version), so that every 4xx carries {"error": ...} (cli.md).
class ApiResponse : public websocketpp::http::parser::response {
 public:
  std::string raw() const {
    if (get_status_code() < 400 || !get_body().empty()) return response::raw();
    ApiResponse copy = *this;
    const auto code = get_status_code();
    // websocketpp's parse errors come with an empty reason phrase.
    if (get_status_msg().empty()) copy.set_status(code, websocketpp::http::status_code::get_string(code));
    std::string error = code == websocketpp::http::status_code::bad_request ? std::string("malformed HTTP request")
                                                                            : copy.get_status_msg();
    copy.replace_header("Content-Type", "application/json");
    copy.replace_header("Connection", "close");
    copy.set_body(nlohmann::json{{"error", error}}.dump());
    return copy.response::raw();
  }
};

// websocketpp's asio configuration with BoundedRequest and ApiResponse.
struct ServerConfig : websocketpp::config::asio {
  using type = ServerConfig;
  using request_type = BoundedRequest;
  using response_type = ApiResponse;
  // Longer than kRequestTimeout, so that a request still incomplete gets the 408 first.
  static const long timeout_open_handshake = 10000;
  struct transport_config : websocketpp::config::asio::transport_config {
    using request_type = BoundedRequest;
    using response_type = ApiResponse;
  };
  using transport_type = websocketpp::transport::asio::endpoint<transport_config>;
};

using Endpoint = websocketpp::server<ServerConfig>;
using Handle = websocketpp::connection_hdl;
using json = nlohmann::json;

constexpr std::size_t kMaxWebSocketMessageBytes = 64 * 1024;

asio::ip::address parse_host(const std::string& host) {
  if (host == "localhost") return asio::ip::make_address("127.0.0.1");
  asio::error_code ec;
  auto address = asio::ip::make_address(host, ec);
  if (ec) throw InputError(fmt::format("--host: '{}' is not an IP address", host));
  return address;
}

// A WebSocket client speaks one of the two protocols; a browser client that names none gets the page's.
struct Client {
  bool foxglove = false;
  PageClient page;
  FoxgloveClient fox;
};

}  // namespace

bool is_loopback_host(const std::string& host) { return parse_host(host).is_loopback(); }

struct WebServer::Impl {
  Station& station;
  ServerOptions options;
  Endpoint endpoint;
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  std::unique_ptr<asio::steady_timer> timer;
  std::unique_ptr<asio::signal_set> signals;
  FoxgloveBroadcast foxglove;
  PageBroadcast page_broadcast;
  std::uint64_t tick = 0;
  int bound_port = 0;
  std::atomic<std::uint64_t> dropped{0};
  // Per accepted connection whose request is not complete yet: the deadline of its 408.
  std::map<Handle, std::unique_ptr<asio::steady_timer>, std::owner_less<Handle>> pending;

  Impl(Station& s, ServerOptions o) : station(s), options(std::move(o)) {}

  bool authorised(Endpoint::connection_ptr con) const {
    if (options.token.empty()) return true;
    const auto& request = con->get_request();
    const std::string header = request.get_header("Authorization");
    if (header.rfind("Bearer ", 0) == 0 && same_secret(header.substr(7), options.token)) return true;
    const std::string resource = con->get_resource();
    const auto q = resource.find('?');
    if (q == std::string::npos) return false;
    const std::string given = query_parameter(std::string_view(resource).substr(q + 1), "token");
    return !given.empty() && same_secret(given, options.token);
  }

  static std::string remote_address(Endpoint::connection_ptr con) {
    asio::error_code ec;
    const auto remote = con->get_raw_socket().remote_endpoint(ec);
    return ec ? std::string("unknown") : remote.address().to_string();
  }

  static void reply(Endpoint::connection_ptr con, int status, std::string_view type, std::string body) {
    con->set_status(static_cast<websocketpp::http::status_code::value>(status));
    con->replace_header("Content-Type", std::string(type));
    con->replace_header("Cache-Control", "no-store");
    con->replace_header("X-Content-Type-Options", "nosniff");
    // websocketpp closes the connection after each HTTP reply: say so, so that no client reuses it.
    con->replace_header("Connection", "close");
    con->set_body(std::move(body));
  }

  // A connection is accepted: it has kRequestTimeout to deliver its whole request (a slow or
  // incomplete one would otherwise hold its socket until websocketpp's own handshake time-out, which
  // closes it without an answer).
  void on_accept(Handle hdl) {
    auto timer = std::make_unique<asio::steady_timer>(endpoint.get_io_service());
    timer->expires_after(kRequestTimeout);
    timer->async_wait([this, hdl](const asio::error_code& ec) {
      if (!ec) time_out(hdl);
    });
    pending[hdl] = std::move(timer);
  }

  // Destroying the timer cancels its wait.
  void answered(Handle hdl) { pending.erase(hdl); }

  void time_out(Handle hdl) {
    if (pending.erase(hdl) == 0) return;
    websocketpp::lib::error_code ec;
    auto con = endpoint.get_con_from_hdl(hdl, ec);
    if (ec || con->get_state() != websocketpp::session::state::connecting) return;
    const std::string body =
        json{{"error", fmt::format("request not complete within {} s", std::chrono::duration<double>(kRequestTimeout).count())}}.dump();
    std::string raw = "HTTP/1.1 408 Request Timeout\r\nContent-Type: application/json\r\nCache-Control: no-store\r\n";
    raw += fmt::format("Content-Length: {}\r\nConnection: close\r\n\r\n", body.size());
    raw += body;
    // Written past websocketpp, which is still waiting to read the rest of the request; shutting the
    // socket down then ends that read, and websocketpp closes the connection itself.
    asio::error_code write_error;
    asio::write(con->get_raw_socket(), asio::buffer(raw), write_error);
    con->get_raw_socket().shutdown(asio::ip::tcp::socket::shutdown_both, write_error);
  }

  void on_http(Handle hdl) {
    answered(hdl);
    auto con = endpoint.get_con_from_hdl(hdl);
    if (!authorised(con)) {
      reply(con, 401, "application/json", json{{"error", "missing or wrong token"}}.dump());
      return;
    }
    std::string path = con->get_resource();
    if (const auto q = path.find('?'); q != std::string::npos) path.resize(q);
    const auto& request = con->get_request();
    if (path.rfind("/api/", 0) == 0) {
      HttpRequest api{request.get_method(), path, request.get_body(), remote_address(con)};
      if (request.oversized() || api.body.size() > kMaxBodyBytes) {
        reply(con, 400, "application/json", json{{"error", fmt::format("request body over {} bytes", kMaxBodyBytes)}}.dump());
        return;
      }
      const HttpReply answer = station.handle(api);
      reply(con, answer.status, "application/json", answer.body);
      return;
    }
    if (request.get_method() != "GET" && request.get_method() != "HEAD") {
      reply(con, 405, "application/json", json{{"error", "the page is read-only"}}.dump());
      return;
    }
    if (path == "/") path = "/index.html";
    for (const Asset* a = kWebAssets; !a->path.empty(); ++a) {
      if (a->path == path) {
        reply(con, 200, a->content_type, std::string(a->data));
        return;
      }
    }
    reply(con, 404, "application/json", json{{"error", "not found"}}.dump());
  }

  bool on_validate(Handle hdl) {
    answered(hdl);
    auto con = endpoint.get_con_from_hdl(hdl);
    if (!authorised(con)) {
      reply(con, 401, "application/json", json{{"error", "missing or wrong token"}}.dump());
      return false;
    }
    if (static_cast<int>(clients.size()) >= kMaxWebSocketClients) {
      reply(con, 503, "application/json", json{{"error", fmt::format("at most {} WebSocket clients", kMaxWebSocketClients)}}.dump());
      return false;
    }
    for (const auto& protocol : con->get_requested_subprotocols()) {
      if (protocol == kFoxgloveSubprotocol || protocol == kPageSubprotocol) {
        con->select_subprotocol(protocol);
        break;
      }
    }
    return true;
  }

  void send(Handle hdl, const std::string& data, websocketpp::frame::opcode::value opcode) {
    websocketpp::lib::error_code ec;
    endpoint.send(hdl, data, opcode, ec);
  }
  // One client's connection, as the broadcast protocols see it.
  struct ClientOutbox final : Outbox {
    Impl& impl;
    Handle hdl;
    ClientOutbox(Impl& i, Handle h) : impl(i), hdl(std::move(h)) {}
    void text(const std::string& data) override { impl.send(hdl, data, websocketpp::frame::opcode::text); }
    void binary(const std::string& data) override { impl.send(hdl, data, websocketpp::frame::opcode::binary); }
  };

  void on_open(Handle hdl) {
    auto con = endpoint.get_con_from_hdl(hdl);
    Client client;
    client.foxglove = con->get_subprotocol() == kFoxgloveSubprotocol;
    con->set_max_message_size(kMaxWebSocketMessageBytes);
    clients.emplace(hdl, client);
    if (client.foxglove) {
      ensure_channels();
      ClientOutbox out(*this, hdl);
      foxglove.greet(out);
    }
  }

  void on_close(Handle hdl) {
    pending.erase(hdl);
    clients.erase(hdl);
  }

  void on_message(Handle hdl, Endpoint::message_ptr message) {
    auto it = clients.find(hdl);
    if (it == clients.end() || !it->second.foxglove) return;  // the page only listens
    if (message->get_opcode() != websocketpp::frame::opcode::text) return;
    foxglove.request(it->second.fox, message->get_payload());
  }

  // The Foxglove channels follow the loaded scenario: a reset or a load re-advertises them.
  void ensure_channels() {
    if (!foxglove.refresh_channels(station)) return;
    for (auto& [hdl, client] : clients) {
      if (!client.foxglove) continue;
      ClientOutbox out(*this, hdl);
      foxglove.readvertise(client.fox, out);
    }
  }

  void broadcast() {
    Frame frame = station.frame();
    const auto scenario = frame.scenario;
    ++tick;
    // Drop clients that cannot keep up, before anything more is queued for them.
    std::vector<Handle> slow;
    for (auto& [hdl, client] : clients) {
      websocketpp::lib::error_code ec;
      auto con = endpoint.get_con_from_hdl(hdl, ec);
      if (ec || con->get_state() != websocketpp::session::state::open) continue;
      if (con->get_buffered_amount() > options.max_client_backlog) slow.push_back(hdl);
    }
    for (const auto& hdl : slow) {
      websocketpp::lib::error_code ec;
      endpoint.close(hdl, websocketpp::close::status::policy_violation, "client too slow", ec);
      clients.erase(hdl);
      dropped.fetch_add(1, std::memory_order_relaxed);
    }
    if (frame.generation != foxglove.generation()) ensure_channels();
    if (clients.empty()) return;

    PageTick page = page_broadcast.begin_tick(station, frame, *scenario);
    FoxgloveTick fox = foxglove.begin_tick(frame, *scenario, tick, options.rate_hz);
    for (auto& [hdl, client] : clients) {
      websocketpp::lib::error_code ec;
      auto con = endpoint.get_con_from_hdl(hdl, ec);
      if (ec || con->get_state() != websocketpp::session::state::open) continue;
      ClientOutbox out(*this, hdl);
      if (client.foxglove)
        fox.send(client.fox, out);
      else
        page.send(client.page, out);
    }
  }

  // Absolute deadlines, so that the time a broadcast takes does not slow the rate below rate_hz.
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::now();
  void schedule() {
    const auto period = std::chrono::microseconds(static_cast<std::int64_t>(1e6 / options.rate_hz));
    const auto now = std::chrono::steady_clock::now();
    deadline += period;
    if (deadline < now - period) deadline = now;  // fell far behind: start afresh rather than burst
    timer->expires_at(deadline);
    timer->async_wait([this](const asio::error_code& ec) {
      if (ec) return;
      try {
        broadcast();
      } catch (const std::exception& e) {
        std::cerr << "serve: broadcast failed: " << e.what() << "\n";
      }
      schedule();
    });
  }

  void shutdown() {
    if (timer) timer->cancel();
    if (signals) signals->cancel();
    websocketpp::lib::error_code ec;
    endpoint.stop_listening(ec);
    for (auto& [hdl, client] : clients) endpoint.close(hdl, websocketpp::close::status::going_away, "server stopping", ec);
    clients.clear();
    pending.clear();
    endpoint.stop();
  }
};

WebServer::WebServer(Station& station, ServerOptions options) : impl_(std::make_unique<Impl>(station, std::move(options))) {
  auto& o = impl_->options;
  const auto address = parse_host(o.host);
  if (!address.is_loopback() && o.token.empty())
    throw InputError(fmt::format("--host: binding to {} (not loopback) needs --token", o.host));
  if (o.port < 0 || o.port > 65535) throw InputError(fmt::format("--port: {} is not a port number", o.port));
  if (!(o.rate_hz >= 10.0 && o.rate_hz <= 20.0)) throw InputError(fmt::format("--rate: {} is not within 10..20 Hz", o.rate_hz));
  assert(o.max_client_backlog > 0 && o.socket_send_buffer >= 0);

  auto& ep = impl_->endpoint;
  ep.clear_access_channels(websocketpp::log::alevel::all);
  ep.clear_error_channels(websocketpp::log::elevel::all);
  ep.set_error_channels(websocketpp::log::elevel::fatal);
  ep.init_asio();
  ep.set_reuse_addr(true);
  ep.set_max_http_body_size(std::numeric_limits<std::size_t>::max());  // BoundedRequest keeps the limit
  ep.set_max_message_size(kMaxWebSocketMessageBytes);
  Impl* impl = impl_.get();
  ep.set_http_handler([impl](Handle h) { impl->on_http(h); });
  ep.set_validate_handler([impl](Handle h) { return impl->on_validate(h); });
  // After the accept (the socket-init handler sees the socket before it is open).
  const int send_buffer = o.socket_send_buffer;
  ep.set_tcp_post_init_handler([impl, send_buffer](Handle h) {
    impl->on_accept(h);
    if (send_buffer <= 0) return;
    websocketpp::lib::error_code ec;
    auto con = impl->endpoint.get_con_from_hdl(h, ec);
    if (ec) return;
    asio::error_code ignored;  // the kernel's own size stays if it refuses
    con->get_raw_socket().set_option(asio::socket_base::send_buffer_size(send_buffer), ignored);
  });
  ep.set_open_handler([impl](Handle h) { impl->on_open(h); });
  ep.set_close_handler([impl](Handle h) { impl->on_close(h); });
  ep.set_fail_handler([impl](Handle h) { impl->on_close(h); });
  ep.set_message_handler([impl](Handle h, Endpoint::message_ptr m) { impl->on_message(h, std::move(m)); });
  websocketpp::lib::error_code ec;
  ep.listen(asio::ip::tcp::endpoint(address, static_cast<unsigned short>(o.port)), ec);
  if (ec) throw InputError(fmt::format("--port: cannot listen on {}:{}: {}", o.host, o.port, ec.message()));
  ep.start_accept(ec);
  if (ec) throw std::runtime_error("serve: cannot accept connections: " + ec.message());
  asio::error_code aec;
  impl_->bound_port = ep.get_local_endpoint(aec).port();
  impl_->timer = std::make_unique<asio::steady_timer>(ep.get_io_service());
}

WebServer::~WebServer() = default;

int WebServer::port() const { return impl_->bound_port; }

std::uint64_t WebServer::dropped_clients() const { return impl_->dropped.load(std::memory_order_relaxed); }

void WebServer::run(bool handle_signals) {
  Impl* impl = impl_.get();
  if (handle_signals) {
    impl->signals = std::make_unique<asio::signal_set>(impl->endpoint.get_io_service(), SIGINT, SIGTERM);
    impl->signals->async_wait([impl](const asio::error_code& ec, int) {
      if (!ec) impl->shutdown();
    });
  }
  impl->deadline = std::chrono::steady_clock::now();
  impl->schedule();
  impl->endpoint.run();
}

void WebServer::stop() {
  Impl* impl = impl_.get();
  asio::post(impl->endpoint.get_io_service(), [impl] { impl->shutdown(); });
}

}  // namespace ef::server
