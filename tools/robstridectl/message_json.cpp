// SPDX-License-Identifier: Apache-2.0
#include "message_json.hpp"

#include <fmt/format.h>

#include <array>
#include <string_view>

#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/names.hpp"
#include "robstride/protocol/parameters.hpp"

namespace robstridectl {

namespace {

namespace rp = robstride::protocol;
namespace mit = robstride::protocol::mit;
using Json = nlohmann::ordered_json;

// Shortest text that reads back as the same float, so JSON shows 0.08576336
// rather than the float's double expansion.
double tidy(float value) { return std::stod(fmt::format("{}", value)); }

std::string hex_bytes(const auto& bytes) {
  std::string out;
  for (const std::uint8_t b : bytes) {
    out += fmt::format("{:02X}", b);
  }
  return out;
}

Json header(const rp::Message& message, int motor_id, std::optional<int> host_id) {
  Json j;
  j["comm_type"] = rp::comm_type_of(message);
  j["type"] = rp::message_type_name(message);
  j["motor_id"] = motor_id;
  j["host_id"] = host_id ? Json(*host_id) : Json(nullptr);
  return j;
}

void add_param(Json& j, std::uint16_t index) {
  j["index"] = index;
  const rp::ParamInfo* info = rp::find_parameter(index);
  j["param"] = info != nullptr ? Json(info->name) : Json(nullptr);
}

void add_param_value(Json& j, std::uint16_t index, const rp::ParamBytes& bytes) {
  if (const rp::ParamInfo* info = rp::find_parameter(index)) {
    const double value = rp::unpack_param_value(info->type, bytes);
    if (info->type == rp::ParamType::f32) {
      j["value"] = tidy(static_cast<float>(value));
    } else {
      j["value"] = static_cast<std::int64_t>(value);
    }
    j["param_type"] = rp::param_type_name(info->type);
  } else {
    j["value"] = nullptr;
  }
  j["raw"] = hex_bytes(bytes);
}

struct ToJson {
  rp::Model model;

  Json operator()(const rp::GetDeviceId& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::MitCommand& m) const {
    Json j = header(m, m.motor_id, std::nullopt);
    j["position"] = tidy(m.position);
    j["velocity"] = tidy(m.velocity);
    j["kp"] = tidy(m.kp);
    j["kd"] = tidy(m.kd);
    j["torque"] = tidy(m.torque);
    return j;
  }
  Json operator()(const rp::Enable& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::Stop& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::ClearFault& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::VersionQuery& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::SetZero& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::SetCanId& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["new_id"] = m.new_id;
    j["payload"] = hex_bytes(m.payload);
    return j;
  }
  Json operator()(const rp::ParamRead& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    add_param(j, m.index);
    return j;
  }
  Json operator()(const rp::ParamWrite& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    add_param(j, m.index);
    add_param_value(j, m.index, m.value);
    return j;
  }
  Json operator()(const rp::ParamWriteEcho& m) const {
    Json j = header(m, m.motor_id, std::nullopt);
    add_param(j, m.index);
    add_param_value(j, m.index, m.value);
    return j;
  }
  Json operator()(const rp::Save& m) const { return header(m, m.motor_id, m.host_id); }
  Json operator()(const rp::SetBaud& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["baud"] = rp::baud_name(m.baud);
    return j;
  }
  Json operator()(const rp::SetActiveReport& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["enable"] = m.enable;
    return j;
  }
  Json operator()(const rp::SetProtocol& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["protocol"] = rp::protocol_name(m.protocol);
    return j;
  }
  Json operator()(const rp::DeviceIdReply& m) const {
    Json j = header(m, m.motor_id, std::nullopt);
    j["uid"] = hex_bytes(m.uid);
    return j;
  }
  Json operator()(const rp::Feedback& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["mode"] = rp::mode_name(m.mode);
    Json faults = Json::array();
    rp::for_each_feedback_fault(m.faults, model, [&faults](std::string_view name) { faults.push_back(name); });
    j["faults"] = faults;
    j["position"] = tidy(m.position);
    j["velocity"] = tidy(m.velocity);
    j["torque"] = tidy(m.torque);
    j["temperature"] = tidy(m.temperature);
    return j;
  }
  Json operator()(const rp::VersionReply& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["version"] = rp::version_string(m.version);
    return j;
  }
  Json operator()(const rp::ParamReadReply& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    add_param(j, m.index);
    j["status"] = m.ok() ? "ok" : "failed";
    if (m.ok()) {
      add_param_value(j, m.index, m.value);
    } else {
      j["status_code"] = m.status;
    }
    return j;
  }
  Json operator()(const rp::FaultReport& m) const {
    Json j = header(m, m.motor_id, m.host_id);
    j["faults"] = word_names(m.faults, false);
    j["warnings"] = word_names(m.warnings, true);
    j["fault_word"] = m.faults;
    j["warning_word"] = m.warnings;
    return j;
  }

