#include "clients/foxglove/bridge_server.h"

#include <chrono>
#include <cstdio>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

namespace xhmap::foxglove {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using error_code = boost::system::error_code;

// How long a connection may take to send its HTTP request or finish the
// WebSocket handshake, and how long a client may stay silent (it is pinged
// at half of it, and a pong counts) [s].
constexpr auto kRequestTimeout = std::chrono::seconds(10);
constexpr auto kIdleTimeout = std::chrono::seconds(30);
// A request's header and body at most [bytes]; a page request has no body.
constexpr std::uint32_t kMaxRequestHeader = 8 * 1024;
constexpr std::uint64_t kMaxRequestBody = 4 * 1024;
// A WebSocket message over this is not read to its end: the connection is
// closed (code 1009). Messages between the client's limit and this are
// read, dropped and answered with a status.
constexpr std::uint64_t kHardMessageLimit = 1u << 20;
// Bytes read from a client at a time.
constexpr std::size_t kReadChunk = 16 * 1024;
// Samples handed to the network thread and not yet taken by it; more are
// dropped (the thread is stuck, which it should never be).
constexpr int kMaxPendingPosts = 256;

std::string Endpoint(const tcp::endpoint& e) {
  const auto a = e.address();
  return (a.is_v6() ? "[" + a.to_string() + "]" : a.to_string()) + ":" + std::to_string(e.port());
}

}  // namespace

class WsSession;

struct BridgeServer::Impl {
  ServerOptions options;
  std::vector<Channel> channels;
  std::string page;
  std::string server_info;
  std::string advertise;

  std::atomic<std::uint64_t> connections{0}, refused{0}, sent{0}, dropped{0}, statuses{0},
      dropped_posts{0}, client_count{0};
  std::atomic<int> pending{0};
  std::atomic<bool> stopped{false};
  std::size_t open_sockets = 0;                        // network thread only
  std::vector<std::shared_ptr<const Payload>> latest;  // network thread only
  std::set<std::shared_ptr<WsSession>> clients;        // network thread only
  std::uint64_t next_client = 1;

  // Declared last: destroying it destroys the handlers and the sessions
  // they hold, which use the members above.
  net::io_context ioc{1};
  tcp::acceptor acceptor{ioc};
  net::steady_timer accept_pause{ioc};
  std::thread thread;

  void Accept();
  void Remove(const std::shared_ptr<WsSession>& session) {
    clients.erase(session);
    client_count = clients.size();
  }
};

namespace {

// Counts an open socket for as long as it lives.
class SocketTicket {
 public:
  explicit SocketTicket(BridgeServer::Impl* server) : server_(server) { ++server_->open_sockets; }
  ~SocketTicket() {
    if (server_ != nullptr) --server_->open_sockets;
  }
  SocketTicket(SocketTicket&& other) noexcept : server_(other.server_) { other.server_ = nullptr; }
  SocketTicket(const SocketTicket&) = delete;
  SocketTicket& operator=(const SocketTicket&) = delete;
  SocketTicket& operator=(SocketTicket&&) = delete;

 private:
  BridgeServer::Impl* server_;
};

}  // namespace

