// SPDX-License-Identifier: Apache-2.0
// Backups on a lossy bus and loads that must write all or nothing, against a fake requester.
#include <catch2/catch.hpp>

#include <map>
#include <vector>

#include "robstride/dds/wire.hpp"
#include "robstride/param_backup/param_backup.hpp"
#include "robstride/protocol/parameters.hpp"

namespace core = robstride::core;
namespace dds = robstride::dds;
namespace rp = robstride::protocol;
namespace backup = robstride::param_backup;
using robstride::client::MotorIdentity;
using robstride::client::ReplyView;

namespace {

// Answers every request at once, except that it lets the first `lost` askings of a key time out
// (the key: "version", "save", or a parameter's index), and refuses the writes in `refused`.
class FakeMotor : public robstride::client::Requester {
 public:
  std::map<std::string, int> lost;
  std::map<std::string, int> asked;
  std::vector<std::pair<std::uint16_t, double>> written;
  std::vector<std::uint16_t> refused;
  std::string model = "rs-03";

  std::optional<ReplyView> ask(dds::msg::Request request, const std::function<void(const ReplyView&)>&) override {
    const core::AdminOp op = dds::wire::admin_op(request.op).value();
    const std::string key = op == core::AdminOp::version ? "version"
                            : op == core::AdminOp::save  ? "save"
                                                         : std::to_string(request.param);
    ++asked[key];
    ReplyView reply;
    if (lost[key] > 0) {
      --lost[key];
      reply.status = core::AdminStatus::timeout;
      reply.message = "timeout: no answer from hip";
      return reply;
    }
    if (op == core::AdminOp::write_param) {
      if (std::find(refused.begin(), refused.end(), request.param) != refused.end()) {
        reply.status = core::AdminStatus::rejected;
        reply.message = "rejected: hip is enabled";
        return reply;
      }
      written.emplace_back(request.param, request.value);
    }
    reply.status = core::AdminStatus::ok;
    reply.message = op == core::AdminOp::save ? "save hip: ok" : "ok";
    reply.version = {1, 2, 3, 4};
    // A value every parameter may hold: the integer ones are switches, enums and steps.
    const rp::ParamInfo* info = rp::find_parameter(request.param);
    reply.value = info != nullptr && info->type != rp::ParamType::f32 ? 1 : 0.5;
    return reply;
  }
  [[nodiscard]] std::string unreachable_message() const override { return "no daemon"; }
  std::optional<MotorIdentity> identify(const std::string& motor) override {
    return MotorIdentity{motor, "leg:1", 1, model, true};
  }
};

std::string key_of(std::string_view name) { return std::to_string(rp::find_parameter(name)->index); }
std::uint16_t index_of(std::string_view name) { return rp::find_parameter(name)->index; }

struct Notes {
  std::vector<std::string> said;
  backup::Notes sink() {
    return [this](const std::string& note) { said.push_back(note); };
  }
  [[nodiscard]] bool has(const std::string& text) const {
    return std::any_of(said.begin(), said.end(), [&](const auto& s) { return s.find(text) != std::string::npos; });
  }
};

constexpr std::string_view kDump =
    "motor: hip\nwhere: leg:1\nmodel: rs-03\nparams:\n  loc_kp: 30\n  spd_kp: 2.5\n  spd_ki: 0.02\n";

backup::LoadPlan plan_of(FakeMotor& motor, const std::string& text, bool force = false, Notes* notes = nullptr) {
  Notes ignored;
  auto planned = backup::plan_load(motor, "hip", text, "hip.yaml", force, "--force", (notes ? *notes : ignored).sink());
  const auto* failure = std::get_if<backup::Failure>(&planned);
  INFO((failure != nullptr ? failure->message : std::string("planned")));
  REQUIRE(failure == nullptr);
  return std::get<backup::LoadPlan>(planned);
}

std::string refusal_of(FakeMotor& motor, const std::string& text) {
  auto planned = backup::plan_load(motor, "hip", text, "hip.yaml", false, "--force", {});
  const auto* failure = std::get_if<backup::Failure>(&planned);
  REQUIRE(failure != nullptr);
  CHECK(failure->kind == backup::Failure::Kind::bad_file);
  return failure->message;
}

}  // namespace

TEST_CASE("param dump asks a timed-out read again and the dump is whole") {
  FakeMotor bus;
  bus.lost["version"] = 2;
  bus.lost[key_of("loc_kp")] = 1;
  Notes notes;
  auto result = backup::dump(bus, "hip", notes.sink());
  REQUIRE(std::holds_alternative<backup::Dump>(result));
  const auto& dump = std::get<backup::Dump>(result);
  CHECK(bus.asked["version"] == 3);
  CHECK(bus.asked[key_of("loc_kp")] == 2);
  CHECK(dump.text.find("firmware: 1.2.3.4") != std::string::npos);
  CHECK(dump.text.find("loc_kp: 0.5") != std::string::npos);
  CHECK(dump.text.find("not_read") == std::string::npos);
  CHECK(notes.has("asking again (2 of 3)"));
  CHECK(backup::incomplete_message("hip", dump).empty());
}

