// SPDX-License-Identifier: Apache-2.0
// What the shell test needs beyond robstridectl to attack a secured daemon:
//   security_probe clear PREFIX SECONDS            an unauthenticated participant: what does it match?
//   security_probe request KEYSTORE NAME PARTITION OP MOTOR PREFIX
//                                                  a request written in a partition of the caller's choice
//   security_probe expired KEYSTORE NAME ROLE      an identity whose validity ended yesterday
// Exit codes: 0 done / answered ok, 1 answered with a refusal, 3 nobody matched, 10 DDS refused the writer.
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "robstride/dds/client_id.hpp"
#include "robstride/dds/messages.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/security/identity.hpp"
#include "robstride/security/keystore.hpp"

namespace {

using namespace robstride;
using Clock = std::chrono::steady_clock;

template <typename Ready>
bool wait_for(double seconds, Ready ready) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (!ready()) {
    if (Clock::now() > end) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

int clear(const std::string& prefix, double seconds) {
  const dds::TopicNames names(prefix);
  dds::Participant participant(DDS_DOMAIN_DEFAULT);
  dds::Topic state_topic(participant, robstride_msgs_msg_dds__BusState__desc, names.state, dds::Qos());
  dds::Topic request_topic(participant, robstride_msgs_msg_dds__Request__desc, names.request, dds::Qos());
  dds::Topic command_topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, dds::Qos());
  dds::Reader<dds::msg::BusState> state(participant, state_topic, dds::Qos::with(dds::qos::state));
  dds::Writer<dds::msg::Request> requests(participant, request_topic, dds::Qos::with(dds::qos::request));
  dds::Writer<dds::msg::Command> commands(participant, command_topic, dds::Qos::with(dds::qos::command_writer));
  const bool matched = wait_for(
      seconds, [&] { return state.matched_writers() + requests.matched_readers() + commands.matched_readers() > 0; });
  // Sent whatever matched: the daemon must never see them (the test reads its audit log).
  for (const std::uint8_t op : {dds::wire::kOpEstopRelease, dds::wire::to_wire(core::AdminOp::enable)}) {
    dds::msg::Request r{};
    dds::set_text(r.client_id, "security_probe_clear");
    r.op = op;
    dds::set_text(r.motor, "shoulder");
    requests.write(r);
  }
  std::size_t samples = 0;
  state.take([&samples](const dds::msg::BusState&) { ++samples; });
  fmt::print("matched {} state writer(s), {} request reader(s), {} command reader(s); {} state sample(s)\n",
             state.matched_writers(), requests.matched_readers(), commands.matched_readers(), samples);
  return matched || samples > 0 ? 0 : 3;
}

int request(const std::string& keystore, const std::string& name, const std::string& partition,
            const std::string& op_name, const std::string& motor, const std::string& prefix) {
  const security::Identity identity = security::load_identity(keystore, name);
  const dds::TopicNames names(prefix);
  dds::Participant participant(DDS_DOMAIN_DEFAULT, &identity.files);
  dds::Topic request_topic(participant, robstride_msgs_msg_dds__Request__desc, names.request, dds::Qos());
  dds::Topic reply_topic(participant, robstride_msgs_msg_dds__Reply__desc, names.reply, dds::Qos());
  dds::Reader<dds::msg::Reply> replies(participant, reply_topic, dds::Qos::with(dds::qos::reply));
  dds::Qos writer_qos = dds::Qos::with(dds::qos::request);
  if (!partition.empty()) {
    writer_qos.partition(partition);
  }
  std::optional<dds::Writer<dds::msg::Request>> requests;
  try {
    requests.emplace(participant, request_topic, writer_qos);
  } catch (const dds::DdsError& e) {
    fmt::print("writer refused: {}\n", e.what());
    return 10;
  }
  if (!wait_for(5.0, [&] { return requests->matched_readers() > 0 && replies.matched_writers() > 0; })) {
    fmt::print("no daemon matched the request writer in partition '{}'\n", partition);
    return 3;
  }
  dds::msg::Request r{};
  const std::string client = dds::unique_client_id("security_probe");
  dds::set_text(r.client_id, client);
  r.request_id = 1;
  r.op = op_name == "estop"           ? dds::wire::kOpEstop
         : op_name == "estop-release" ? dds::wire::kOpEstopRelease
                                      : dds::wire::to_wire(core::AdminOp::enable);
  dds::set_text(r.motor, motor);
  requests->write(r);
  int code = 3;
  wait_for(5.0, [&] {
    replies.take([&](const dds::msg::Reply& reply) {
      if (dds::text_of(reply.client_id) == client &&
          dds::wire::admin_status(reply.status) != core::AdminStatus::progress) {
        fmt::print("reply: {}\n", dds::text_of(reply.message));
        code = dds::wire::admin_status(reply.status) == core::AdminStatus::ok ? 0 : 1;
      }
    });
    return code != 3;
  });
  return code;
}

// Opens the command topic and a command writer as `name`: what DDS Security allows that identity.
int command(const std::string& keystore, const std::string& name, const std::string& prefix) {
  const security::Identity identity = security::load_identity(keystore, name);
  const dds::TopicNames names(prefix);
  dds::Participant participant(DDS_DOMAIN_DEFAULT, &identity.files);
  try {
    dds::Topic topic(participant, robstride_msgs_msg_dds__Command__desc, names.command, dds::Qos());
    dds::Writer<dds::msg::Command> writer(participant, topic, dds::Qos::with(dds::qos::command_writer));
  } catch (const dds::DdsError& e) {
    fmt::print("writer refused: {}\n", e.what());
    return 10;
  }
  fmt::print("command writer created\n");
  return 0;
}

int expired(const std::string& keystore, const std::string& name, const std::string& role) {
  const auto parsed = dds::parse_role(role);
  if (!parsed) {
    fmt::print(stderr, "security_probe: unknown role {}\n", role);
    return 2;
  }
  security::add_identity(keystore, name, *parsed, security::Validity{-std::chrono::hours(48), -std::chrono::hours(24)});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string usage =
      "usage: security_probe clear PREFIX SECONDS | request KEYSTORE NAME PARTITION OP MOTOR "
      "PREFIX | command KEYSTORE NAME PREFIX | expired KEYSTORE NAME ROLE";
  try {
    const std::string what = argc > 1 ? argv[1] : "";
    if (what == "clear" && argc == 4) {
      return clear(argv[2], std::atof(argv[3]));
    }
    if (what == "request" && argc == 8) {
      return request(argv[2], argv[3], argv[4], argv[5], argv[6], argv[7]);
    }
    if (what == "command" && argc == 5) {
      return command(argv[2], argv[3], argv[4]);
    }
    if (what == "expired" && argc == 5) {
      return expired(argv[2], argv[3], argv[4]);
    }
    fmt::print(stderr, "{}\n", usage);
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "security_probe: {}\n", e.what());
    return 2;
  }
}
