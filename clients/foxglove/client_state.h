#ifndef XHMAP_FOXGLOVE_CLIENT_STATE_H_
#define XHMAP_FOXGLOVE_CLIENT_STATE_H_

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "clients/foxglove/protocol.h"

namespace xhmap::foxglove {

// One received sample, shared by every client's queue.
struct Payload {
  std::vector<std::uint8_t> bytes;  // CDR as received, encapsulation included
  std::uint64_t received_ns = 0;
};

// What one client may hold and ask for.
struct ClientLimits {
  std::size_t max_incoming_bytes = 64 * 1024;  // a larger message is ignored
  std::size_t max_subscriptions = 32;
  std::size_t queue_per_channel = 8;         // queued messages of one channel
  std::size_t max_queued_bytes = 16u << 20;  // message data queued, all channels
  std::size_t max_queued_texts = 32;         // status messages queued
};

// A message for the client: JSON text, or binary Message Data (header and
// the shared payload).
struct Outgoing {
  bool binary = false;
  std::shared_ptr<const std::string> text;
  std::array<std::uint8_t, kMessageDataHeaderBytes> header{};
  std::shared_ptr<const Payload> payload;
  std::size_t channel = 0;  // binary: index of the channel
  std::uint32_t subscription = 0;
  bool droppable = false;  // text: a status, not the greeting
  std::size_t bytes() const {
    return binary ? header.size() + payload->bytes.size() : text->size();
  }
};

// The protocol state of one connected client, without any socket: its
// subscriptions and its bounded queue of messages to send. When a channel
// has queue_per_channel messages waiting, a new one drops that channel's
// oldest; over max_queued_bytes the oldest message data goes; statuses over
// max_queued_texts are dropped. Every drop is counted. Not thread-safe.
class ClientState {
 public:
  // 'channels' are the advertised channels; 'latest' gives the last sample
  // of a channel (by index; null when none came yet), sent at once to a new
  // subscription.
  using LatestLookup = std::function<std::shared_ptr<const Payload>(std::size_t channel)>;
  ClientState(const std::vector<Channel>& channels, const ClientLimits& limits,
              LatestLookup latest);

  // Queues serverInfo and advertise, never dropped.
  void Greet(const std::string& server_info, const std::string& advertise);

  // A message from the client: handled, or answered with a status.
  void OnText(std::string_view text);
  void OnBinary();
  void OnOversized(std::size_t bytes);

  // A new sample on channel 'channel' (index into the channels).
  void Publish(std::size_t channel, const std::shared_ptr<const Payload>& payload);

  // Takes the next message to send; false when none waits.
  bool Next(Outgoing& out);
  bool empty() const { return queue_.empty(); }

  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t statuses() const { return statuses_; }
  std::size_t queued_bytes() const { return queued_bytes_; }
  std::size_t subscription_count() const { return by_id_.size(); }

 private:
  void Status(StatusLevel level, const std::string& message);
  void Subscribe(const Subscription& s);
  void Unsubscribe(std::uint32_t id);
  void Enqueue(std::size_t channel, std::uint32_t subscription,
               const std::shared_ptr<const Payload>& payload);
  void Erase(std::deque<Outgoing>::iterator it);

  const std::vector<Channel>& channels_;
  ClientLimits limits_;
  LatestLookup latest_;
  std::map<std::uint32_t, std::size_t> by_id_;         // subscription id -> channel index
  std::vector<std::int64_t> subscription_of_channel_;  // -1: none
  std::deque<Outgoing> queue_;
  std::vector<std::size_t> queued_of_channel_;
  std::size_t queued_bytes_ = 0;  // message data in queue_
  std::size_t queued_texts_ = 0;  // droppable texts in queue_
  std::uint64_t dropped_ = 0;
  std::uint64_t statuses_ = 0;
};

}  // namespace xhmap::foxglove

#endif  // XHMAP_FOXGLOVE_CLIENT_STATE_H_
