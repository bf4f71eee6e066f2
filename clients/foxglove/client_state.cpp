#include "clients/foxglove/client_state.h"

#include <algorithm>

namespace xhmap::foxglove {

ClientState::ClientState(const std::vector<Channel>& channels, const ClientLimits& limits,
                         LatestLookup latest)
    : channels_(channels),
      limits_(limits),
      latest_(std::move(latest)),
      subscription_of_channel_(channels.size(), -1),
      queued_of_channel_(channels.size(), 0) {}

void ClientState::Greet(const std::string& server_info, const std::string& advertise) {
  for (const std::string* text : {&server_info, &advertise}) {
    Outgoing o;
    o.text = std::make_shared<const std::string>(*text);
    queue_.push_back(std::move(o));
  }
}

void ClientState::Status(StatusLevel level, const std::string& message) {
  ++statuses_;
  if (queued_texts_ >= limits_.max_queued_texts) {
    ++dropped_;
    return;
  }
  Outgoing o;
  o.text = std::make_shared<const std::string>(StatusJson(level, message));
  o.droppable = true;
  queue_.push_back(std::move(o));
  ++queued_texts_;
}

void ClientState::OnText(std::string_view text) {
  ClientRequest request;
  std::string error;
  if (!ParseClientRequest(text, limits_.max_subscriptions, request, error)) {
    Status(StatusLevel::kError, error);
    return;
  }
  if (request.op == ClientRequest::Op::kSubscribe) {
    for (const Subscription& s : request.subscriptions) Subscribe(s);
  } else {
    for (const std::uint32_t id : request.subscription_ids) Unsubscribe(id);
  }
}

void ClientState::OnBinary() {
  Status(StatusLevel::kError,
         "binary messages are not accepted (this server has no clientPublish or services)");
}

void ClientState::OnOversized(std::size_t bytes) {
  Status(StatusLevel::kError, "message of " + std::to_string(bytes) + "+ bytes ignored: over " +
                                  std::to_string(limits_.max_incoming_bytes) + " bytes");
}

void ClientState::Subscribe(const Subscription& s) {
  const auto channel = std::find_if(channels_.begin(), channels_.end(),
                                    [&](const Channel& c) { return c.id == s.channel_id; });
  if (channel == channels_.end()) {
    Status(StatusLevel::kError,
           "subscription " + std::to_string(s.id) + ": no channel " + std::to_string(s.channel_id));
    return;
  }
  if (by_id_.count(s.id) != 0) {
    Status(StatusLevel::kError, "subscription id " + std::to_string(s.id) + " is in use");
    return;
  }
  const std::size_t index = static_cast<std::size_t>(channel - channels_.begin());
  if (subscription_of_channel_[index] >= 0) {
    Status(StatusLevel::kWarning, "channel " + std::to_string(s.channel_id) +
                                      " already has subscription " +
                                      std::to_string(subscription_of_channel_[index]));
    return;
  }
  if (by_id_.size() >= limits_.max_subscriptions) {
    Status(StatusLevel::kError,
           "more than " + std::to_string(limits_.max_subscriptions) + " subscriptions");
    return;
  }
  by_id_[s.id] = index;
  subscription_of_channel_[index] = s.id;
  if (latest_) {
    if (const auto last = latest_(index)) Enqueue(index, s.id, last);
  }
}

void ClientState::Unsubscribe(std::uint32_t id) {
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) {
    Status(StatusLevel::kWarning, "no subscription " + std::to_string(id) + " to unsubscribe");
    return;
  }
  const std::size_t index = it->second;
  by_id_.erase(it);
  subscription_of_channel_[index] = -1;
  // What is queued for it is not sent: the client no longer knows the id.
  for (std::size_t i = 0; i < queue_.size();) {
    if (queue_[i].binary && queue_[i].channel == index) {
      Erase(queue_.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

void ClientState::Publish(std::size_t channel, const std::shared_ptr<const Payload>& payload) {
  if (channel >= subscription_of_channel_.size() || subscription_of_channel_[channel] < 0) return;
  Enqueue(channel, static_cast<std::uint32_t>(subscription_of_channel_[channel]), payload);
}

void ClientState::Erase(std::deque<Outgoing>::iterator it) {
  if (it->binary) {
    queued_bytes_ -= it->bytes();
    --queued_of_channel_[it->channel];
  } else if (it->droppable) {
    --queued_texts_;
  }
  queue_.erase(it);
}

void ClientState::Enqueue(std::size_t channel, std::uint32_t subscription,
                          const std::shared_ptr<const Payload>& payload) {
  Outgoing o;
  o.binary = true;
  o.channel = channel;
  o.subscription = subscription;
  o.payload = payload;
  o.header = MessageDataHeader(subscription, payload->received_ns);
  const std::size_t size = o.bytes();
  // Drop the oldest of this channel when it has its share queued ...
  if (queued_of_channel_[channel] >= limits_.queue_per_channel) {
    const auto oldest = std::find_if(queue_.begin(), queue_.end(), [&](const Outgoing& q) {
      return q.binary && q.channel == channel;
    });
    Erase(oldest);
    ++dropped_;
  }
  // ... and the oldest of any channel while the bytes are over the limit.
  while (queued_bytes_ > 0 && queued_bytes_ + size > limits_.max_queued_bytes) {
    const auto oldest =
        std::find_if(queue_.begin(), queue_.end(), [](const Outgoing& q) { return q.binary; });
    Erase(oldest);
    ++dropped_;
  }
  queued_bytes_ += size;
  ++queued_of_channel_[channel];
  queue_.push_back(std::move(o));
}

bool ClientState::Next(Outgoing& out) {
  if (queue_.empty()) return false;
  out = queue_.front();
  Erase(queue_.begin());
  return true;
}

}  // namespace xhmap::foxglove
