// SPDX-License-Identifier: Apache-2.0
// param dump on a lossy bus: each read is asked again, and what never answers is left out, said.
#include <catch2/catch.hpp>

#include <map>
#include <sstream>

#include "bringup_commands.hpp"
#include "exit_codes.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/parameters.hpp"

namespace core = robstride::core;
namespace dds = robstride::dds;
namespace rp = robstride::protocol;
using robstridectl::MotorIdentity;
using robstridectl::ReplyView;

namespace {

// Answers every request at once, except that it lets the first `lost` askings of a key time out
// (the key: "version", or a parameter's index).
class LossyRequester : public robstridectl::Requester {
 public:
  std::map<std::string, int> lost;
  std::map<std::string, int> asked;

  std::optional<ReplyView> ask(dds::msg::Request request, const std::function<void(const ReplyView&)>&) override {
    const core::AdminOp op = dds::wire::admin_op(request.op).value();
    const std::string key = op == core::AdminOp::version ? "version" : std::to_string(request.param);
    ++asked[key];
    ReplyView reply;
    if (lost[key] > 0) {
      --lost[key];
      reply.status = core::AdminStatus::timeout;
      reply.message = "timeout: no answer from hip";
      return reply;
    }
    reply.status = core::AdminStatus::ok;
    reply.version = {1, 2, 3, 4};
    reply.value = 0.5;
    return reply;
  }
  [[nodiscard]] std::string unreachable_message() const override { return "no daemon"; }
  std::optional<MotorIdentity> identify(const std::string& motor) override {
    return MotorIdentity{motor, "leg:1", 1, "rs-03", true};
  }
};

std::string key_of(std::string_view name) { return std::to_string(rp::find_parameter(name)->index); }

}  // namespace

TEST_CASE("param dump asks a timed-out read again and the dump is whole") {
  LossyRequester bus;
  bus.lost["version"] = 2;
  bus.lost[key_of("loc_kp")] = 1;
  std::ostringstream out, err;
  CHECK(robstridectl::run_param_dump(bus, "hip", "", out, err) == robstridectl::kExitOk);
  CHECK(bus.asked["version"] == 3);
  CHECK(bus.asked[key_of("loc_kp")] == 2);
  CHECK(out.str().find("firmware: 1.2.3.4") != std::string::npos);
  CHECK(out.str().find("loc_kp: 0.5") != std::string::npos);
  CHECK(out.str().find("not_read") == std::string::npos);
  CHECK(err.str().find("asking again (2 of 3)") != std::string::npos);
}

TEST_CASE("param dump leaves out, with a note, what never answers, and says the dump is incomplete") {
  LossyRequester bus;
  bus.lost["version"] = 99;
  bus.lost[key_of("loc_kp")] = 99;
  std::ostringstream out, err;
  CHECK(robstridectl::run_param_dump(bus, "hip", "", out, err) == robstridectl::kExitMotorError);
  CHECK(bus.asked["version"] == 3);
  CHECK(bus.asked[key_of("loc_kp")] == 3);
  const std::string dump = out.str();
  CHECK(dump.find("firmware: unknown (no answer in 3 attempts)") != std::string::npos);
  CHECK(dump.find("  loc_kp: 0.5") == std::string::npos);
  CHECK(dump.find("spd_kp: 0.5") != std::string::npos);  // the rest is there
  CHECK(dump.find("not_read:") != std::string::npos);
  CHECK(dump.find("loc_kp: \"timeout: no answer from hip\"") != std::string::npos);
  CHECK(err.str().find("incomplete: no answer for firmware, loc_kp in 3 attempts each") != std::string::npos);
}