// A WebSocket client from its handshake to its end, on the network thread.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(BridgeServer::Impl& server, beast::tcp_stream stream, SocketTicket ticket,
            std::string peer)
      : server_(server),
        ws_(std::move(stream)),
        ticket_(std::move(ticket)),
        peer_(std::move(peer)),
        id_(server.next_client++),
        state_(server.channels, server.options.client,
               [&server](std::size_t channel) { return server.latest[channel]; }) {}

  void Accept(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout{kRequestTimeout, kIdleTimeout, true});
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kSubprotocol);
      res.set(http::field::server, "xhmap-foxglove");
    }));
    // The size limits are OnRead's: Beast 1.74's own limit tears the
    // connection down while the client still sends, and the client then
    // misses the close frame (its teardown stops after one read).
    ws_.read_message_max(0);
    ws_.async_accept(request, [self = shared_from_this()](error_code ec) { self->OnAccept(ec); });
  }

  void Publish(std::size_t channel, const std::shared_ptr<const Payload>& payload) {
    if (closed_) return;
    state_.Publish(channel, payload);
    Flush();
  }

  void Close() {
    if (closed_) return;
    closed_ = true;
    error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).close();
    if (accepted_) {
      std::fprintf(stderr,
                   "xhmap-foxglove: client %llu (%s) gone: %llu messages sent, %llu dropped\n",
                   static_cast<unsigned long long>(id_), peer_.c_str(),
                   static_cast<unsigned long long>(sent_),
                   static_cast<unsigned long long>(state_.dropped()));
    }
    Report();
    server_.Remove(shared_from_this());
  }

 private:
  void OnAccept(error_code ec) {
    if (ec || server_.stopped) return Close();
    accepted_ = true;
    server_.clients.insert(shared_from_this());
    server_.client_count = server_.clients.size();
    ++server_.connections;
    std::fprintf(stderr, "xhmap-foxglove: client %llu (%s) connected\n",
                 static_cast<unsigned long long>(id_), peer_.c_str());
    state_.Greet(server_.server_info, server_.advertise);
    Read();
    Flush();
  }

  void Read() {
    ws_.async_read_some(in_, kReadChunk, [self = shared_from_this()](error_code ec, std::size_t n) {
      self->OnRead(ec, n);
    });
  }

  void OnRead(error_code ec, std::size_t n) {
    if (ec) return Close();
    message_bytes_ += n;
    if (message_bytes_ > kHardMessageLimit) {
      // Not read any further: closed with 1009, the client's close frame
      // awaited (what is still coming is read and dropped meanwhile).
      return ws_.async_close(
          websocket::close_reason(websocket::close_code::too_big, "message over 1 MiB"),
          [self = shared_from_this()](error_code) { self->Close(); });
    }
    if (!discarding_ && in_.size() > server_.options.client.max_incoming_bytes) discarding_ = true;
    if (discarding_) in_.consume(in_.size());
    if (ws_.is_message_done()) {
      if (discarding_) {
        state_.OnOversized(message_bytes_);
      } else if (ws_.got_binary()) {
        state_.OnBinary();
      } else {
        const auto data = in_.data();
        state_.OnText(std::string_view(static_cast<const char*>(data.data()), data.size()));
      }
      in_.consume(in_.size());
      message_bytes_ = 0;
      discarding_ = false;
      Flush();
    }
    Read();
  }

  void Flush() {
    Report();
    if (writing_ || closed_ || write_failed_ || !state_.Next(current_)) return;
    writing_ = true;
    auto done = [self = shared_from_this()](error_code ec, std::size_t) { self->OnWrite(ec); };
    if (current_.binary) {
      ws_.binary(true);
      buffers_ = {net::buffer(current_.header), net::buffer(current_.payload->bytes)};
      ws_.async_write(buffers_, std::move(done));
    } else {
      ws_.text(true);
      ws_.async_write(net::buffer(*current_.text), std::move(done));
    }
  }

  void OnWrite(error_code ec) {
    writing_ = false;
    const bool data = current_.binary;
    current_ = Outgoing{};
    if (ec) {
      // The read side ends the session: closing here could cut short a
      // close handshake the stream has started (a client would see 1006
      // instead of the close code it was sent).
      write_failed_ = true;
      return;
    }
    if (data) {
      ++sent_;
      ++server_.sent;
    }
    Flush();
  }

  // Adds this client's new drops and statuses to the server's counts.
  void Report() {
    server_.dropped += state_.dropped() - reported_dropped_;
    reported_dropped_ = state_.dropped();
    server_.statuses += state_.statuses() - reported_statuses_;
    reported_statuses_ = state_.statuses();
  }

  BridgeServer::Impl& server_;
  websocket::stream<beast::tcp_stream> ws_;
  SocketTicket ticket_;
  std::string peer_;
  std::uint64_t id_;
  ClientState state_;
  beast::flat_buffer in_;
  std::size_t message_bytes_ = 0;
  bool discarding_ = false;
  bool writing_ = false;
  bool write_failed_ = false;
  bool closed_ = false;
  bool accepted_ = false;
  Outgoing current_;
  std::array<net::const_buffer, 2> buffers_;
  std::uint64_t sent_ = 0;
  std::uint64_t reported_dropped_ = 0;
  std::uint64_t reported_statuses_ = 0;
};

