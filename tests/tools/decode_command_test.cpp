// SPDX-License-Identifier: Apache-2.0
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <sstream>

#include "decode_command.hpp"

using robstridectl::apply_model_option;
using robstridectl::DecodeOptions;
using robstridectl::run_decode;

namespace {

struct Run {
  int code;
  std::vector<nlohmann::json> objects;
  std::string out;
  std::string err;
};

Run decode(const std::string& input, const DecodeOptions& options) {
  std::istringstream in(input);
  std::ostringstream out;
  std::ostringstream err;
  Run run{run_decode(options, in, out, err), {}, out.str(), err.str()};
  if (options.json) {
    std::istringstream lines(run.out);
    for (std::string line; std::getline(lines, line);) {
      run.objects.push_back(nlohmann::json::parse(line));
    }
  }
  return run;
}

DecodeOptions json_options() {
  DecodeOptions options;
  options.json = true;
  return options;
}

}  // namespace

TEST_CASE("decode --json: a parameter read reply") {
  const Run run = decode("11007FFD#1E7000000000F041\n", json_options());
  CHECK(run.code == 0);
  REQUIRE(run.objects.size() == 1);
  const auto& j = run.objects[0];
  CHECK(j["type"] == "param_read_reply");
  CHECK(j["comm_type"] == 17);
  CHECK(j["motor_id"] == 127);
  CHECK(j["host_id"] == 0xFD);
  CHECK(j["param"] == "loc_kp");
  CHECK(j["value"] == 30.0);
  CHECK(j["status"] == "ok");
}

TEST_CASE("decode --json: RS03 feedback uses the RS03 ranges") {
  DecodeOptions options = json_options();
  apply_model_option(options, "rs-03");
  const Run run = decode("02000AFD#A6D4808C7FFF0140\n", options);
  REQUIRE(run.objects.size() == 1);
  const auto& j = run.objects[0];
  CHECK(j["type"] == "feedback");
  CHECK(j["motor_id"] == 10);
  CHECK(j["mode"] == "reset");
  CHECK(j["faults"].empty());
  CHECK(j["position"].get<double>() == Approx(3.8).margin(0.05));
  CHECK(j["velocity"].get<double>() == Approx(0.09).margin(0.01));
  CHECK(j["torque"].get<double>() == Approx(0.0).margin(0.01));
  CHECK(j["temperature"] == 32.0);
}

TEST_CASE("decode: per-motor models override the default") {
  DecodeOptions options = json_options();
  apply_model_option(options, "rs-00");
  apply_model_option(options, "10=rs-03");
  const Run run = decode("02000AFD#FFFF808C7FFF0140\n020001FD#FFFF808C7FFF0140\n", options);
  REQUIRE(run.objects.size() == 2);
  CHECK(run.objects[0]["model"] == "rs-03");
  CHECK(run.objects[0]["velocity"].get<double>() == Approx(0.086).margin(0.01));
  CHECK(run.objects[1]["model"] == "rs-00");
  CHECK(run.objects[1]["velocity"].get<double>() == Approx(0.14).margin(0.01));
}

TEST_CASE("decode: fault bits and fault reports are named") {
  const Run run = decode("02A40AFD#8000800080000140\n15000AFD#0140000001000000\n", json_options());
  REQUIRE(run.objects.size() == 2);
  CHECK(run.objects[0]["mode"] == "run");
  CHECK(run.objects[0]["faults"] == nlohmann::json::array({"over_temperature", "uncalibrated"}));
  CHECK(run.objects[1]["type"] == "fault_report");
  CHECK(run.objects[1]["faults"] == nlohmann::json::array({"over_temperature", "stall_overload"}));
  CHECK(run.objects[1]["warnings"] == nlohmann::json::array({"over_temperature_warning"}));
}

TEST_CASE("decode: every documented type gets its snake_case name") {
  const Run run = decode(
      "0000FD7F#0000000000000000\n00007FFE#0102030405060708\n017FFF01#7FFF7FFF00000000\n"
      "0300FD01#0000000000000000\n0400FD01#0000000000000000\n0400FD01#0100000000000000\n"
      "0400FD01#00C4000000000000\n020015FD#00C4560003012907\n0600FD01#0100000000000000\n"
      "070BFD01#0000000000000000\n1100FD7F#1E70000000000000\n1200FD01#0570000001000000\n"
      "1600FD01#0102030405060708\n1700FD01#0102030405060102\n1800FD01#0102030405060108\n"
      "18000AFD#8000800080000140\n1900FD01#0102030405060008\n15000AFD#0000000000000000\n",
      json_options());
  CHECK(run.code == 0);
  std::vector<std::string> types;
  for (const auto& j : run.objects) {
    types.push_back(j["type"]);
  }
  CHECK(types == std::vector<std::string>{"get_device_id", "device_id_reply", "mit_command", "enable", "stop",
                                          "clear_fault", "version_query", "version_reply", "set_zero", "set_can_id",
                                          "param_read", "param_write", "save", "set_baud", "active_report_switch",
                                          "active_report", "set_protocol", "fault_report"});
}

TEST_CASE("decode: a bad line is reported with its number and decoding goes on") {
  DecodeOptions options;
  const Run run = decode("0300FD01#0000000000000000\nnot a frame\n\n123#00\n0400FD01#0000000000000000\n", options);
  CHECK(run.code == 1);
  CHECK(run.err.find("line 2: cannot decode 'not a frame'") != std::string::npos);
  CHECK(run.err.find("line 4: cannot decode '123#00': DLC 1: every MIT-protocol frame has 8") != std::string::npos);
  CHECK(run.err.find("line 3") == std::string::npos);
  CHECK(run.out.find("enable") != std::string::npos);
  CHECK(run.out.find("stop") != std::string::npos);
}

