#ifndef XHMAP_FOXGLOVE_PROTOCOL_H_
#define XHMAP_FOXGLOVE_PROTOCOL_H_

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

// The messages of the Foxglove WebSocket protocol v1 a bridge of DDS topics
// sends and reads (the spec: github.com/foxglove/ws-protocol, docs/spec.md):
// serverInfo, advertise, status and binary Message Data out; subscribe and
// unsubscribe in.
namespace xhmap::foxglove {

inline constexpr char kSubprotocol[] = "foxglove.websocket.v1";
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;
inline constexpr std::size_t kMessageDataHeaderBytes = 13;

// One advertised channel.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;            // ROS name: "/obstacles/grid"
  std::string encoding;         // "cdr"
  std::string schema_name;      // "nav_msgs/msg/OccupancyGrid"
  std::string schema_encoding;  // "ros2msg"
  std::string schema;           // the full definition text
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

std::string ServerInfoJson(const std::string& name, const std::string& session_id);
std::string AdvertiseJson(const std::vector<Channel>& channels);
std::string StatusJson(StatusLevel level, const std::string& message);

// opcode 0x01, subscription id (uint32 LE), receive time [ns] (uint64 LE):
// what goes before a message's bytes.
std::array<std::uint8_t, kMessageDataHeaderBytes> MessageDataHeader(std::uint32_t subscription,
                                                                    std::uint64_t time_ns);

// True when a Sec-WebSocket-Protocol header value (a comma-separated list)
// offers kSubprotocol.
bool OffersSubprotocol(std::string_view header);

struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel_id = 0;
};

// A client's JSON message as far as this server understands it.
struct ClientRequest {
  enum class Op { kSubscribe, kUnsubscribe };
  Op op = Op::kSubscribe;
  std::vector<Subscription> subscriptions;      // kSubscribe
  std::vector<std::uint32_t> subscription_ids;  // kUnsubscribe
};

// Reads one text message (strict JSON within the limits of json_reader.h, at
// most 'max_entries' subscriptions or ids, each id an integer in
// [0, 2^32 - 1]); false with 'error' saying why for bad JSON, a missing or
// unknown op, or a field that is missing or not what the op needs.
bool ParseClientRequest(std::string_view text, std::size_t max_entries, ClientRequest& out,
                        std::string& error);

}  // namespace xhmap::foxglove

#endif  // XHMAP_FOXGLOVE_PROTOCOL_H_
