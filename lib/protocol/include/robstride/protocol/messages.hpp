// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <array>
#include <cstdint>
#include <variant>

#include "robstride/protocol/parameters.hpp"

namespace robstride::protocol {

using Uid = std::array<std::uint8_t, 8>;

// Mode state in bits 23..22 of type-2/24 frames.
enum class MotorMode : std::uint8_t { reset = 0, calibration = 1, run = 2 };

enum class Baud : std::uint8_t { b1m = 1, b500k = 2, b250k = 3, b125k = 4 };
enum class Protocol : std::uint8_t { private_can = 0, canopen = 1, mit = 2 };

// Firmware version "a.b.c.d" from the version reply, most significant first.
struct FirmwareVersion {
  std::array<std::uint8_t, 4> parts{};
  friend bool operator==(const FirmwareVersion&, const FirmwareVersion&) = default;
};

// ---- host → motor -------------------------------------------------------

struct GetDeviceId {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const GetDeviceId&, const GetDeviceId&) = default;
};

// Type 1: the drive computes t = kd·(v_set − v) + kp·(p_set − p) + torque.
// Its identifier has no room for a host id (bits 23..8 carry the torque).
struct MitCommand {
  std::uint8_t motor_id = 0;
  float position = 0;
  float velocity = 0;
  float kp = 0;
  float kd = 0;
  float torque = 0;
  friend bool operator==(const MitCommand&, const MitCommand&) = default;
};

struct Enable {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const Enable&, const Enable&) = default;
};

struct Stop {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const Stop&, const Stop&) = default;
};

struct ClearFault {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const ClearFault&, const ClearFault&) = default;
};

// Type 4 with byte1 = 0xC4. A motor that ignores the marker stops instead.
struct VersionQuery {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const VersionQuery&, const VersionQuery&) = default;
};

struct SetZero {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const SetZero&, const SetZero&) = default;
};

// Type 7. The payload is zeros in the official samples and the MCU uid in
// MotorBridge; both are carried as given.
struct SetCanId {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  std::uint8_t new_id = 0;
  Uid payload{};
  friend bool operator==(const SetCanId&, const SetCanId&) = default;
};

struct ParamRead {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  std::uint16_t index = 0;
  friend bool operator==(const ParamRead&, const ParamRead&) = default;
};

struct ParamWrite {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  std::uint16_t index = 0;
  ParamBytes value{};
  friend bool operator==(const ParamWrite&, const ParamWrite&) = default;
};

struct Save {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  friend bool operator==(const Save&, const Save&) = default;
};

// Type 23 on RS firmware; on the CyberGear the same request is type 22 with
// the baud code in byte 0 (`cybergear_type22`).
struct SetBaud {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  Baud baud = Baud::b1m;
  bool cybergear_type22 = false;
  friend bool operator==(const SetBaud&, const SetBaud&) = default;
};

struct SetActiveReport {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  bool enable = false;
  friend bool operator==(const SetActiveReport&, const SetActiveReport&) = default;
};

struct SetProtocol {
  std::uint8_t host_id = 0;
  std::uint8_t motor_id = 0;
  Protocol protocol = Protocol::private_can;
  friend bool operator==(const SetProtocol&, const SetProtocol&) = default;
};

// ---- motor → host -------------------------------------------------------

struct DeviceIdReply {
  std::uint8_t motor_id = 0;
  Uid uid{};
  friend bool operator==(const DeviceIdReply&, const DeviceIdReply&) = default;
};

// Type 2 (reply to most commands) or type 24 (active report, same layout).
struct Feedback {
  std::uint8_t motor_id = 0;
  std::uint8_t host_id = 0;
  MotorMode mode = MotorMode::reset;
  std::uint8_t faults = 0;  // feedback_fault bits
  float position = 0;       // rad, wraps inside ±position_max
  float velocity = 0;       // rad/s
  float torque = 0;         // N·m
  float temperature = 0;    // °C
  bool active_report = false;
  friend bool operator==(const Feedback&, const Feedback&) = default;
};

// A type-2 frame whose payload starts 00 C4 56: not telemetry.
struct VersionReply {
  std::uint8_t motor_id = 0;
  std::uint8_t host_id = 0;
  FirmwareVersion version;
  std::uint8_t trailer = 0;  // byte 7, meaning undocumented
  friend bool operator==(const VersionReply&, const VersionReply&) = default;
};

struct ParamReadReply {
  std::uint8_t motor_id = 0;
  std::uint8_t host_id = 0;
  std::uint16_t index = 0;
  std::uint8_t status = 0;  // 0 read ok; anything else failed (0x01 observed)
  ParamBytes value{};

  [[nodiscard]] bool ok() const noexcept { return status == 0; }
  friend bool operator==(const ParamReadReply&, const ParamReadReply&) = default;
};

struct FaultReport {
  std::uint8_t motor_id = 0;
  std::uint8_t host_id = 0;
  std::uint32_t faults = 0;
  std::uint32_t warnings = 0;
  friend bool operator==(const FaultReport&, const FaultReport&) = default;
};

// Not a private-protocol frame: a motor on the MIT protocol echoes a parameter write where the
// private protocol answers with a status reply (mit_bridge.hpp). The codec neither decodes nor
// encodes it.
struct ParamWriteEcho {
  std::uint8_t motor_id = 0;
  std::uint16_t index = 0;
  ParamBytes value{};
  friend bool operator==(const ParamWriteEcho&, const ParamWriteEcho&) = default;
};

using Message = std::variant<GetDeviceId, MitCommand, Enable, Stop, ClearFault, VersionQuery, SetZero, SetCanId,
                             ParamRead, ParamWrite, Save, SetBaud, SetActiveReport, SetProtocol, DeviceIdReply,
                             Feedback, VersionReply, ParamReadReply, FaultReport, ParamWriteEcho>;

}  // namespace robstride::protocol