TEST_CASE("decode: frames given as arguments") {
  std::ostringstream out;
  std::ostringstream err;
  const int code = run_decode(json_options(), std::vector<std::string>{"0300FD01#0000000000000000", "x"}, out, err);
  CHECK(code == 1);
  CHECK(out.str().find("\"enable\"") != std::string::npos);
  CHECK(err.str().find("argument 2") != std::string::npos);
}

TEST_CASE("the model option refuses unknown models and names the choices") {
  DecodeOptions options;
  CHECK_THROWS_WITH(apply_model_option(options, "rs-09"),
                    Catch::Contains("unknown motor model 'rs-09'") && Catch::Contains("rs-00, rs-01"));
  CHECK_THROWS_WITH(apply_model_option(options, "300=rs-03"), Catch::Contains("'300'"));
}

TEST_CASE("decode filters: candump's ID:MASK and ID~MASK, a motor, a type") {
  // A read reply from 127, feedback from 10, an enable request to 1.
  const std::string input = "11007FFD#1E7000000000F041\n02000AFD#A6D4808C7FFF0140\n0300FD01#0000000000000000\n";
  SECTION("ID:MASK keeps the type-2 frames") {
    DecodeOptions options = json_options();
    options.id_filters.push_back(robstridectl::parse_id_filter("02000000:1F000000"));
    const Run run = decode(input, options);
    REQUIRE(run.objects.size() == 1);
    CHECK(run.objects[0]["type"] == "feedback");
  }
  SECTION("ID~MASK drops them") {
    DecodeOptions options = json_options();
    options.id_filters.push_back(robstridectl::parse_id_filter("02000000~1F000000"));
    CHECK(decode(input, options).objects.size() == 2);
  }
  SECTION("--motor keeps the frames to or from that motor, either direction") {
    DecodeOptions options = json_options();
    options.motors = {1, 127};
    const Run run = decode(input, options);
    REQUIRE(run.objects.size() == 2);
    CHECK(run.objects[0]["motor_id"] == 127);
    CHECK(run.objects[1]["motor_id"] == 1);
  }
  SECTION("--type keeps one communication type") {
    DecodeOptions options = json_options();
    options.types = {17};
    const Run run = decode(input, options);
    REQUIRE(run.objects.size() == 1);
    CHECK(run.objects[0]["comm_type"] == 17);
  }
  SECTION("a malformed filter is refused with the form to use") {
    CHECK_THROWS_WITH(robstridectl::parse_id_filter("02000000"), Catch::Contains("ID:MASK or ID~MASK in hex"));
    CHECK_THROWS_WITH(robstridectl::parse_id_filter("zz:FF"), Catch::Contains("as candump does"));
  }
}

TEST_CASE("decode: 11-bit frames are the MIT protocol's, each way") {
  DecodeOptions options = json_options();
  apply_model_option(options, "5=rs-02");
  const Run run = decode(
      "005#FFFFFFFFFFFFFFFC\n005#FFFFFFFFFFFF00FD\n005#7FFF7FF0000007FF\n0FD#057FFF7FF7FF80FA\n"
      "305#1E70000000000000\n305#1E7000000000F041\n105#0000A0400000A040\n",
      options);
  REQUIRE(run.code == 0);
  REQUIRE(run.objects.size() == 7);
  for (const auto& j : run.objects) {
    CHECK(j["protocol"] == "mit");
    CHECK(j["model"] == "rs-02");
    CHECK(j["motor_id"] == 5);
  }
  CHECK(run.objects[0]["type"] == "enable");
  CHECK(run.objects[0]["command"] == 1);
  CHECK(run.objects[0]["can_id"] == "005");
  CHECK(run.objects[0]["data"] == "FFFFFFFFFFFFFFFC");
  CHECK(run.objects[1]["type"] == "set_protocol");  // …00 FD: the switch back, not a stop
  CHECK(run.objects[1]["to_protocol"] == "private");
  CHECK(run.objects[2]["type"] == "mit_command");
  CHECK(run.objects[2]["kp"] == 0.0);
  CHECK(run.objects[3]["type"] == "status");
  CHECK(run.objects[3]["host_id"] == 0xFD);
  CHECK(run.objects[3]["mode"] == "run");
  CHECK(run.objects[3]["temperature"] == 25.0);
  CHECK(run.objects[4]["type"] == "param_read");
  CHECK(run.objects[4]["param"] == "loc_kp");
  CHECK(run.objects[5]["type"] == "param_read_reply");
  CHECK(run.objects[5]["value"] == 30.0);
  CHECK(run.objects[6]["type"] == "position_command");
  CHECK(run.objects[6]["position"] == 5.0);
}

TEST_CASE("decode: an 11-bit frame that is no MIT-protocol frame says why") {
  const Run run = decode("705#FFFFFFFFFFFFFFFC\n005#FFFFFFFFFFFF07FC\n", json_options());
  CHECK(run.code == 1);
  CHECK(run.err.find("identifier kind 7") != std::string::npos);
  CHECK(run.err.find("FF FF FF FF FF FF 07 FC is no MIT-protocol special command") != std::string::npos);
}
