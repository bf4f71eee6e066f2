// A Foxglove WebSocket client's text message as xhmap-foxglove reads it:
// ClientState::OnText (strict JSON, then subscribe / unsubscribe) on a
// state with channels and a last sample, then samples published. Any
// message is answered or handled, never more than the limits queued; a
// JSON string the reader returns quotes back to itself.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "clients/foxglove/client_state.h"
#include "clients/foxglove/json_reader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fg = xhmap::foxglove;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  static const std::vector<fg::Channel> channels = {{1, "/a", "cdr", "t", "ros2msg", ""},
                                                    {2, "/b", "cdr", "t", "ros2msg", ""},
                                                    {7, "/c", "cdr", "t", "ros2msg", ""}};
  auto last = std::make_shared<fg::Payload>();
  last->bytes.assign(100, 1);
  fg::ClientLimits limits;
  limits.queue_per_channel = 2;
  limits.max_queued_bytes = 1000;
  limits.max_queued_texts = 4;
  fg::ClientState state(channels, limits, [&](std::size_t) { return last; });
  const std::uint64_t statuses = state.statuses();
  state.OnText(text);
  const bool answered = state.statuses() > statuses;
  XHMAP_FUZZ_CHECK(state.subscription_count() <= limits.max_subscriptions);
  for (int i = 0; i < 10; ++i) {
    for (std::size_t c = 0; c < channels.size(); ++c) state.Publish(c, last);
    state.OnText(text);
  }
  XHMAP_FUZZ_CHECK(state.queued_bytes() <= limits.max_queued_bytes + 113);
  std::size_t texts = 0, data_messages = 0;
  fg::Outgoing out;
  while (state.Next(out)) (out.binary ? data_messages : texts)++;
  XHMAP_FUZZ_CHECK(texts <= limits.max_queued_texts);
  XHMAP_FUZZ_CHECK(data_messages <= channels.size() * limits.queue_per_channel);

  std::string error;
  const auto value = fg::ReadJson(text, error);
  if (!value) XHMAP_FUZZ_CHECK(!error.empty() && answered);
  if (value && value->kind == fg::JsonValue::Kind::kString) {
    std::string again_error;
    const auto again = fg::ReadJson(fg::JsonQuote(value->string), again_error);
    XHMAP_FUZZ_CHECK(again && again->string == value->string);
  }
  return 0;
}
