// SPDX-License-Identifier: Apache-2.0
// robstride-web's pure parts: what a client may send, the files it may fetch, the write token.
#include <sys/stat.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "api.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/dds/wire.hpp"
#include "server.hpp"
#include "token.hpp"

namespace {

namespace web = robstride_web;
namespace core = robstride::core;
namespace wire = robstride::dds::wire;

template <typename T>
T as(const web::ClientMessage& m) {
  REQUIRE(std::holds_alternative<T>(m));
  return std::get<T>(m);
}

std::string reason_of(const std::string& text) { return as<web::Invalid>(web::parse_client_message(text)).reason; }

struct TempFile {
  explicit TempFile(const std::string& text, mode_t mode) {
    std::ofstream(path) << text;
    ::chmod(path.c_str(), mode);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  TempFile(TempFile&&) = delete;
  TempFile& operator=(TempFile&&) = delete;
  ~TempFile() { std::filesystem::remove(path); }
  std::string path =
      (std::filesystem::temp_directory_path() / ("robstride-web-token-" + std::to_string(::getpid()))).string();
};

}  // namespace

TEST_CASE("a request becomes the daemon's request, checked field by field") {
  const auto set = as<web::Operation>(web::parse_client_message(
      R"({"type":"request","id":"a7","op":"param_set","motor":"shoulder","param":"limit_spd","value":4.5,)"
      R"("verify":true,"store":true})"));
  CHECK(set.id == R"("a7")");
  CHECK(set.writes);
  CHECK(set.request.op == wire::to_wire(core::AdminOp::write_param));
  CHECK(std::string(set.request.motor) == "shoulder");
  CHECK(set.request.param == 0x7017);
  CHECK(set.request.value == Approx(4.5));
  CHECK(set.request.verify);
  CHECK(set.request.store);

  const auto get = as<web::Operation>(
      web::parse_client_message(R"({"type":"request","id":3,"op":"param_get","motor":"leg:2","param":28702})"));
  CHECK_FALSE(get.writes);
  CHECK(get.request.param == 0x701E);

  CHECK(as<web::Operation>(web::parse_client_message(R"({"type":"request","op":"estop"})")).request.op ==
        wire::kOpEstop);
  CHECK(as<web::Operation>(web::parse_client_message(R"({"type":"request","op":"estop_release"})")).request.op ==
        wire::kOpEstopRelease);
  const auto zero =
      as<web::Operation>(web::parse_client_message(R"({"type":"request","op":"zero","motor":"m","confirm":true})"));
  CHECK(zero.request.op == wire::to_wire(core::AdminOp::zero));
  CHECK_FALSE(zero.request.store);
}

TEST_CASE("bad input is answered with what is wrong, and never reaches the daemon") {
  CHECK_THAT(reason_of("{"), Catch::StartsWith("not a JSON object"));
  CHECK_THAT(reason_of(R"({"type":"request","op":"zero","motor":"m"})"), Catch::Contains("\"confirm\": true"));
  CHECK_THAT(
      reason_of(R"({"type":"request","op":"set_id","motor":"m"})"),
      Catch::Contains("'op' must be one of: param_get, param_set, enable, disable, clear_fault, set_mode, zero, save"));
  CHECK_THAT(reason_of(R"({"type":"request","op":"param_get","motor":"m","param":70000})"),
             Catch::Contains("'param' must name a parameter") && Catch::Contains("70000"));
  CHECK_THAT(reason_of(R"({"type":"request","op":"param_set","motor":"m","param":"loc_kp","value":1,"store":1})"),
             Catch::Contains("'store' must be true or false"));
  CHECK_THAT(reason_of(R"({"type":"subscribe","state_hz":-1})"), Catch::Contains("0..200"));
  CHECK_THAT(reason_of(R"({"type":"auth","token":""})"), Catch::Contains("'token'"));
  // A motor name the DDS field would cut could name another motor: refused, not truncated.
  const std::string long_name(64, 'x');
  CHECK_THAT(reason_of(R"({"type":"request","op":"enable","motor":")" + long_name + R"("})"),
             Catch::Contains("longer than 63"));
  const auto bad_id = as<web::Invalid>(web::parse_client_message(R"({"type":"request","id":9,"op":"launch"})"));
  CHECK(bad_id.id == "9");  // the client can tell which request it was
}

TEST_CASE("the gateway's own operations never reach the daemon as an e-stop release, and check their fields") {
  for (const char* text :
       {R"({"type":"request","op":"param_dump","motor":"hip"})",
        R"({"type":"request","op":"param_load","motor":"hip","file":"params: {}","store":true,"force":true})",
        R"({"type":"request","op":"record_start","seconds":30,"topics":["state","events"]})",
        R"({"type":"request","op":"record_stop"})"}) {
    const auto op = as<web::Operation>(web::parse_client_message(text));
    CHECK(op.where != web::Operation::Where::daemon);
    CHECK(op.request.op == wire::to_wire(core::AdminOp::read_param));  // a read of no parameter, refused there
    CHECK(op.request.param == 0);
  }
  const auto load = as<web::Operation>(web::parse_client_message(
      R"({"type":"request","op":"param_load","motor":"hip","file":"params: {}","store":true,"force":true})"));
  CHECK(load.file == "params: {}");
  CHECK(load.request.store);
  CHECK(load.force);
  CHECK(as<web::Operation>(web::parse_client_message(R"({"type":"request","op":"param_dump","motor":"hip"})")).writes);
  const auto record = as<web::Operation>(
      web::parse_client_message(R"({"type":"request","op":"record_start","seconds":30,"topics":["state","events"]})"));
  CHECK(record.seconds == Approx(30));
  CHECK(record.topics == std::vector<std::string>{"state", "events"});
  CHECK(record.writes);
  CHECK_THAT(reason_of(R"({"type":"request","op":"record_start"})"), Catch::Contains("'seconds' must be a number"));
  CHECK_THAT(reason_of(R"({"type":"request","op":"record_start","seconds":5,"topics":["commands"]})"),
             Catch::Contains("'topics' must be a list of state, events, diagnostics"));
  CHECK_THAT(reason_of(R"({"type":"request","op":"param_load","motor":"hip"})"), Catch::Contains("'file'"));
  CHECK(std::holds_alternative<web::RecordingsQuery>(web::parse_client_message(R"({"type":"recordings"})")));
}

TEST_CASE("a subscription asks for a state rate and the event and diagnostics streams") {
  const auto s =
      as<web::Subscribe>(web::parse_client_message(R"({"type":"subscribe","state_hz":200,"diagnostics":true})"));
  CHECK(s.state_hz == 200);
  CHECK_FALSE(s.events);
  CHECK(s.diagnostics);
  CHECK(as<web::Subscribe>(web::parse_client_message(R"({"type":"subscribe"})")).state_hz == 0);
  CHECK(as<web::Subscribe>(web::parse_client_message(R"({"type":"subscribe","parameters":true})")).parameters);
}

TEST_CASE("the parameter table is the motor model's own, with its ranges") {
  const auto rs03 = web::params_json("shoulder", "rs-03");
  const auto rs00 = web::params_json("wrist", "rs-00");
  REQUIRE(rs03);
  REQUIRE(rs00);
  const auto limit_torque = [](const nlohmann::json& table) {
    for (const auto& p : table["params"]) {
      if (p["name"] == "limit_torque") {
        return p["range"]["max"].get<double>();
      }
    }
    return -1.0;
  };
  CHECK(limit_torque(*rs03) == Approx(60.0));
  CHECK(limit_torque(*rs00) == Approx(14.0));
  CHECK_FALSE(web::params_json("m", "rs-99"));
}

TEST_CASE("the parameter table names enum values and says who owns the daemon's parameters") {
  const auto table = web::params_json("shoulder", "rs-03");
  REQUIRE(table);
  const auto param = [&](const char* name) {
    for (const auto& p : (*table)["params"]) {
      if (p["name"] == name) {
        return p;
      }
    }
    FAIL("no " << name);
    return nlohmann::json();
  };
  CHECK(param("run_mode")["value_names"]["5"] == "CSP position");
  CHECK(param("zero_sta")["value_names"]["1"] == "-π..π");
  CHECK(param("damper")["value_names"]["1"] == "on");
  CHECK(param("loc_kp")["value_names"].empty());
  CHECK_THAT(param("run_mode")["owner"].get<std::string>(), Catch::Contains("set-mode"));
  CHECK_THAT(param("canTimeout")["owner"].get<std::string>(), Catch::Contains("motor_can_timeout_ms"));
  CHECK(param("loc_kp")["owner"].is_null());
  CHECK_FALSE(param("loc_kp")["description"].get<std::string>().empty());
}

TEST_CASE("only plain paths under the web root are served") {
  const std::filesystem::path root = "/srv/web";
  CHECK(web::static_file(root, "/") == root / "index.html");
  CHECK(web::static_file(root, "/vendor/uPlot.iife.min.js?v=1") == root / "vendor/uPlot.iife.min.js");
  for (const char* bad :
       {"/../etc/passwd", "/vendor/../../x", "//etc/passwd", "/%2e%2e/x", "relative", "", "/a\\b", "/a b"}) {
    CAPTURE(bad);
    CHECK_FALSE(web::static_file(root, bad));
  }
}

TEST_CASE("the write token comes only from a file others cannot read, and compares whole") {
  {
    const TempFile open_file("a-long-enough-token-0123456789abcd\n", 0644);
    CHECK_THROWS_WITH(web::WriteToken::from_file(open_file.path),
                      Catch::Contains("mode 644") && Catch::Contains("chmod 640"));
  }
  {
    const TempFile short_file("short\n", 0600);
    CHECK_THROWS_WITH(web::WriteToken::from_file(short_file.path),
                      Catch::Contains("fewer than 32") && Catch::Contains("robstride-web --make-token"));
  }
  const TempFile good("a-long-enough-token-0123456789abcd\n", 0640);
  const auto token = web::WriteToken::from_file(good.path);
  CHECK(token.matches("a-long-enough-token-0123456789abcd"));
  CHECK_FALSE(token.matches("a-long-enough-token-0123456789abc"));
  CHECK_FALSE(token.matches("a-long-enough-token-0123456789abcd5"));
  CHECK_FALSE(token.matches(""));
  CHECK_FALSE(token.matches("b-long-enough-token-0123456789abcd"));
}

TEST_CASE("a reply carries the daemon's status and sentence, without one, why not") {
  auto op = as<web::Operation>(
      web::parse_client_message(R"({"type":"request","id":1,"op":"param_get","motor":"knee","param":"loc_kp"})"));
  robstride::client::ReplyView ok;
  ok.status = core::AdminStatus::ok;
  ok.message = "param get knee: ok: loc_kp (0x701E) = 60";
  ok.value = 60;
  const auto reply = web::reply_json(op, ok, "");
  CHECK(reply["ok"] == true);
  CHECK(reply["status"] == "ok");
  CHECK(reply["value"] == 60.0);
  CHECK(reply["param"] == "loc_kp");
  const auto none = web::reply_json(op, std::nullopt, "no robstrided answered");
  CHECK(none["ok"] == false);
  CHECK(none["status"] == "unreachable");
  CHECK(none["message"] == "no robstrided answered");
}

TEST_CASE("robstride-web --make-token writes a new 32-byte token, mode 640, never over an old one") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("robstride-token-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "token").string();
  web::WriteToken::make_file(path);
  const auto mode = static_cast<unsigned>(std::filesystem::status(path).permissions()) & 0777U;
  CHECK(mode == 0640);
  CHECK(std::filesystem::file_size(path) == 2 * web::WriteToken::kMadeBytes + 1);
  CHECK_NOTHROW(web::WriteToken::from_file(path));
  CHECK_THROWS_WITH(web::WriteToken::make_file(path), Catch::Contains("remove the old token first"));
  std::filesystem::remove_all(dir);
}