namespace {

// One HTTP request: the page, a 404, or the upgrade to a WebSocket client.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(BridgeServer::Impl& server, tcp::socket socket)
      : server_(server), stream_(std::move(socket)), ticket_(&server) {
    error_code ec;
    const auto remote = stream_.socket().remote_endpoint(ec);
    peer_ = ec ? "?" : Endpoint(remote);
  }

  void Run() {
    parser_.emplace();
    parser_->header_limit(kMaxRequestHeader);
    parser_->body_limit(kMaxRequestBody);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](error_code ec, std::size_t) { self->OnRead(ec); });
  }

 private:
  void OnRead(error_code ec) {
    if (ec) return;  // closed, timed out or not HTTP: the socket goes with this
    const auto& request = parser_->get();
    if (websocket::is_upgrade(request)) {
      const auto offered = request[http::field::sec_websocket_protocol];
      if (!OffersSubprotocol(std::string_view(offered.data(), offered.size()))) {
        return Reply(http::status::bad_request, "text/plain",
                     "This server speaks the WebSocket subprotocol foxglove.websocket.v1 only.\n");
      }
      if (server_.clients.size() >= server_.options.max_clients) {
        ++server_.refused;
        return Reply(
            http::status::service_unavailable, "text/plain",
            "Too many clients (at most " + std::to_string(server_.options.max_clients) + ").\n");
      }
      stream_.expires_never();
      auto session =
          std::make_shared<WsSession>(server_, std::move(stream_), std::move(ticket_), peer_);
      session->Accept(parser_->release());
      return;
    }
    const auto method = request.method();
    if (method != http::verb::get && method != http::verb::head) {
      return Reply(http::status::method_not_allowed, "text/plain", "GET only.\n");
    }
    std::string_view target(request.target().data(), request.target().size());
    target = target.substr(0, target.find('?'));
    if (target == "/" || target == "/index.html") {
      return Reply(http::status::ok, "text/html; charset=utf-8", server_.page);
    }
    Reply(http::status::not_found, "text/plain", "Not found. The live view is at /.\n");
  }

  void Reply(http::status status, const char* type, const std::string& body) {
    const auto& request = parser_->get();
    response_.emplace();
    auto& res = *response_;
    res.version(request.version());
    res.result(status);
    res.set(http::field::server, "xhmap-foxglove");
    res.set(http::field::content_type, type);
    res.set(http::field::cache_control, "no-store");
    res.set("X-Content-Type-Options", "nosniff");
    // The page loads nothing from anywhere; it talks to this server only.
    res.set("Content-Security-Policy",
            "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
            "connect-src 'self'; img-src 'self' data:");
    res.keep_alive(false);
    if (request.method() != http::verb::head) res.body() = body;
    res.prepare_payload();
    if (request.method() == http::verb::head) res.content_length(body.size());
    stream_.expires_after(kRequestTimeout);
    http::async_write(stream_, res, [self = shared_from_this()](error_code, std::size_t) {
      error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  BridgeServer::Impl& server_;
  beast::tcp_stream stream_;
  SocketTicket ticket_;
  std::string peer_;
  beast::flat_buffer buffer_{kMaxRequestHeader + kMaxRequestBody};
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::string_body>> response_;
};

}  // namespace

void BridgeServer::Impl::Accept() {
  acceptor.async_accept([self = this](error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !self->acceptor.is_open()) return;
    if (ec) {
      // Out of descriptors or the like: try again a little later.
      std::fprintf(stderr, "xhmap-foxglove: accept: %s\n", ec.message().c_str());
      self->accept_pause.expires_after(std::chrono::milliseconds(100));
      self->accept_pause.async_wait([self](error_code wait) {
        if (!wait) self->Accept();
      });
      return;
    }
    if (self->open_sockets >= self->options.max_connections) {
      ++self->refused;
      error_code ignored;
      socket.close(ignored);
    } else {
      std::make_shared<HttpSession>(*self, std::move(socket))->Run();
    }
    self->Accept();
  });
}

