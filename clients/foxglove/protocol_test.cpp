#include <gtest/gtest.h>

#include "clients/foxglove/client_state.h"
#include "clients/foxglove/json_reader.h"
#include "clients/foxglove/protocol.h"

namespace xhmap::foxglove {
namespace {

TEST(JsonReader, ReadsTheOpsOfTheProtocol) {
  std::string error;
  const auto v = ReadJson(R"( {"op":"subscribe","subscriptions":[{"id":0,"channelId":3}],
                              "x":[true,false,null,-1.5e2,"a\u00e9\ud83d\ude00\n"]} )",
                          error);
  ASSERT_TRUE(v) << error;
  EXPECT_EQ(v->Find("op")->string, "subscribe");
  EXPECT_EQ(v->Find("subscriptions")->items[0].Find("channelId")->number, 3);
  EXPECT_TRUE(v->Find("subscriptions")->items[0].Find("id")->integer);
  const auto& x = v->Find("x")->items;
  EXPECT_TRUE(x[0].boolean);
  EXPECT_EQ(x[3].number, -150.0);
  EXPECT_FALSE(x[3].integer);
  EXPECT_EQ(x[4].string, "a\xc3\xa9\xf0\x9f\x98\x80\n");
}

TEST(JsonReader, RefusesWhatIsNotStrictJson) {
  for (const char* bad : {"",
                          "{",
                          "}",
                          "{\"a\":1,}",
                          "[1,]",
                          "{\"a\":1 \"b\":2}",
                          "{'a':1}",
                          "{\"a\":01}",
                          "{\"a\":NaN}",
                          "{\"a\":1e999}",
                          "{\"a\":1}{}",
                          "{\"a\":1,\"a\":2}",
                          "\"\\ud800\"",
                          "\"\\udc00\"",
                          "\"tab\there\"",
                          "\"\\x\"",
                          "tru",
                          "-",
                          "1.",
                          ".5",
                          "\"\xff\"",
                          "\"\xc0\xaf\"",
                          "/*c*/1",
                          "[1] x"}) {
    std::string error;
    EXPECT_FALSE(ReadJson(bad, error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

TEST(JsonReader, KeepsToItsLimits) {
  std::string error;
  EXPECT_FALSE(ReadJson(std::string(100, '[') + std::string(100, ']'), error));
  EXPECT_NE(error.find("nested deeper"), std::string::npos) << error;
  EXPECT_TRUE(ReadJson("[[[[[[[[1]]]]]]]]", error));
  EXPECT_FALSE(ReadJson("[[[[[[[[[1]]]]]]]]]", error));
  std::string many = "[";
  for (int i = 0; i < 5000; ++i) many += i ? ",0" : "0";
  EXPECT_FALSE(ReadJson(many + "]", error));
  EXPECT_FALSE(ReadJson(std::string(70000, ' ') + "1", error));
}

TEST(JsonQuote, EscapesAndRepairs) {
  EXPECT_EQ(JsonQuote("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  EXPECT_EQ(JsonQuote("\xff"
                      "a"),
            "\"\\ufffda\"");
  std::string error;
  const auto back = ReadJson(JsonQuote("line\none \xc3\xa9"), error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(back->string, "line\none \xc3\xa9");
}

TEST(Protocol, MessagesAreJsonWithTheSpecsFields) {
  std::string error;
  const auto info = ReadJson(ServerInfoJson("x", "1"), error);
  ASSERT_TRUE(info) << error;
  EXPECT_EQ(info->Find("op")->string, "serverInfo");
  EXPECT_EQ(info->Find("capabilities")->items.size(), 0u);
  EXPECT_EQ(info->Find("supportedEncodings")->items[0].string, "cdr");
  const auto ad =
      ReadJson(AdvertiseJson({{7, "/obstacles/grid", "cdr", "nav_msgs/msg/OccupancyGrid", "ros2msg",
                               "std_msgs/Header header\n"}}),
               error);
  ASSERT_TRUE(ad) << error;
  const auto& c = ad->Find("channels")->items.at(0);
  EXPECT_EQ(c.Find("id")->number, 7);
  EXPECT_EQ(c.Find("topic")->string, "/obstacles/grid");
  EXPECT_EQ(c.Find("schemaEncoding")->string, "ros2msg");
  EXPECT_EQ(c.Find("schema")->string, "std_msgs/Header header\n");
  const auto st = ReadJson(StatusJson(StatusLevel::kError, "bad \"x\""), error);
  ASSERT_TRUE(st) << error;
  EXPECT_EQ(st->Find("level")->number, 2);
  const auto h = MessageDataHeader(0x04030201u, 0x0c0b0a0908070605ull);
  EXPECT_EQ(std::vector<int>(h.begin(), h.end()),
            (std::vector<int>{1, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  EXPECT_TRUE(OffersSubprotocol("foo, foxglove.websocket.v1"));
  EXPECT_FALSE(OffersSubprotocol("foxglove.websocket.v2"));
}

TEST(Protocol, ParsesSubscribeAndUnsubscribeOnly) {
  ClientRequest r;
  std::string error;
  ASSERT_TRUE(ParseClientRequest(R"({"op":"subscribe","subscriptions":[{"id":4,"channelId":1}]})",
                                 8, r, error));
  EXPECT_EQ(r.subscriptions.at(0).id, 4u);
  ASSERT_TRUE(ParseClientRequest(R"({"op":"unsubscribe","subscriptionIds":[4,5]})", 8, r, error));
  EXPECT_EQ(r.subscription_ids.size(), 2u);
  for (const char* bad : {R"({"op":"advertise","channels":[]})", R"({"subscriptions":[]})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                          R"({"op":"subscribe","subscriptions":{}})", R"([1])", "{",
                          R"({"op":"unsubscribe","subscriptionIds":[1,2,3,4,5,6,7,8,9]})"}) {
    EXPECT_FALSE(ParseClientRequest(bad, 8, r, error)) << bad;
  }
}

std::vector<std::string> Texts(ClientState& s) {
  std::vector<std::string> out;
  Outgoing o;
  while (s.Next(o)) out.push_back(o.binary ? "data" + std::to_string(o.subscription) : *o.text);
  return out;
}

std::shared_ptr<const Payload> Sample(std::size_t bytes) {
  auto p = std::make_shared<Payload>();
  p->bytes.assign(bytes, 0);
  return p;
}

TEST(ClientState, AnswersBadRequestsWithStatusesAndGoesOn) {
  const std::vector<Channel> channels = {{1, "/a", "cdr", "t", "ros2msg", ""},
                                         {2, "/b", "cdr", "t", "ros2msg", ""}};
  std::shared_ptr<const Payload> last_a = Sample(10);
  ClientState s(channels, {}, [&](std::size_t c) { return c == 0 ? last_a : nullptr; });
  s.Greet("info", "ad");
  s.OnText("{not json");
  s.OnText(R"({"op":"fetchAsset","uri":"x","requestId":1})");
  s.OnText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})");
  s.OnText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");  // gets the last
  s.OnText(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");  // id in use
  s.OnText(R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":1}]})");  // channel taken
  s.OnBinary();
  s.OnOversized(70000);
  const auto out = Texts(s);
  ASSERT_EQ(out.size(), 10u);
  EXPECT_EQ(out[0], "info");
  EXPECT_NE(out[2].find("bad JSON"), std::string::npos) << out[2];
  EXPECT_NE(out[3].find("unsupported op"), std::string::npos) << out[3];
  EXPECT_NE(out[4].find("no channel 99"), std::string::npos) << out[4];
  EXPECT_EQ(out[5], "data1");
  EXPECT_NE(out[6].find("in use"), std::string::npos) << out[6];
  EXPECT_NE(out[7].find("\"level\":1"), std::string::npos) << out[7];
  EXPECT_NE(out[9].find("70000"), std::string::npos) << out[9];
  EXPECT_EQ(s.subscription_count(), 1u);
}

TEST(ClientState, QueueIsBoundedDroppingTheOldestOfAChannel) {
  const std::vector<Channel> channels = {{1, "/a", "cdr", "t", "ros2msg", ""},
                                         {2, "/b", "cdr", "t", "ros2msg", ""}};
  ClientLimits limits;
  limits.queue_per_channel = 3;
  limits.max_queued_bytes = 1000;
  limits.max_queued_texts = 2;
  ClientState s(channels, limits, nullptr);
  s.OnText(
      R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":1},{"id":20,"channelId":2}]})");
  for (int i = 0; i < 100; ++i) s.Publish(0, Sample(10));
  s.Publish(1, Sample(10));
  EXPECT_EQ(s.dropped(), 97u);
  EXPECT_EQ(Texts(s), (std::vector<std::string>{"data10", "data10", "data10", "data20"}));
  for (int i = 0; i < 10; ++i) s.Publish(1, Sample(400));  // over the bytes: oldest go
  EXPECT_LE(s.queued_bytes(), 1000u);
  for (int i = 0; i < 10; ++i) s.OnText("x");
  EXPECT_EQ(Texts(s).size(), 2u + 2u);
  // Unsubscribed: nothing more of it, nothing queued of it is sent.
  s.Publish(0, Sample(10));
  s.OnText(R"({"op":"unsubscribe","subscriptionIds":[10]})");
  s.Publish(0, Sample(10));
  EXPECT_TRUE(s.empty());
}

}  // namespace
}  // namespace xhmap::foxglove