  [[nodiscard]] Json word_names(std::uint32_t word, bool warning) const {
    Json names = Json::array();
    rp::for_each_word_bit(
        word, warning, model, [&names](std::string_view name) { names.push_back(name); },
        [&names, warning](unsigned bit) {
          names.push_back(fmt::format("{}_bit_{}", warning ? "warning" : "fault", bit));
        });
    return names;
  }
};

Json mit_header(const mit::Message& message, int motor_id, std::optional<int> host_id) {
  Json j;
  j["protocol"] = "mit";
  j["command"] = mit::command_number(message);
  j["type"] = mit::message_name(message);
  j["motor_id"] = motor_id;
  j["host_id"] = host_id ? Json(*host_id) : Json(nullptr);
  return j;
}

// The MIT protocol's messages (reference §A12), with the fields the private ones use where they
// mean the same.
struct MitToJson {
  rp::Model model;

  Json operator()(const mit::Enable& m) const { return mit_header(m, m.motor_id, std::nullopt); }
  Json operator()(const mit::Stop& m) const { return mit_header(m, m.motor_id, std::nullopt); }
  Json operator()(const mit::Dynamic& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["position"] = tidy(m.position);
    j["velocity"] = tidy(m.velocity);
    j["kp"] = tidy(m.kp);
    j["kd"] = tidy(m.kd);
    j["torque"] = tidy(m.torque);
    return j;
  }
  Json operator()(const mit::SetZero& m) const { return mit_header(m, m.motor_id, std::nullopt); }
  Json operator()(const mit::ClearFault& m) const { return mit_header(m, m.motor_id, std::nullopt); }
  Json operator()(const mit::ReadFault& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["selector"] = m.selector;
    return j;
  }
  Json operator()(const mit::SetRunMode& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    static constexpr std::array<std::string_view, 3> kModes{"mit", "position", "velocity"};
    j["run_mode"] = kModes.at(static_cast<std::size_t>(m.mode));
    return j;
  }
  Json operator()(const mit::SetCanId& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["new_id"] = m.new_id;
    return j;
  }
  Json operator()(const mit::SetProtocol& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["to_protocol"] = rp::protocol_name(m.protocol);
    return j;
  }
  Json operator()(const mit::SetHostId& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["new_host_id"] = m.host_id;
    return j;
  }
  Json operator()(const mit::PositionCommand& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["position"] = tidy(m.position);
    j["speed"] = tidy(m.speed);
    return j;
  }
  Json operator()(const mit::VelocityCommand& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["velocity"] = tidy(m.velocity);
    j["current_limit"] = tidy(m.current_limit);
    return j;
  }
  Json operator()(const mit::Save& m) const { return mit_header(m, m.motor_id, std::nullopt); }
  Json operator()(const mit::SetActiveReport& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["enable"] = m.enable;
    return j;
  }
  Json operator()(const mit::ParamRead& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    add_param(j, m.index);
    return j;
  }
  Json operator()(const mit::ParamWrite& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    add_param(j, m.index);
    add_param_value(j, m.index, m.value);
    return j;
  }
  Json operator()(const mit::Status& m) const {
    Json j = mit_header(m, m.motor_id, m.host_id);
    j["mode"] = m.has_flags ? Json(rp::mode_name(m.mode)) : Json(nullptr);
    j["fault"] = m.has_flags ? Json(m.fault) : Json(nullptr);
    j["warning"] = m.has_flags ? Json(m.warning) : Json(nullptr);
    j["position"] = tidy(m.position);
    j["velocity"] = tidy(m.velocity);
    j["torque"] = tidy(m.torque);
    j["temperature"] = tidy(m.temperature);
    return j;
  }
  Json operator()(const mit::UidReply& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    j["uid"] = hex_bytes(m.uid);
    return j;
  }
  Json operator()(const mit::FaultStatus& m) const {
    Json j = mit_header(m, m.motor_id, m.host_id);
    Json names = Json::array();
    rp::for_each_word_bit(
        m.faults, false, model, [&names](std::string_view name) { names.push_back(name); },
        [&names](unsigned bit) { names.push_back(fmt::format("fault_bit_{}", bit)); });
    j["faults"] = names;
    j["fault_word"] = m.faults;
    return j;
  }
  Json operator()(const mit::ParamReply& m) const {
    Json j = mit_header(m, m.motor_id, std::nullopt);
    add_param(j, m.index);
    add_param_value(j, m.index, m.value);
    return j;
  }
};

std::string_view unit_of(std::string_view key) {
  if (key == "position") {
    return "rad";
  }
  if (key == "velocity") {
    return "rad/s";
  }
  if (key == "torque") {
    return "Nm";
  }
  if (key == "temperature") {
    return "C";
  }
  return "";
}

std::string text_value(std::string_view key, const Json& value) {
  if (value.is_array()) {
    if (value.empty()) {
      return "none";
    }
    std::string out;
    for (const auto& item : value) {
      out += (out.empty() ? "" : ",") + item.get<std::string>();
    }
    return out;
  }
  if (value.is_string()) {
    return value.get<std::string>();
  }
  if (key == "index" && value.is_number_integer()) {
    return fmt::format("0x{:04X}", value.get<int>());
  }
  if (key == "host_id" && value.is_number_integer()) {
    return fmt::format("0x{:02X}", value.get<int>());
  }
  if (key == "temperature") {
    return fmt::format("{:.1f}", value.get<double>());
  }
  if (value.is_number_float()) {
    return fmt::format("{:.4f}", value.get<double>());
  }
  return value.dump();
}

}  // namespace

Json message_to_json(const rp::Message& message, rp::Model model) { return std::visit(ToJson{model}, message); }

Json mit_message_to_json(const mit::Message& message, rp::Model model) { return std::visit(MitToJson{model}, message); }

std::string json_to_text_line(const Json& fields) {
  std::string out;
  if (const auto t = fields.find("timestamp"); t != fields.end()) {
    out += fmt::format("({:.6f}) ", t->get<double>());
  }
  if (const auto iface = fields.find("interface"); iface != fields.end()) {
    out += iface->get<std::string>() + ' ';
  }
  out += fmt::format("{}#{:<16}  {:<20}", fields.value("can_id", std::string{}), fields.value("data", std::string{}),
                     fields.value("type", std::string{}));
  for (const auto& [key, value] : fields.items()) {
    if (key == "type" || key == "comm_type" || key == "can_id" || key == "data" || key == "timestamp" ||
        key == "interface" || key == "model" || key == "raw" || key == "param_type" || value.is_null()) {
      continue;
    }
    const std::string_view unit = unit_of(key);
    out += fmt::format(" {}={}{}", key, text_value(key, value), unit.empty() ? "" : fmt::format(" {}", unit));
  }
  return out;
}

}  // namespace robstridectl
