#include "clients/foxglove/protocol.h"

#include <cmath>

#include "clients/foxglove/json_reader.h"

namespace xhmap::foxglove {

std::string ServerInfoJson(const std::string& name, const std::string& session_id) {
  return "{\"op\":\"serverInfo\",\"name\":" + JsonQuote(name) +
         ",\"capabilities\":[],\"supportedEncodings\":[\"cdr\"],\"metadata\":{},\"sessionId\":" +
         JsonQuote(session_id) + "}";
}

std::string AdvertiseJson(const std::vector<Channel>& channels) {
  std::string out = "{\"op\":\"advertise\",\"channels\":[";
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    if (i > 0) out += ',';
    out += "{\"id\":" + std::to_string(c.id) + ",\"topic\":" + JsonQuote(c.topic) +
           ",\"encoding\":" + JsonQuote(c.encoding) +
           ",\"schemaName\":" + JsonQuote(c.schema_name) +
           ",\"schemaEncoding\":" + JsonQuote(c.schema_encoding) +
           ",\"schema\":" + JsonQuote(c.schema) + "}";
  }
  return out + "]}";
}

std::string StatusJson(StatusLevel level, const std::string& message) {
  return "{\"op\":\"status\",\"level\":" + std::to_string(static_cast<int>(level)) +
         ",\"message\":" + JsonQuote(message) + "}";
}

std::array<std::uint8_t, kMessageDataHeaderBytes> MessageDataHeader(std::uint32_t subscription,
                                                                    std::uint64_t time_ns) {
  std::array<std::uint8_t, kMessageDataHeaderBytes> h{};
  h[0] = kMessageDataOpcode;
  for (int i = 0; i < 4; ++i) h[1 + i] = static_cast<std::uint8_t>(subscription >> (8 * i));
  for (int i = 0; i < 8; ++i) h[5 + i] = static_cast<std::uint8_t>(time_ns >> (8 * i));
  return h;
}

bool OffersSubprotocol(std::string_view header) {
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view token = header.substr(0, comma);
    while (!token.empty() && (token.front() == ' ' || token.front() == '\t'))
      token.remove_prefix(1);
    while (!token.empty() && (token.back() == ' ' || token.back() == '\t')) token.remove_suffix(1);
    if (token == kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

namespace {

bool ReadId(const JsonValue* v, const char* what, std::uint32_t& out, std::string& error) {
  if (v == nullptr) {
    error = std::string("missing \"") + what + "\"";
    return false;
  }
  if (v->kind != JsonValue::Kind::kNumber || !v->integer || v->number < 0 ||
      v->number > 4294967295.0) {
    error = std::string("\"") + what + "\" is not an integer in [0, 4294967295]";
    return false;
  }
  out = static_cast<std::uint32_t>(v->number);
  return true;
}

const JsonValue* ReadArray(const JsonValue& message, const char* key, std::size_t max_entries,
                           std::string& error) {
  const JsonValue* list = message.Find(key);
  if (list == nullptr || list->kind != JsonValue::Kind::kArray) {
    error = std::string("\"") + key + "\" is not an array";
    return nullptr;
  }
  if (list->items.size() > max_entries) {
    error =
        std::string("\"") + key + "\" has more than " + std::to_string(max_entries) + " entries";
    return nullptr;
  }
  return list;
}

}  // namespace

bool ParseClientRequest(std::string_view text, std::size_t max_entries, ClientRequest& out,
                        std::string& error) {
  std::string why;
  const auto message = ReadJson(text, why);
  if (!message) {
    error = "bad JSON: " + why;
    return false;
  }
  if (message->kind != JsonValue::Kind::kObject) {
    error = "a message is a JSON object";
    return false;
  }
  const JsonValue* op = message->Find("op");
  if (op == nullptr || op->kind != JsonValue::Kind::kString) {
    error = "no \"op\" string";
    return false;
  }
  out = ClientRequest{};
  if (op->string == "subscribe") {
    out.op = ClientRequest::Op::kSubscribe;
    const JsonValue* list = ReadArray(*message, "subscriptions", max_entries, error);
    if (list == nullptr) return false;
    for (const JsonValue& item : list->items) {
      if (item.kind != JsonValue::Kind::kObject) {
        error = "a subscription is an object {id, channelId}";
        return false;
      }
      Subscription s;
      if (!ReadId(item.Find("id"), "id", s.id, error) ||
          !ReadId(item.Find("channelId"), "channelId", s.channel_id, error)) {
        return false;
      }
      out.subscriptions.push_back(s);
    }
    return true;
  }
  if (op->string == "unsubscribe") {
    out.op = ClientRequest::Op::kUnsubscribe;
    const JsonValue* list = ReadArray(*message, "subscriptionIds", max_entries, error);
    if (list == nullptr) return false;
    for (const JsonValue& item : list->items) {
      std::uint32_t id = 0;
      if (!ReadId(&item, "subscriptionIds", id, error)) return false;
      out.subscription_ids.push_back(id);
    }
    return true;
  }
  error = "unsupported op " + JsonQuote(op->string.substr(0, 64)) +
          " (this server has no capabilities: only subscribe and unsubscribe)";
  return false;
}

}  // namespace xhmap::foxglove
