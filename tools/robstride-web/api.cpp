// SPDX-License-Identifier: Apache-2.0
#include "api.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <string_view>

#include "robstride/client/json.hpp"
#include "robstride/core/admin.hpp"
#include "robstride/core/param_policy.hpp"
#include "robstride/core/setpoint.hpp"
#include "robstride/dds/wire.hpp"
#include "robstride/protocol/faults.hpp"
#include "robstride/protocol/models.hpp"
#include "robstride/protocol/parameters.hpp"
#include "robstride/recording/mcap_recorder.hpp"

namespace robstride_web {

namespace core = robstride::core;
namespace dds = robstride::dds;
namespace rp = robstride::protocol;
namespace recording = robstride::recording;
using nlohmann::json;

namespace {

struct OpSpec {
  std::string_view name;
  std::optional<core::AdminOp> admin;  // nothing: the e-stop pair, or a backup
  bool needs_motor;
  bool needs_param;
  bool writes;
  Operation::Where where = Operation::Where::daemon;  // the others are never sent to the daemon as one request
};

constexpr std::array kOps{
    OpSpec{"param_get", core::AdminOp::read_param, true, true, false},
    OpSpec{"param_set", core::AdminOp::write_param, true, true, true},
    OpSpec{"enable", core::AdminOp::enable, true, false, true},
    OpSpec{"disable", core::AdminOp::disable, true, false, true},
    OpSpec{"clear_fault", core::AdminOp::clear_fault, true, false, true},
    OpSpec{"set_mode", core::AdminOp::set_mode, true, false, true},
    OpSpec{"zero", core::AdminOp::zero, true, false, true},
    OpSpec{"save", core::AdminOp::save, true, false, true},
    OpSpec{"estop", std::nullopt, false, false, true},
    OpSpec{"estop_release", std::nullopt, false, false, true},
    OpSpec{"param_dump", std::nullopt, true, false, true, Operation::Where::backups},
    OpSpec{"param_load", std::nullopt, true, false, true, Operation::Where::backups},
    OpSpec{"record_start", std::nullopt, false, false, true, Operation::Where::recorder},
    OpSpec{"record_stop", std::nullopt, false, false, true, Operation::Where::recorder},
};

std::string op_list() {
  std::string names;
  for (const OpSpec& spec : kOps) {
    names += names.empty() ? "" : ", ";
    names += spec.name;
  }
  return names;
}

const OpSpec* find_op(std::string_view name) {
  for (const OpSpec& spec : kOps) {
    if (spec.name == name) {
      return &spec;
    }
  }
  return nullptr;
}

// A boolean field: absent is false; anything but true/false is bad input.
std::optional<std::string> read_flag(const json& message, const char* key, bool& out) {
  const auto it = message.find(key);
  if (it == message.end()) {
    out = false;
    return std::nullopt;
  }
  if (!it->is_boolean()) {
    return fmt::format("'{}' must be true or false, got {}", key, it->dump());
  }
  out = it->get<bool>();
  return std::nullopt;
}

ClientMessage parse_subscribe(const json& message) {
  Subscribe s;
  const auto rate = message.find("state_hz");
  if (rate != message.end()) {
    if (!rate->is_number_integer() || rate->get<std::int64_t>() < 0 || rate->get<std::int64_t>() > kMaxStateHz) {
      return Invalid{
          fmt::format("'state_hz' must be an integer 0..{} (0: no state), got {}", kMaxStateHz, rate->dump()), "null"};
    }
    s.state_hz = rate->get<int>();
  }
  for (auto [key, flag] : {std::pair{"events", &s.events}, std::pair{"diagnostics", &s.diagnostics},
                           std::pair{"parameters", &s.parameters}}) {
    if (auto bad = read_flag(message, key, *flag)) {
      return Invalid{*bad, "null"};
    }
  }
  return s;
}

ClientMessage parse_auth(const json& message) {
  const auto token = message.find("token");
  if (token == message.end() || !token->is_string() || token->get_ref<const std::string&>().empty() ||
      token->get_ref<const std::string&>().size() > 256) {
    return Invalid{"'auth' needs 'token': the text of robstride-web's token file (1..256 characters)", "null"};
  }
  return Auth{token->get<std::string>()};
}

std::optional<std::string> text_field(const json& message, const char* key, std::size_t max_chars, std::string& out) {
  const auto it = message.find(key);
  if (it == message.end() || !it->is_string() || it->get_ref<const std::string&>().empty()) {
    return fmt::format("'{}' must be a non-empty string", key);
  }
  if (it->get_ref<const std::string&>().size() > max_chars) {
    return fmt::format("'{}' is longer than {} characters", key, max_chars);
  }
  out = it->get<std::string>();
  return std::nullopt;
}

ClientMessage parse_request(const json& message) {
  std::string id = "null";
  if (const auto it = message.find("id"); it != message.end()) {
    const bool scalar =
        it->is_number() || (it->is_string() && it->get_ref<const std::string&>().size() <= kMaxRequestIdChars);
    if (!scalar) {
      return Invalid{fmt::format("'id' must be a number or a string of at most {} characters", kMaxRequestIdChars),
                     "null"};
    }
    id = it->dump();
  }
  const auto op_field = message.find("op");
  const OpSpec* spec =
      op_field != message.end() && op_field->is_string() ? find_op(op_field->get_ref<const std::string&>()) : nullptr;
  if (spec == nullptr) {
    return Invalid{fmt::format("'op' must be one of: {}", op_list()), id};
  }
  Operation op;
  op.id = id;
  op.op = std::string(spec->name);
  op.writes = spec->writes;
  op.where = spec->where;
  dds::msg::Request& r = op.request;
  // The gateway's own operations keep a request that is a read of no parameter, which the daemon
  // refuses, should one ever be sent: never an e-stop release.
  r.op = spec->admin ? dds::wire::to_wire(*spec->admin)
         : spec->where != Operation::Where::daemon
             ? dds::wire::to_wire(core::AdminOp::read_param)
             : (spec->name == "estop" ? dds::wire::kOpEstop : dds::wire::kOpEstopRelease);
  if (spec->needs_motor) {
    std::string motor;
    if (auto bad = text_field(message, "motor", sizeof(r.motor) - 1, motor)) {
      return Invalid{fmt::format("{}: {} (a motor name or BUS:ID)", spec->name, *bad), id};
    }
    dds::set_text(r.motor, motor);
  }
  if (spec->needs_param) {
    const auto param = message.find("param");
    const rp::ParamInfo* info = nullptr;
    if (param != message.end() && param->is_string()) {
      info = rp::find_parameter(std::string_view(param->get_ref<const std::string&>()));
    } else if (param != message.end() && param->is_number_unsigned() && param->get<std::uint64_t>() <= 0xFFFF) {
      info = rp::find_parameter(static_cast<std::uint16_t>(param->get<std::uint64_t>()));
    }
    if (info == nullptr) {
      return Invalid{
          fmt::format("{}: 'param' must name a parameter of the 0x70xx table (loc_kp, 0x701E = 28702): got {}",
                      spec->name, param == message.end() ? "nothing" : param->dump()),
          id};
    }
    r.param = info->index;
  }
  if (spec->name == "param_set") {
    const auto value = message.find("value");
    if (value == message.end() || !value->is_number() || !std::isfinite(value->get<double>())) {
      return Invalid{"param_set: 'value' must be a finite number", id};
    }
    r.value = value->get<double>();
    bool verify = false;
    bool store = false;
    for (auto [key, flag] : {std::pair{"verify", &verify}, std::pair{"store", &store}}) {
      if (auto bad = read_flag(message, key, *flag)) {
        return Invalid{fmt::format("param_set: {}", *bad), id};
      }
    }
    r.verify = verify;
    r.store = store;
  }
  if (spec->name == "param_load") {
    if (auto bad = text_field(message, "file", kMaxBackupFileChars, op.file)) {
      return Invalid{fmt::format("param_load: {} (the text of a param dump file)", *bad), id};
    }
    bool store = false;
    for (auto [key, flag] : {std::pair{"store", &store}, std::pair{"force", &op.force}}) {
      if (auto bad = read_flag(message, key, *flag)) {
        return Invalid{fmt::format("param_load: {}", *bad), id};
      }
    }
    r.store = store;
  }
  if (spec->name == "record_start") {
    const auto seconds = message.find("seconds");
    if (seconds == message.end() || !seconds->is_number() || !(seconds->get<double>() > 0)) {
      return Invalid{"record_start: 'seconds' must be a number above 0 (how long to record)", id};
    }
    op.seconds = seconds->get<double>();
    if (const auto topics = message.find("topics"); topics != message.end()) {
      if (!topics->is_array() || topics->size() > recording::all_topics().size()) {
        return Invalid{fmt::format("record_start: 'topics' must be a list of {}", recording::topic_choices()), id};
      }
      for (const auto& topic : *topics) {
        if (!topic.is_string() || !recording::topic_named(topic.get_ref<const std::string&>())) {
          return Invalid{fmt::format("record_start: 'topics' must be a list of {}: got {}", recording::topic_choices(),
                                     topic.dump()),
                         id};
        }
        op.topics.push_back(topic.get<std::string>());
      }
    }
  }
  if (spec->name == "set_mode") {
    const auto mode_field = message.find("mode");
    const auto mode = mode_field != message.end() && mode_field->is_string()
                          ? core::control_mode_named(mode_field->get_ref<const std::string&>())
                          : std::nullopt;
    if (!mode || *mode == core::ControlMode::damp || *mode == core::ControlMode::hold) {
      return Invalid{"set_mode: 'mode' must be mit, position, velocity or current", id};
    }
    r.mode = dds::wire::to_wire(*mode);
  }
  if (spec->name == "zero") {
    bool confirm = false;
    bool store = false;
    for (auto [key, flag] : {std::pair{"confirm", &confirm}, std::pair{"store", &store}}) {
      if (auto bad = read_flag(message, key, *flag)) {
        return Invalid{fmt::format("zero: {}", *bad), id};
      }
    }
    if (!confirm) {
      return Invalid{"zero makes where the motor stands its new zero position: send it with \"confirm\": true", id};
    }
    r.store = store;
  }
  return op;
}

}  // namespace

ClientMessage parse_client_message(const std::string& text) {
  const json message = json::parse(text, nullptr, false);
  if (message.is_discarded() || !message.is_object()) {
    return Invalid{"not a JSON object: every message is {\"type\": ...} (docs/web.md)", "null"};
  }
  const auto type = message.find("type");
  if (type == message.end() || !type->is_string()) {
    return Invalid{"no 'type': one of subscribe, auth, params, recordings, request, jog, jog_stop", "null"};
  }
  const auto& name = type->get_ref<const std::string&>();
  if (name == "subscribe") {
    return parse_subscribe(message);
  }
  if (name == "auth") {
    return parse_auth(message);
  }
  if (name == "params") {
    ParamsQuery q;
    if (auto bad = text_field(message, "motor", 63, q.motor)) {
      return Invalid{fmt::format("params: {}", *bad), "null"};
    }
    return q;
  }
  if (name == "request") {
    return parse_request(message);
  }
  if (name == "recordings") {
    return RecordingsQuery{};
  }
  if (name == "jog") {
    Jog jog;
    if (auto bad = parse_jog(message, jog)) {
      return Invalid{*bad, "null"};
    }
    return jog;
  }
  if (name == "jog_stop") {
    JogStop stop;
    if (auto bad = text_field(message, "motor", 63, stop.motor)) {
      return Invalid{fmt::format("jog_stop: {}", *bad), "null"};
    }
    return stop;
  }
  return Invalid{fmt::format("unknown type '{}': one of subscribe, auth, params, recordings, request, jog, jog_stop",
                             name.substr(0, 64)),
                 "null"};
}

json welcome_json(bool writes_enabled, bool authorized, bool estop_open,
                  const std::vector<robstride::client::BusView>& layout) {
  json ops = json::array();
  for (const OpSpec& spec : kOps) {
    ops.push_back(spec.name);
  }
  json buses = json::array();
  for (const auto& bus : layout) {
    json motors = json::array();
    for (const auto& m : bus.motors) {
      motors.push_back(robstride::client::motor_layout_json(m));
    }
    buses.push_back(json{{"bus", bus.bus}, {"motors", std::move(motors)}});
  }
  return json{{"type", "welcome"},
              {"api", kApiVersion},
              {"writes", writes_enabled ? "token" : "read-only"},
              {"authorized", authorized},
              {"estop", estop_open ? "open" : "token"},
              {"ops", std::move(ops)},
              {"max_state_hz", kMaxStateHz},
              {"buses", std::move(buses)}};
}

json state_json(const std::vector<robstride::client::BusView>& buses, bool daemon_alive) {
  json out = json::array();
  for (const auto& bus : buses) {
    out.push_back(robstride::client::bus_json(bus));
  }
  return json{{"type", "state"}, {"stale", !daemon_alive}, {"buses", std::move(out)}};
}

json event_json(const robstride::client::EventView& e) {
  json out = robstride::client::event_json(e);
  out["type"] = "event";
  return out;
}

json diagnostics_json(const dds::msg::BusDiagnostics& d) {
  json out = robstride::client::diagnostics_json(d);
  out["type"] = "diagnostics";
  return out;
}

json parameters_json(const dds::msg::Parameters& p) {
  json motors = json::array();
  for (std::uint32_t i = 0; i < p.motors._length; ++i) {
    const auto& m = p.motors._buffer[i];
    json values = json::array();
    for (std::uint32_t k = 0; k < m.values._length; ++k) {
      const auto& v = m.values._buffer[k];
      values.push_back(json{{"index", v.index}, {"name", v.name}, {"value", v.value}});
    }
    motors.push_back(json{{"bus", m.bus}, {"motor", m.motor}, {"values", std::move(values)}});
  }
  return json{{"type", "parameters"}, {"motors", std::move(motors)}};
}

std::optional<json> params_json(const std::string& motor, const std::string& model_name) {
  const auto model = rp::model_named(model_name);
  if (!model) {
    return std::nullopt;
  }
  const rp::ModelSpec spec = rp::model_spec(*model);
  json params = json::array();
  for (const auto& p : rp::parameter_table()) {
    if (p.cybergear_only && *model != rp::Model::cybergear) {
      continue;
    }
    json range = nullptr;
    if (const auto r = rp::param_range(p, spec)) {
      range = json{{"min", std::isfinite(r->min) ? json(r->min) : json(nullptr)},
                   {"max", std::isfinite(r->max) ? json(r->max) : json(nullptr)}};
    }
    json value_names = json::object();
    for (const auto& v : rp::param_value_names(p.index)) {
      value_names[fmt::format("{}", v.value)] = v.name;
    }
    params.push_back(
        json{{"index", p.index},
             {"name", p.name},
             {"type", rp::param_type_name(p.type)},
             {"unit", p.unit},
             {"access", rp::param_access_name(p.access)},
             {"range", std::move(range)},
             {"allowed", json(std::vector<double>(p.allowed.begin(), p.allowed.end()))},
             {"class", rp::param_class_name(p.param_class)},
             {"description", p.description},
             {"value_names", std::move(value_names)},
             {"owner", p.param_class == rp::ParamClass::daemon_owned ? json(std::string(core::owner_of(p.index)))
                                                                     : json(nullptr)}});
  }
  return json{{"type", "params"}, {"motor", motor}, {"model", model_name}, {"params", std::move(params)}};
}

json reply_json(const Operation& op, const std::optional<robstride::client::ReplyView>& reply,
                const std::string& unreachable) {
  if (!reply) {
    return refusal_json(op, "unreachable", unreachable);
  }
  const bool ok = reply->ok();
  json out{{"type", "reply"},
           {"id", json::parse(op.id)},
           {"op", op.op},
           {"motor", op.request.motor},
           {"ok", ok},
           {"status", core::admin_status_name(reply->status)},
           {"message", reply->message}};
  if (ok && (op.op == "param_get" || op.op == "param_set")) {
    out["value"] = reply->value;
  }
  if (op.op == "param_get" || op.op == "param_set") {
    const rp::ParamInfo* info = rp::find_parameter(op.request.param);
    out["param"] = info != nullptr ? json(info->name) : json(op.request.param);
  }
  return out;
}

json outcome_json(const Operation& op, bool ok, const std::string& status, const std::string& message) {
  return json{{"type", "reply"}, {"id", json::parse(op.id)}, {"op", op.op},       {"motor", op.request.motor},
              {"ok", ok},        {"status", status},         {"message", message}};
}

json refusal_json(const Operation& op, const std::string& status, const std::string& message) {
  return outcome_json(op, false, status, message);
}

json error_json(const std::string& reason, const std::string& id) {
  return json{{"type", "error"}, {"reason", reason}, {"id", json::parse(id)}};
}

}  // namespace robstride_web
