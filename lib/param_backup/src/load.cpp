// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

#include "requests.hpp"
#include "robstride/param_backup/param_backup.hpp"
#include "robstride/protocol/models.hpp"

namespace robstride::param_backup {

namespace rp = protocol;

namespace {

std::string text_of(const YAML::Node& root, const char* key) {
  const YAML::Node node = root[key];
  return node && node.IsScalar() ? node.as<std::string>() : std::string();
}

Failure bad_file(std::string message) { return Failure{Failure::Kind::bad_file, std::move(message)}; }

}  // namespace

std::variant<LoadPlan, Failure> plan_load(client::Requester& requester, const std::string& motor,
                                          const std::string& text, const std::string& source, bool force,
                                          std::string_view force_option, const Notes& notes) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return bad_file(fmt::format("{}: {}; nothing was written", source, e.what()));
  }
  const YAML::Node params = root.IsMap() ? root["params"] : YAML::Node();
  if (!params || !params.IsMap()) {
    return bad_file(fmt::format("{}: expected a 'params' mapping (as param dump writes); nothing was written", source));
  }
  LoadPlan plan;
  const auto target = requester.identify(motor);
  if (!target) {
    // The version query says why: an unknown motor, or no daemon.
    return detail::failure_of(detail::ask(requester, core::AdminOp::version, motor), requester);
  }
  plan.target = *target;
  // A dump of another model carries gains and offsets tuned for other hardware.
  const std::string dumped_model = text_of(root, "model");
  const std::string dumped_motor = text_of(root, "motor");
  const std::string dumped_where = text_of(root, "where");
  const auto say = [&notes](const std::string& note) {
    if (notes) {
      notes(note);
    }
  };
  if (dumped_model.empty()) {
    say(fmt::format("note: {} records no model (an older dump); loading it as {} ({})", source, target->model,
                    target->where));
  } else if (!target->model.empty() && dumped_model != target->model) {
    if (!force) {
      return bad_file(fmt::format(
          "{} is a dump of an {} ({} at {}); {} is an {}: gains and offsets do not carry over between models; nothing "
          "was written ({} loads it anyway)",
          source, dumped_model, dumped_motor, dumped_where, target->name, target->model, force_option));
    }
    say(fmt::format("warning: loading a dump of an {} into {}, an {} ({})", dumped_model, target->name, target->model,
                    force_option));
  }
  if (!dumped_motor.empty() && dumped_motor != target->name) {
    say(fmt::format("note: {} was dumped from {} ({}); loading it into {} ({})", source, dumped_motor, dumped_where,
                    target->name, target->where));
  }
  // The whole file is checked, against the motor's own model, before anything is written: a load
  // either starts with every value sound or writes nothing.
  const auto model = rp::model_named(target->model);
  std::set<std::uint16_t> seen;
  for (const auto& entry : params) {
    if (!entry.first.IsScalar()) {
      return bad_file(
          fmt::format("{}: under 'params' each key must be a parameter's name; nothing was written", source));
    }
    const auto name = entry.first.as<std::string>();
    const rp::ParamInfo* info = rp::find_parameter(std::string_view(name));
    if (info == nullptr || !in_backup(*info)) {
      return bad_file(
          fmt::format("{}: '{}' is not a parameter a backup can restore; nothing was written", source, name));
    }
    if (!seen.insert(info->index).second) {
      return bad_file(fmt::format("{}: {} is given twice; nothing was written", source, name));
    }
    double value = 0;
    try {
      value = entry.second.as<double>();
    } catch (const YAML::Exception&) {
      return bad_file(fmt::format("{}: {} must be a number; nothing was written", source, name));
    }
    if (model) {
      const auto packed = rp::pack_param_write(*info, rp::model_spec(*model), value);
      if (!packed.ok()) {
        return bad_file(fmt::format("{}: {} = {}: {} ({}); nothing was written", source, name, rp::format_value(value),
                                    rp::describe(packed.error()), target->model));
      }
    }
    plan.writes.emplace_back(info, value);
  }
  // The zero frame first: the daemon refuses it on an enabled motor, and then nothing else has
  // been written either.
  std::stable_partition(plan.writes.begin(), plan.writes.end(),
                        [](const auto& write) { return write.first->param_class == rp::ParamClass::zero_frame; });
  return plan;
}

Loaded load(client::Requester& requester, const LoadPlan& plan, bool store, const StopCheck& stop) {
  Loaded out;
  const std::string& motor = plan.target.name;
  for (const auto& [info, value] : plan.writes) {
    if (const auto why = stop ? stop() : std::nullopt) {
      out.failed = Failure{Failure::Kind::motor,
                           fmt::format("param load {}: stopped after {} of {} parameters: {}; nothing more was written",
                                       motor, out.written, plan.writes.size(), *why)};
      return out;
    }
    const auto reply = detail::ask(requester, core::AdminOp::write_param, motor, info->index, value, true);
    if (!reply || !reply->ok()) {
      out.failed = detail::failure_of(reply, requester);
      out.failed->message +=
          fmt::format(" ({} of {} parameters were written before it)", out.written, plan.writes.size());
      return out;
    }
    ++out.written;
  }
  if (store) {
    if (const auto why = stop ? stop() : std::nullopt) {
      out.failed = Failure{Failure::Kind::motor, fmt::format("param load {}: {} parameters written, not stored: {}",
                                                             motor, out.written, *why)};
      return out;
    }
    const auto saved = detail::ask(requester, core::AdminOp::save, motor);
    if (!saved || !saved->ok()) {
      out.failed = detail::failure_of(saved, requester);
      return out;
    }
    out.stored = saved->message;
  }
  return out;
}

}  // namespace robstride::param_backup
