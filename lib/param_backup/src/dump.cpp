// SPDX-License-Identifier: Apache-2.0
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <ctime>

#include "requests.hpp"
#include "robstride/param_backup/param_backup.hpp"
#include "robstride/version.hpp"

namespace robstride::param_backup {

namespace rp = protocol;

bool in_backup(const rp::ParamInfo& info) {
  return info.param_class == rp::ParamClass::tuning || info.param_class == rp::ParamClass::zero_frame;
}

namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday,
                     utc.tm_hour, utc.tm_min, utc.tm_sec);
}

// Asks up to kReadAttempts times while the answer is a timeout; nothing when nothing answers.
template <typename Ask>
std::optional<client::ReplyView> ask_again(const std::string& what, const std::string& motor,
                                           const client::Requester& requester, const Notes& notes, Ask ask) {
  std::optional<client::ReplyView> reply;
  for (int attempt = 1; attempt <= kReadAttempts; ++attempt) {
    reply = ask();
    if (reply && reply->status != core::AdminStatus::timeout) {
      break;
    }
    if (attempt < kReadAttempts && notes) {
      notes(fmt::format("{} of {}: {}; asking again ({} of {})", what, motor,
                        reply ? reply->message : requester.unreachable_message(), attempt + 1, kReadAttempts));
    }
  }
  return reply;
}

}  // namespace

std::variant<Dump, Failure> dump(client::Requester& requester, const std::string& motor, const Notes& notes) {
  const auto version = ask_again("version", motor, requester, notes,
                                 [&] { return detail::ask(requester, core::AdminOp::version, motor); });
  if (!version) {
    return detail::failure_of(version, requester);
  }
  // A motor on the MIT protocol has no version query: its dump says so and goes on.
  const bool no_version =
      version->status == core::AdminStatus::rejected && version->message.find("MIT protocol") != std::string::npos;
  if (!no_version && !version->ok() && version->status != core::AdminStatus::timeout) {
    return detail::failure_of(version, requester);
  }
  Dump out;
  std::string firmware;
  if (no_version) {
    firmware = "unknown (MIT protocol)";
  } else if (version->ok()) {
    firmware =
        fmt::format("{}.{}.{}.{}", version->version[0], version->version[1], version->version[2], version->version[3]);
  } else {
    firmware = fmt::format("unknown (no answer in {} attempts)", kReadAttempts);
    out.not_read["firmware"] = version->message;
  }
  out.motor = requester.identify(motor).value_or(client::MotorIdentity{motor, motor, 0, "", false});
  YAML::Emitter yaml;
  yaml.SetFloatPrecision(7);  // what a 32-bit float holds, so 0.17 reads 0.17
  yaml << YAML::Comment(fmt::format("robstridectl param dump {}: restore with robstridectl param load", motor));
  // Where it came from, so that a load can tell a dump of another motor or model.
  yaml << YAML::BeginMap << YAML::Key << "motor" << YAML::Value << out.motor.name << YAML::Key << "where" << YAML::Value
       << out.motor.where << YAML::Key << "model" << YAML::Value << out.motor.model << YAML::Key << "firmware"
       << YAML::Value << firmware << YAML::Key << "date" << YAML::Value << utc_now() << YAML::Key << "robstridectl"
       << YAML::Value << std::string(kVersion) << YAML::Key << "params" << YAML::Value << YAML::BeginMap;
  for (const auto& p : rp::parameter_table()) {
    if (!in_backup(p)) {
      continue;
    }
    const std::string name(p.name);
    const auto reply = ask_again(name, motor, requester, notes,
                                 [&] { return detail::ask(requester, core::AdminOp::read_param, motor, p.index); });
    if (!reply) {
      return detail::failure_of(reply, requester);  // the daemon itself went away: nothing more will answer
    }
    if (reply->status == core::AdminStatus::timeout) {
      out.not_read[name] = reply->message;
      continue;
    }
    if (!reply->ok()) {
      if (notes) {
        notes(fmt::format("{} skipped: {}", p.name, reply->message));  // e.g. a CyberGear-only one
      }
      continue;
    }
    // Every parameter is at most a 32-bit float on the wire: print it at that precision.
    yaml << YAML::Key << name << YAML::Value << static_cast<float>(reply->value);
    ++out.written;
  }
  yaml << YAML::EndMap;
  if (!out.not_read.empty()) {
    // In the file too, so that whoever loads it later knows it is not the whole motor.
    yaml << YAML::Key << "not_read" << YAML::Value << YAML::BeginMap;
    for (const auto& [name, why] : out.not_read) {
      yaml << YAML::Key << name << YAML::Value << why;
    }
    yaml << YAML::EndMap;
  }
  yaml << YAML::EndMap;
  out.text = std::string(yaml.c_str()) + '\n';
  return out;
}

std::string incomplete_message(const std::string& motor, const Dump& dump) {
  if (dump.not_read.empty()) {
    return {};
  }
  std::vector<std::string> names;
  names.reserve(dump.not_read.size());
  for (const auto& entry : dump.not_read) {
    names.push_back(entry.first);
  }
  return fmt::format(
      "param dump {}: incomplete: no answer for {} in {} attempts each; the dump lists them under not_read. Check the "
      "bus (robstridectl diagnostics) and dump again",
      motor, fmt::join(names, ", "), kReadAttempts);
}

}  // namespace robstride::param_backup
