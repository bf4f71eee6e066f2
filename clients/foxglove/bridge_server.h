#ifndef XHMAP_FOXGLOVE_BRIDGE_SERVER_H_
#define XHMAP_FOXGLOVE_BRIDGE_SERVER_H_

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "clients/foxglove/client_state.h"
#include "clients/foxglove/protocol.h"

namespace xhmap::foxglove {

// The address cannot be listened on (not an address of this machine, port
// in use, no permission); the message says which and why.
class ListenError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServerOptions {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: one the system picks
  std::string name = "xhmap-foxglove";
  std::size_t max_clients = 16;      // WebSocket clients at once; more get HTTP 503
  std::size_t max_connections = 64;  // sockets at once, HTTP ones included
  ClientLimits client;
};

// Counters of a running server (any thread).
struct ServerStats {
  std::uint64_t clients = 0;        // WebSocket clients now
  std::uint64_t connections = 0;    // clients accepted since the start
  std::uint64_t refused = 0;        // connections or upgrades refused for the limits
  std::uint64_t sent = 0;           // messages data sent
  std::uint64_t dropped = 0;        // messages dropped from slow clients' queues
  std::uint64_t statuses = 0;       // status messages for bad requests
  std::uint64_t dropped_posts = 0;  // samples not handed over to the network thread
};

// HTTP and the Foxglove WebSocket protocol on one port, on a thread of its
// own (Boost.Beast, one io_context): GET / gives 'page' (text/html), any
// other path 404; an upgrade offering foxglove.websocket.v1 becomes a
// client that gets serverInfo, the advertised channels, and the samples of
// the channels it subscribes to (the last one at once).
class BridgeServer {
 public:
  // Listens (throws ListenError); serves from Start() on.
  BridgeServer(const ServerOptions& options, std::vector<Channel> channels, std::string page);
  ~BridgeServer();
  BridgeServer(const BridgeServer&) = delete;
  BridgeServer& operator=(const BridgeServer&) = delete;

  std::uint16_t port() const;
  void Start();
  // Closes every connection and ends the thread; idempotent.
  void Stop();
  // A sample of channel 'channel' (index into the channels), from any thread.
  void Publish(std::size_t channel, std::shared_ptr<const Payload> payload);
  ServerStats stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace xhmap::foxglove

#endif  // XHMAP_FOXGLOVE_BRIDGE_SERVER_H_