BridgeServer::BridgeServer(const ServerOptions& options, std::vector<Channel> channels,
                           std::string page)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.options = options;
  s.channels = std::move(channels);
  s.page = std::move(page);
  s.latest.resize(s.channels.size());
  s.server_info = ServerInfoJson(
      options.name, std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                       std::chrono::system_clock::now().time_since_epoch())
                                       .count()));
  s.advertise = AdvertiseJson(s.channels);

  error_code ec;
  const auto address = net::ip::make_address(options.bind, ec);
  if (ec) throw ListenError("--bind " + options.bind + ": not an IP address");
  const tcp::endpoint endpoint(address, options.port);
  const std::string where = Endpoint(endpoint);
  s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) throw ListenError("cannot listen on " + where + ": " + ec.message());
}

BridgeServer::~BridgeServer() { Stop(); }

std::uint16_t BridgeServer::port() const {
  error_code ec;
  return impl_->acceptor.local_endpoint(ec).port();
}

void BridgeServer::Start() {
  Impl& s = *impl_;
  if (s.thread.joinable() || s.stopped) return;
  s.Accept();
  s.thread = std::thread([impl = impl_.get()] {
    auto guard = net::make_work_guard(impl->ioc);
    while (!impl->ioc.stopped()) {
      try {
        impl->ioc.run();
      } catch (const std::exception& e) {
        // A handler failed (out of memory): that connection is lost, the
        // server goes on.
        std::fprintf(stderr, "xhmap-foxglove: network thread: %s\n", e.what());
      }
    }
  });
}

void BridgeServer::Stop() {
  Impl& s = *impl_;
  if (s.stopped.exchange(true)) return;
  net::post(s.ioc, [impl = impl_.get()] {
    error_code ignored;
    impl->acceptor.close(ignored);
    impl->accept_pause.cancel();
    const auto all = impl->clients;
    for (const auto& client : all) client->Close();
    impl->ioc.stop();
  });
  if (s.thread.joinable()) s.thread.join();
}

void BridgeServer::Publish(std::size_t channel, std::shared_ptr<const Payload> payload) {
  Impl& s = *impl_;
  if (s.stopped || channel >= s.channels.size()) return;
  if (s.pending.fetch_add(1) >= kMaxPendingPosts) {
    s.pending.fetch_sub(1);
    ++s.dropped_posts;
    return;
  }
  net::post(s.ioc, [impl = impl_.get(), channel, payload = std::move(payload)] {
    impl->pending.fetch_sub(1);
    impl->latest[channel] = payload;
    const auto all = impl->clients;
    for (const auto& client : all) client->Publish(channel, payload);
  });
}

ServerStats BridgeServer::stats() const {
  const Impl& s = *impl_;
  ServerStats out;
  out.clients = s.client_count;
  out.connections = s.connections;
  out.refused = s.refused;
  out.sent = s.sent;
  out.dropped = s.dropped;
  out.statuses = s.statuses;
  out.dropped_posts = s.dropped_posts;
  return out;
}

}  // namespace xhmap::foxglove
