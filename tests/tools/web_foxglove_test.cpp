// SPDX-License-Identifier: Apache-2.0
// robstride-web's Foxglove protocol, its pure parts: what a client may send, the messages the
// gateway sends, the bus read from a CDR sample, and what the relay keeps for a new subscriber.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "foxglove.hpp"
#include "foxglove_relay.hpp"
#include "server.hpp"

namespace {

namespace fox = robstride_web::foxglove;
using nlohmann::json;

template <typename T>
T as(const fox::ClientMessage& m) {
  REQUIRE(std::holds_alternative<T>(m));
  return std::get<T>(m);
}

std::string refusal_of(const std::string& text) { return as<fox::Refused>(fox::parse_client_message(text)).reason; }

std::vector<std::byte> bytes(std::initializer_list<int> values) {
  std::vector<std::byte> out;
  for (const int v : values) {
    out.push_back(static_cast<std::byte>(v));
  }
  return out;
}

robstride_web::FoxgloveRelay::Sample sample(fox::Topic topic, const std::string& bus, std::int64_t written_ns) {
  auto s = std::make_shared<robstride_web::DaemonSample>();
  s->topic = topic;
  s->bus = bus;
  s->written_ns = written_ns;
  return s;
}

}  // namespace

TEST_CASE("foxglove: subscribe and unsubscribe are read, and every other client message is refused, saying why") {
  const auto subscribe = as<fox::Subscribe>(fox::parse_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":1},{"id":4294967295,"channelId":4}]})"));
  REQUIRE(subscribe.subscriptions.size() == 2);
  CHECK(subscribe.subscriptions[0].id == 0);
  CHECK(subscribe.subscriptions[0].topic == fox::Topic::state);
  CHECK(subscribe.subscriptions[1].id == 4294967295U);
  CHECK(subscribe.subscriptions[1].topic == fox::Topic::parameters);
  const auto unsubscribe =
      as<fox::Unsubscribe>(fox::parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[7,0]})"));
  CHECK(unsubscribe.subscription_ids == std::vector<std::uint32_t>{7, 0});

  CHECK_THAT(refusal_of(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})"),
             Catch::Contains("below 2^32") && Catch::Contains("nothing was subscribed"));
  CHECK_THAT(refusal_of(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":5}]})"),
             Catch::Contains("channel (1 to 4)"));
  CHECK_THAT(refusal_of(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":0}]})"),
             Catch::Contains("channel (1 to 4)"));
  CHECK_THAT(refusal_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})"), Catch::Contains("-1"));
  CHECK_THAT(refusal_of(R"({"op":"subscribe","subscriptions":{"id":1}})"), Catch::Contains("must be a list"));
  std::string many = R"({"op":"subscribe","subscriptions":[)";
  for (int i = 0; i < 17; ++i) {
    many += (i > 0 ? "," : "") + json{{"id", i}, {"channelId", 1}}.dump();
  }
  CHECK_THAT(refusal_of(many + "]}"), Catch::Contains("at most 16"));
  CHECK_THAT(refusal_of(R"({"op":"unsubscribe","subscriptionIds":["1"]})"), Catch::Contains("not a subscription id"));

  CHECK_THAT(refusal_of(R"({"op":"advertise","channels":[{"id":1,"topic":"/cmd","encoding":"json"}]})"),
             Catch::Contains("client publishing is not offered") && Catch::Contains("nothing was sent"));
  CHECK_THAT(refusal_of(R"({"op":"setParameters","parameters":[{"name":"loc_kp","value":1}]})"),
             Catch::Contains("nothing was read or written"));
  CHECK_THAT(refusal_of(R"({"op":"fetchAsset","uri":"file:///etc/passwd","requestId":1})"),
             Catch::Contains("'fetchAsset' is not offered"));
  CHECK_THAT(refusal_of("not json"), Catch::Contains("JSON object with an 'op'"));
  CHECK_THAT(refusal_of(R"({"op":3})"), Catch::Contains("JSON object with an 'op'"));
  CHECK_THAT(refusal_of(R"(["subscribe"])"), Catch::Contains("JSON object with an 'op'"));
}