TEST_CASE("param dump leaves out, with a note, what never answers, and says the dump is incomplete") {
  FakeMotor bus;
  bus.lost["version"] = 99;
  bus.lost[key_of("loc_kp")] = 99;
  auto result = backup::dump(bus, "hip", {});
  REQUIRE(std::holds_alternative<backup::Dump>(result));
  const auto& dump = std::get<backup::Dump>(result);
  CHECK(bus.asked["version"] == 3);
  CHECK(bus.asked[key_of("loc_kp")] == 3);
  CHECK(dump.text.find("firmware: unknown (no answer in 3 attempts)") != std::string::npos);
  CHECK(dump.text.find("  loc_kp: 0.5") == std::string::npos);
  CHECK(dump.text.find("spd_kp: 0.5") != std::string::npos);  // the rest is there
  CHECK(dump.text.find("not_read:") != std::string::npos);
  CHECK(dump.text.find("loc_kp: \"timeout: no answer from hip\"") != std::string::npos);
  CHECK(backup::incomplete_message("hip", dump).find("incomplete: no answer for firmware, loc_kp in 3 attempts each") !=
        std::string::npos);
}

TEST_CASE("a dump loads back: every parameter written and read back, then stored") {
  FakeMotor bus;
  auto result = backup::dump(bus, "hip", {});
  REQUIRE(std::holds_alternative<backup::Dump>(result));
  const auto plan = plan_of(bus, std::get<backup::Dump>(result).text);
  CHECK(plan.writes.size() == std::get<backup::Dump>(result).written);
  const auto loaded = backup::load(bus, plan, true, {});
  CHECK_FALSE(loaded.failed);
  CHECK(loaded.written == plan.writes.size());
  CHECK(bus.written.size() == plan.writes.size());
  CHECK(loaded.stored == "save hip: ok");
}

TEST_CASE("a load that cannot write every value writes none") {
  FakeMotor bus;
  SECTION("a value outside the model's range") {
    const std::string refusal = refusal_of(bus, "model: rs-03\nparams:\n  spd_kp: 2\n  loc_kp: -1\n");
    CHECK(refusal.find("hip.yaml: loc_kp = -1: ") == 0);
    CHECK(refusal.find("(rs-03); nothing was written") != std::string::npos);
  }
  SECTION("a parameter the daemon owns") {
    CHECK(refusal_of(bus, std::string(kDump) + "  run_mode: 1\n")
              .find("'run_mode' is not a parameter a backup can restore") != std::string::npos);
  }
  SECTION("a parameter given twice") {
    CHECK(refusal_of(bus, std::string(kDump) + "  loc_kp: 5\n").find("loc_kp is given twice") != std::string::npos);
  }
  SECTION("a value that is not a number") {
    CHECK(refusal_of(bus, "model: rs-03\nparams:\n  loc_kp: fast\n").find("loc_kp must be a number") !=
          std::string::npos);
  }
  SECTION("a value the parameter's type cannot hold") {
    CHECK(refusal_of(bus, "model: rs-03\nparams:\n  loc_kp: .nan\n").find("loc_kp = nan") != std::string::npos);
  }
  SECTION("a key that is no name") {
    CHECK(refusal_of(bus, "params:\n  ? [a, b]\n  : 1\n").find("each key must be a parameter's name") !=
          std::string::npos);
  }
  SECTION("not a dump") {
    CHECK(refusal_of(bus, "- just\n- a list\n").find("expected a 'params' mapping") != std::string::npos);
    CHECK(refusal_of(bus, "params: [unclosed\n").find("hip.yaml: ") == 0);
  }
  SECTION("another model's dump, unless forced") {
    bus.model = "rs-00";
    CHECK(refusal_of(bus, std::string(kDump)).find("is a dump of an rs-03 (hip at leg:1); hip is an rs-00") !=
          std::string::npos);
    Notes notes;
    const auto plan = plan_of(bus, std::string(kDump), true, &notes);
    CHECK(plan.writes.size() == 3);
    CHECK(notes.has("warning: loading a dump of an rs-03 into hip, an rs-00 (--force)"));
  }
  CHECK(bus.written.empty());
}

TEST_CASE("a load stops before its next write when told, and says how far it got") {
  FakeMotor bus;
  const auto plan = plan_of(bus, std::string(kDump));
  int writes_allowed = 2;
  const auto loaded = backup::load(bus, plan, true, [&]() -> std::optional<std::string> {
    if (writes_allowed-- > 0) {
      return std::nullopt;
    }
    return "the e-stop";
  });
  REQUIRE(loaded.failed);
  CHECK(loaded.written == 2);
  CHECK(bus.written.size() == 2);
  CHECK(bus.asked["save"] == 0);
  CHECK(loaded.failed->message.find("stopped after 2 of 3 parameters: the e-stop") != std::string::npos);
}

TEST_CASE("a load into an enabled motor, which refuses zero-frame writes, writes nothing") {
  FakeMotor bus;
  bus.refused = {index_of("zero_sta"), index_of("add_offset")};
  const auto plan = plan_of(bus, std::string(kDump) + "  add_offset: 0.25\n");
  const auto loaded = backup::load(bus, plan, false, {});
  REQUIRE(loaded.failed);
  CHECK(loaded.written == 0);
  CHECK(bus.written.empty());
}

TEST_CASE("a refused write ends the load and says what was written before it") {
  FakeMotor bus;
  bus.refused.push_back(index_of("spd_kp"));
  const auto loaded = backup::load(bus, plan_of(bus, std::string(kDump)), true, {});
  REQUIRE(loaded.failed);
  CHECK(loaded.failed->kind == backup::Failure::Kind::motor);
  CHECK(loaded.failed->message == "rejected: hip is enabled (1 of 3 parameters were written before it)");
  CHECK(bus.asked["save"] == 0);
}
