// SPDX-License-Identifier: Apache-2.0
// The dashboard's parameter backups: one at a time, and a load that a stop ends before its next write.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "api.hpp"
#include "backups.hpp"
#include "robstride/dds/wire.hpp"

namespace core = robstride::core;
namespace dds = robstride::dds;
using nlohmann::json;
using robstride::client::MotorIdentity;
using robstride::client::ReplyView;
using robstride_web::Backups;
using robstride_web::Operation;

namespace {

// A motor whose writes each wait until the test lets one through, so the test decides what
// happens between two writes.
class GatedMotor : public robstride::client::Requester {
 public:
  std::optional<ReplyView> ask(dds::msg::Request request, const std::function<void(const ReplyView&)>&) override {
    const core::AdminOp op = dds::wire::admin_op(request.op).value();
    if (op == core::AdminOp::write_param) {
      std::unique_lock lock(mutex_);
      ++writes_begun_;
      changed_.notify_all();
      changed_.wait(lock, [this] { return passes_ > 0; });
      --passes_;
      ++written_;
    }
    ReplyView reply;
    reply.status = core::AdminStatus::ok;
    reply.message = "ok";
    return reply;
  }
  [[nodiscard]] std::string unreachable_message() const override { return "no daemon"; }
  std::optional<MotorIdentity> identify(const std::string& motor) override {
    return MotorIdentity{motor, "leg:1", 1, "rs-03", true};
  }

  // Until the `nth` write (from 1) has begun and waits.
  void wait_for_write(int nth) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this, nth] { return writes_begun_ >= nth; });
  }
  void let_through(int writes) {
    const std::lock_guard lock(mutex_);
    passes_ += writes;
    changed_.notify_all();
  }
  int written() {
    const std::lock_guard lock(mutex_);
    return written_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  int writes_begun_ = 0;
  int passes_ = 0;
  int written_ = 0;
};

// Each backup gets its own requester; here each is the same gated motor.
class Forwarding : public robstride::client::Requester {
 public:
  explicit Forwarding(GatedMotor& motor) : motor_(motor) {}
  std::optional<ReplyView> ask(dds::msg::Request request,
                               const std::function<void(const ReplyView&)>& progress) override {
    return motor_.ask(request, progress);
  }
  [[nodiscard]] std::string unreachable_message() const override { return motor_.unreachable_message(); }
  std::optional<MotorIdentity> identify(const std::string& motor) override { return motor_.identify(motor); }

 private:
  GatedMotor& motor_;
};

Backups::MakeRequester requesters_of(GatedMotor& motor) {
  return [&motor] { return std::make_unique<Forwarding>(motor); };
}

Operation load_of(const std::string& motor) {
  const auto message = json{{"type", "request"},
                            {"id", 7},
                            {"op", "param_load"},
                            {"motor", motor},
                            {"file", "model: rs-03\nparams:\n  loc_kp: 30\n  spd_kp: 2.5\n  spd_ki: 0.02\n"}};
  auto parsed = robstride_web::parse_client_message(message.dump());
  REQUIRE(std::holds_alternative<Operation>(parsed));
  return std::get<Operation>(parsed);
}

// The reply a backup hands back on its thread.
class Reply {
 public:
  Backups::Done done() {
    return [this](json reply) {
      const std::lock_guard lock(mutex_);
      reply_ = std::move(reply);
      ready_.notify_all();
    };
  }
  json wait() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return reply_.has_value(); });
    return *reply_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::optional<json> reply_;
};

}  // namespace

TEST_CASE("web backups: a stop of the motor ends its load before the next write, and says how far it got") {
  GatedMotor motor;
  Backups backups(requesters_of(motor));
  Reply reply;
  backups.start(load_of("hip"), "hip", reply.done());
  motor.wait_for_write(1);
  backups.stop("knee", "knee was disabled");  // another motor's stop leaves this load alone
  motor.let_through(1);
  motor.wait_for_write(2);
  backups.stop("hip", "hip was disabled");
  motor.let_through(1);
  const json answer = reply.wait();
  CHECK(answer["ok"] == false);
  CHECK(answer["status"] == "failed");
  CHECK(answer["written"] == 2);
  CHECK(answer["message"].get<std::string>().find("stopped after 2 of 3 parameters: hip was disabled") !=
        std::string::npos);
  CHECK(motor.written() == 2);
}

TEST_CASE("web backups: one runs at a time, and another is told at once that it is busy") {
  GatedMotor motor;
  Backups backups(requesters_of(motor));
  Reply first;
  backups.start(load_of("hip"), "hip", first.done());
  motor.wait_for_write(1);
  Reply second;
  backups.start(load_of("knee"), "knee", second.done());
  const json busy = second.wait();  // answered before the first goes on
  CHECK(busy["status"] == "busy");
  CHECK(busy["message"].get<std::string>().find("a param_load of hip is running") != std::string::npos);
  backups.stop("", "the e-stop");
  motor.let_through(1);
  const json stopped = first.wait();
  CHECK(stopped["message"].get<std::string>().find("stopped after 1 of 3 parameters: the e-stop") != std::string::npos);
  Reply third;
  backups.start(load_of("knee"), "knee", third.done());  // a new load starts with no stop pending
  motor.let_through(3);
  CHECK(third.wait()["ok"] == true);
  CHECK(motor.written() == 4);
}