TEST_CASE("foxglove: the server info offers no capability, and each channel carries its ros2msg schema") {
  const json info = json::parse(fox::server_info("robstride-web 1", "rt/robstride/", "42"));
  CHECK(info["op"] == "serverInfo");
  CHECK(info["capabilities"] == json::array());
  CHECK(info["sessionId"] == "42");

  const json advertise = json::parse(fox::advertise("rt/arm/"));
  CHECK(advertise["op"] == "advertise");
  const json& channels = advertise["channels"];
  REQUIRE(channels.size() == 4);
  const std::vector<std::pair<std::string, std::string>> expected{
      {"/arm/state", "robstride_msgs/msg/BusState"},
      {"/arm/events", "robstride_msgs/msg/Event"},
      {"/arm/diagnostics", "robstride_msgs/msg/BusDiagnostics"},
      {"/arm/parameters", "robstride_msgs/msg/Parameters"}};
  for (std::size_t i = 0; i < channels.size(); ++i) {
    CHECK(channels[i]["id"] == i + 1);
    CHECK(channels[i]["topic"] == expected[i].first);
    CHECK(channels[i]["schemaName"] == expected[i].second);
    CHECK(channels[i]["encoding"] == "cdr");
    CHECK(channels[i]["schemaEncoding"] == "ros2msg");
    CHECK(fox::channel_topic(channels[i]["id"].get<std::uint64_t>()) == fox::kTopics[i]);
  }
  CHECK_THAT(channels[0]["schema"].get<std::string>(), Catch::Contains("MSG: robstride_msgs/MotorState"));
  CHECK_THAT(channels[3]["schema"].get<std::string>(), Catch::Contains("MSG: robstride_msgs/ParameterValue"));

  const json status = json::parse(fox::status(fox::Level::warning, "careful"));
  CHECK(status == json{{"op", "status"}, {"level", 1}, {"message", "careful"}});
  CHECK(json::parse(fox::status(fox::Level::warning, "gone", "robstrided"))["id"] == "robstrided");
  CHECK(json::parse(fox::remove_status("robstrided")) == json{{"op", "removeStatus"}, {"statusIds", {"robstrided"}}});
}

TEST_CASE("foxglove: a Message Data is opcode 1, the subscription and the time little-endian, then the CDR") {
  const auto cdr = bytes({0x00, 0x01, 0x00, 0x00, 0xAB});
  const std::string data = fox::message_data(0x01020304, 0x1122334455667788, cdr);
  REQUIRE(data.size() == 1 + 4 + 8 + cdr.size());
  const auto at = [&data](std::size_t i) { return static_cast<unsigned char>(data[i]); };
  CHECK(at(0) == 0x01);
  CHECK((at(1) == 0x04 && at(2) == 0x03 && at(3) == 0x02 && at(4) == 0x01));
  CHECK((at(5) == 0x88 && at(12) == 0x11));
  CHECK(at(17) == 0xAB);
}

