// SPDX-License-Identifier: Apache-2.0
#include "robstride/protocol/names.hpp"

#include "robstride/protocol/identifier.hpp"

namespace robstride::protocol {

namespace {

struct Naming {
  std::string_view name;
  CommType type;
};

struct NameOf {
  Naming operator()(const GetDeviceId&) const noexcept { return {"get_device_id", CommType::get_device_id}; }
  Naming operator()(const MitCommand&) const noexcept { return {"mit_command", CommType::mit_command}; }
  Naming operator()(const Enable&) const noexcept { return {"enable", CommType::enable}; }
  Naming operator()(const Stop&) const noexcept { return {"stop", CommType::stop}; }
  Naming operator()(const ClearFault&) const noexcept { return {"clear_fault", CommType::stop}; }
  Naming operator()(const VersionQuery&) const noexcept { return {"version_query", CommType::stop}; }
  Naming operator()(const SetZero&) const noexcept { return {"set_zero", CommType::set_zero}; }
  Naming operator()(const SetCanId&) const noexcept { return {"set_can_id", CommType::set_can_id}; }
  Naming operator()(const ParamRead&) const noexcept { return {"param_read", CommType::param_read}; }
  Naming operator()(const ParamWrite&) const noexcept { return {"param_write", CommType::param_write}; }
  Naming operator()(const Save&) const noexcept { return {"save", CommType::save}; }
  Naming operator()(const SetBaud& m) const noexcept {
    return {"set_baud", m.cybergear_type22 ? CommType::save : CommType::set_baud};
  }
  Naming operator()(const SetActiveReport&) const noexcept { return {"active_report_switch", CommType::active_report}; }
  Naming operator()(const SetProtocol&) const noexcept { return {"set_protocol", CommType::set_protocol}; }
  Naming operator()(const DeviceIdReply&) const noexcept { return {"device_id_reply", CommType::get_device_id}; }
  Naming operator()(const Feedback& m) const noexcept {
    return m.active_report ? Naming{"active_report", CommType::active_report} : Naming{"feedback", CommType::feedback};
  }
  Naming operator()(const VersionReply&) const noexcept { return {"version_reply", CommType::feedback}; }
  Naming operator()(const ParamReadReply&) const noexcept { return {"param_read_reply", CommType::param_read}; }
  Naming operator()(const FaultReport&) const noexcept { return {"fault_report", CommType::fault_report}; }
  Naming operator()(const ParamWriteEcho&) const noexcept { return {"param_write_echo", CommType::param_write}; }
};

}  // namespace

std::string_view message_type_name(const Message& message) { return std::visit(NameOf{}, message).name; }

std::uint8_t comm_type_of(const Message& message) {
  return static_cast<std::uint8_t>(std::visit(NameOf{}, message).type);
}

std::string_view mode_name(MotorMode mode) noexcept {
  switch (mode) {
    case MotorMode::reset:
      return "reset";
    case MotorMode::calibration:
      return "calibration";
    case MotorMode::run:
      return "run";
  }
  return "unknown";
}

std::string_view baud_name(Baud baud) noexcept {
  switch (baud) {
    case Baud::b1m:
      return "1M";
    case Baud::b500k:
      return "500k";
    case Baud::b250k:
      return "250k";
    case Baud::b125k:
      return "125k";
  }
  return "unknown";
}

std::string_view protocol_name(Protocol protocol) noexcept {
  switch (protocol) {
    case Protocol::private_can:
      return "private";
    case Protocol::canopen:
      return "canopen";
    case Protocol::mit:
      return "mit";
  }
  return "unknown";
}

std::string version_string(const FirmwareVersion& version) {
  std::string out;
  for (std::size_t i = 0; i < version.parts.size(); ++i) {
    if (i != 0) {
      out += '.';
    }
    out += std::to_string(version.parts[i]);
  }
  return out;
}

}  // namespace robstride::protocol