TEST_CASE("foxglove: the bus is read from a CDR sample's first string, in either byte order, or not at all") {
  // "arm": length 4 with the NUL, little-endian (encapsulation 0x0001) and big-endian (0x0000).
  CHECK(fox::leading_string(bytes({0x00, 0x01, 0x00, 0x00, 4, 0, 0, 0, 'a', 'r', 'm', 0, 9, 9})) == "arm");
  CHECK(fox::leading_string(bytes({0x00, 0x00, 0x00, 0x00, 0, 0, 0, 4, 'a', 'r', 'm', 0})) == "arm");
  CHECK(fox::leading_string(bytes({0x00, 0x07, 0x00, 0x00, 1, 0, 0, 0, 0})) == "");  // XCDR2 little-endian, empty
  CHECK_FALSE(fox::leading_string(bytes({0x00, 0x01, 0x00, 0x00, 5, 0, 0, 0, 'a', 'r', 'm', 0})));  // past the end
  CHECK_FALSE(fox::leading_string(bytes({0x00, 0x01, 0x00, 0x00, 3, 0, 0, 0, 'a', 'r', 'm'})));     // no NUL
  CHECK_FALSE(fox::leading_string(bytes({0x00, 0x01, 0x00, 0x00, 0, 0, 0, 0, 0})));                 // no length
  CHECK_FALSE(fox::leading_string(bytes({0x00, 0x01, 0x00, 0x00, 0, 1, 0, 0, 0})));  // 256 + 0 is too long
  CHECK_FALSE(fox::leading_string(bytes({0x00, 0x01, 0x00})));
}

TEST_CASE(
    "foxglove relay: a new subscriber gets each bus's newest state and diagnostics, the newest events and "
    "parameters, bounded") {
  robstride_web::FoxgloveRelay relay;
  for (int i = 0; i < 100; ++i) {
    relay.deliver(sample(fox::Topic::state, "bus" + std::to_string(i % 70), i));
    relay.deliver(sample(fox::Topic::events, "arm", i));
  }
  relay.deliver(sample(fox::Topic::diagnostics, "arm", 1));
  relay.deliver(sample(fox::Topic::diagnostics, "arm", 2));
  relay.deliver(sample(fox::Topic::diagnostics, "leg", 3));
  relay.deliver(sample(fox::Topic::parameters, "", 5));
  relay.deliver(sample(fox::Topic::parameters, "", 6));

  const auto states = relay.history(fox::Topic::state);
  CHECK(states.size() == robstride_web::FoxgloveRelay::kMaxBuses);
  const auto bus0 = std::find_if(states.begin(), states.end(), [](const auto& s) { return s->bus == "bus0"; });
  REQUIRE(bus0 != states.end());
  CHECK((*bus0)->written_ns == 70);  // the newest of bus0, not its first
  const auto events = relay.history(fox::Topic::events);
  REQUIRE(events.size() == robstride_web::FoxgloveRelay::kRecentEvents);
  CHECK(events.front()->written_ns == 100 - 64);
  CHECK(events.back()->written_ns == 99);
  const auto diagnostics = relay.history(fox::Topic::diagnostics);
  REQUIRE(diagnostics.size() == 2);
  CHECK(diagnostics[0]->written_ns == 2);
  const auto parameters = relay.history(fox::Topic::parameters);
  REQUIRE(parameters.size() == 1);
  CHECK(parameters[0]->written_ns == 6);
}

TEST_CASE("foxglove relay: states handed to a stalled io thread stop at a bound, events do not, and it catches up") {
  boost::asio::io_context io;  // not run until polled: the stalled thread
  robstride_web::ServerOptions options;
  options.listen = {boost::asio::ip::make_address("127.0.0.1"), 0};
  robstride_web::Server server(io, options);
  const auto arm = bytes({0x00, 0x01, 0x00, 0x00, 4, 0, 0, 0, 'a', 'r', 'm', 0});
  for (int i = 0; i < 1000; ++i) {
    server.on_sample(fox::Topic::state, arm, i);
  }
  for (int i = 0; i < 10; ++i) {
    server.on_sample(fox::Topic::events, arm, i);
  }
  CHECK(io.poll() == robstride_web::Server::kMaxSamplesPosted + 10);
  CHECK(server.foxglove().history(fox::Topic::events).size() == 10);
  const auto states = server.foxglove().history(fox::Topic::state);
  REQUIRE(states.size() == 1);
  CHECK(states[0]->bus == "arm");
  io.restart();
  server.on_sample(fox::Topic::state, arm, 5000);
  CHECK(io.poll() == 1);
  CHECK(server.foxglove().history(fox::Topic::state)[0]->written_ns == 5000);
}
